"""Build fmu/ClosedLoop.fmu: the FMI 3.0 plant and controller (fmu/fmi3/) wired as in
fmu/ClosedLoop.ssp, in one FMI 3.0 co-simulation FMU made by fmpy's container_fmu
(docs/interoperability.md §7).

The components and connections are read from the SSD that `crf-fmu` generates, so the wiring
is written once (tools/crf-fmu/src/ssp.rs). The container updates its connections in list order,
each a get from the source then a set on the destination, after every fixed step (and once
before the first): ordered by the components' declared output dependencies, the measurements
reach the controller before its force is read, which is the native runner's Gauss-Seidel order.
The SSD's own order (forces first) would hand the plant the force of q(t_k-1).

Usage: closed_loop_fmu.py [--ssp fmu/ClosedLoop.ssp] [--fmi3 fmu/fmi3] [--out fmu/ClosedLoop.fmu]
"""

import argparse
import hashlib
import json
import sys
import tempfile
import zipfile
from pathlib import Path
from unittest import mock

from fmpy import read_model_description
from fmpy.container_fmu import cli as container_cli
from fmpy.container_fmu.config import Component, Configuration, Connection
from fmpy.model_description import (Category, CoSimulation, DefaultExperiment, ModelDescription,
                                    ModelVariable, Unknown)
from fmpy.ssp.ssd import read_ssd

# What the container shows: the joint angles, their references, e1 and its bounds (13)-(14),
# the commanded force (28) and the bound flag; every name is unique among the components'
# outputs.
OUTPUTS = ["theta", "phi", "theta_d", "phi_d", "e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2",
           "u_F1", "u_F2", "bound_ok"]
# Passed through to every component that has a parameter of the name: the control law and the
# main gains of AFTC (21), (26), (28), PID and AFFTC. Everything else keeps the paper scenario.
PARAMETERS = ["algorithm", "K1_1", "K1_2", "K2_1", "K2_2", "Gamma1", "Gamma2", "gamma1",
              "gamma2", "Kp1", "Kp2", "Ki1", "Ki2", "Kd1", "Kd2", "afftc_k_c", "lambda_b"]
# The container's own log categories (what its binary logs under).
LOG_CATEGORIES = ["logStatusError", "logFMICalls", "logNested"]


class Wire:
    """One SSD connection between two components' variables."""

    def __init__(self, source, output, sink, input):
        self.source, self.output, self.sink, self.input = source, output, sink, input

    def __repr__(self):
        return f"{self.source.name}.{self.output.name} -> {self.sink.name}.{self.input.name}"


def read_system(ssp, fmi3_dir):
    """The SSD's components (each the FMI 3.0 FMU of the same file name in fmi3_dir) and its
    connections, in the SSD's order."""
    system = read_ssd(str(ssp)).system
    components, variables = {}, {}
    for element in system.elements:
        path = Path(fmi3_dir) / Path(element.source).name
        md = read_model_description(str(path))
        if md.fmiVersion != "3.0":
            raise SystemExit(f"{path}: FMI {md.fmiVersion}, the container takes FMI 3.0 here")
        components[element.name] = Component(name=element.name, filename=path,
                                             modelDescription=md)
        variables[element.name] = {v.name: v for v in md.modelVariables}
    wires = []
    for c in system.connections:
        try:
            wires.append(Wire(components[c.startElement],
                              variables[c.startElement][c.startConnector],
                              components[c.endElement], variables[c.endElement][c.endConnector]))
        except KeyError as e:
            raise SystemExit(f"{ssp}: connection {c} names {e}, which no FMU in {fmi3_dir} has")
    return list(components.values()), wires


def dependencies(component, output):
    """The inputs of `component` that `output` depends on (all of them when undeclared)."""
    md = component.modelDescription
    for unknown in md.outputs:
        if unknown.variable is output:
            if unknown.dependencies is None:
                break
            return set(v.name for v in unknown.dependencies)
    return set(v.name for v in md.modelVariables if v.causality == "input")


def gauss_seidel(wires):
    """The wires ordered so that each output is read after every input it depends on was set
    (a stable topological sort); an algebraic loop is an error."""
    ordered, pending = [], list(wires)
    while pending:
        ready = [w for w in pending if not any(
            p.sink is w.source and p.input.name in dependencies(w.source, w.output)
            for p in pending)]
        if not ready:
            raise SystemExit(f"algebraic loop among {pending}: the container cannot order it")
        ordered += ready
        pending = [w for w in pending if w not in ready]
    return ordered


def find(components, name, causality):
    """(component, variable) for every component with a variable `name` of `causality`."""
    return [(c, v) for c in components for v in c.modelDescription.modelVariables
            if v.name == name and v.causality == causality]


def copy_variable(v):
    """The container's own declaration of a component variable (it gets a new value reference)."""
    return ModelVariable(name=v.name, type=v.type, causality=v.causality,
                         variability=v.variability, initial=v.initial, start=v.start,
                         unit=v.unit, description=v.description, declaredType=v.declaredType)


def common_experiment(components):
    experiments = {(c.modelDescription.defaultExperiment.startTime,
                    c.modelDescription.defaultExperiment.stopTime,
                    c.modelDescription.defaultExperiment.stepSize) for c in components}
    if len(experiments) != 1:
        raise SystemExit(f"the components' default experiments differ: {experiments}")
    return experiments.pop()


def configuration(components, wires):
    start, stop, step = common_experiment(components)
    time = ModelVariable(name="time", type="Float64", causality="independent",
                         variability="continuous", description="Simulation time")
    mappings, outputs = {}, []
    for name in OUTPUTS:
        (found,) = find(components, name, "output")  # one source per output, else unpack fails
        v = copy_variable(found[1])
        mappings[v] = [found]
        outputs.append(v)
    for name in PARAMETERS:
        found = find(components, name, "parameter")
        if not found:
            raise SystemExit(f"no component has the parameter {name}")
        mappings[copy_variable(found[0][1])] = found
    variables = [time, *mappings]
    used = {v.unit for v in variables if v.unit}
    units = {u.name: u for c in components for u in c.modelDescription.unitDefinitions
             if u.name in used}
    types = {v.declaredType.name: v.declaredType for v in variables if v.declaredType}
    # Like a table hash: it changes whenever a component, the wiring or the interface does.
    token = hashlib.sha256(json.dumps(
        [[c.modelDescription.instantiationToken for c in components], [str(w) for w in wires],
         [v.name for v in variables]]).encode()).hexdigest()
    md = ModelDescription(
        fmiVersion="3.0", modelName="ClosedLoop",
        instantiationToken="{%s-%s-%s-%s-%s}" % (token[:8], token[8:12], token[12:16],
                                                 token[16:20], token[20:32]),
        description="ContinuumRobot and AftcController connected as in ClosedLoop.ssp "
                    "(fmpy container_fmu, fixed step %s s)" % step,
        generationTool="scripts/closed_loop_fmu.py (fmpy container_fmu)",
        defaultExperiment=DefaultExperiment(startTime=start, stopTime=stop, stepSize=step),
        coSimulation=CoSimulation(modelIdentifier="container_fmu",
                                  fixedInternalStepSize=float(step)),
        unitDefinitions=sorted(units.values(), key=lambda u: u.name),
        typeDefinitions=list(types.values()),
        logCategories=[Category(name=n) for n in LOG_CATEGORIES],
        modelVariables=variables,
        # No inputs, so no output depends on one; at initialisation they depend on everything.
        outputs=[Unknown(variable=v, dependencies=[]) for v in outputs],
        initialUnknowns=[Unknown(variable=v) for v in outputs])
    return Configuration(
        parallelDoStep=False, modelDescription=md, components=components,
        connections=[Connection(w.source, [w.output], w.sink, [w.input]) for w in wires],
        variableMappings=mappings)


def write_configuration(config, filename):
    """fmpy's writer, with Enumeration variables typed Int64: fmpy 0.3.32 copies the FMI type
    name, and the container's reader knows Int64 (how FMI 3.0 sets enumerations) but not
    Enumeration."""
    fmpy_write_configuration(config, filename)
    data = json.loads(Path(filename).read_text(encoding="utf-8"))
    for v in data["variables"]:
        if v["variableType"] == "Enumeration":
            v["variableType"] = "Int64"
    Path(filename).write_text(json.dumps(data, indent=4), encoding="utf-8")


fmpy_write_configuration = container_cli.write_configuration


def build(config, out):
    out = Path(out).resolve()
    # fmpy renames its archive into place, so it is built on the same file system as `out`.
    with tempfile.TemporaryDirectory(dir=out.parent) as unzipdir, \
            mock.patch.object(container_cli, "write_configuration", write_configuration):
        container_cli.create_container_fmu(config, Path(unzipdir), out)
        # fmpy's archive also holds a stub of itself (Container.zip, written into the folder it
        # zips) and the build's times; zip the folder again, sorted and dated 1980 like
        # crf-fmu's archives, so that the same inputs give the same bytes.
        files = sorted(p for p in Path(unzipdir).rglob("*") if p.is_file())
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            for p in files:
                info = zipfile.ZipInfo(p.relative_to(unzipdir).as_posix(), (1980, 1, 1, 0, 0, 0))
                info.external_attr = 0o644 << 16
                z.writestr(info, p.read_bytes(), zipfile.ZIP_DEFLATED)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ssp", default="fmu/ClosedLoop.ssp")
    ap.add_argument("--fmi3", default="fmu/fmi3", help="folder of the FMI 3.0 component FMUs")
    ap.add_argument("--out", default="fmu/ClosedLoop.fmu")
    args = ap.parse_args(argv)
    components, wires = read_system(args.ssp, args.fmi3)
    wires = gauss_seidel(wires)
    build(configuration(components, wires), args.out)
    print(f"wrote {args.out} (FMI 3.0 container of {', '.join(c.name for c in components)}; "
          f"connections in order: {'; '.join(map(str, wires))})")


if __name__ == "__main__":
    sys.exit(main())
