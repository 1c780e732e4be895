"""fmu/ClosedLoop.ssp (built by `crf-fmu package`): the SSD against the SSP 1.0 schema fmpy
ships, and every connector, connection and parameter binding against the model descriptions of
the FMUs the archive carries."""

import io
import os
import zipfile

import fmpy
import pytest
from fmpy import read_model_description
from lxml import etree

from conftest import CONTROLLER, ROBOT
from interop import SSP

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
SCHEMA = os.path.join(os.path.dirname(fmpy.__file__), "ssp", "schema",
                      "SystemStructureDescription.xsd")


@pytest.fixture(scope="module")
def ssp(fmus):
    if not os.path.exists(SSP):
        pytest.fail(f"{SSP} is missing: run `make fmu` first (make py-test does)")
    with zipfile.ZipFile(SSP) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        components = {}
        for c in ssd.findall("ssd:System/ssd:Elements/ssd:Component", NS):
            fmu = z.read(c.get("source"))
            md = read_model_description(io.BytesIO(fmu), validate=True)
            components[c.get("name")] = (c, md, fmu)
    return ssd, components


def test_the_ssd_validates_against_the_ssp_schema(ssp):
    schema = etree.XMLSchema(file=SCHEMA)
    ok = schema.validate(ssp[0])
    assert ok, "\n".join(f"line {e.line}: {e.message}" for e in schema.error_log)


def test_the_archive_carries_the_fmus_that_make_fmu_built(ssp):
    _, components = ssp
    assert {name: md.coSimulation.modelIdentifier for name, (_, md, _) in components.items()} == {
        "robot": "ContinuumRobot", "controller": "AftcController"}
    for name, path in (("robot", ROBOT), ("controller", CONTROLLER)):
        with open(path, "rb") as f:
            assert components[name][2] == f.read(), f"{name}: stale FMU in the SSP"


def variables(md):
    return {v.name: v for v in md.modelVariables}


def test_connectors_are_the_fmus_inputs_and_outputs_with_their_types_and_units(ssp):
    for name, (c, md, _) in ssp[1].items():
        vs = variables(md)
        declared = {}
        for con in c.findall("ssd:Connectors/ssd:Connector", NS):
            v = vs[con.get("name")]
            kind = con[0]
            assert con.get("kind") == v.causality, con.get("name")
            assert etree.QName(kind).localname == v.type, con.get("name")
            assert kind.get("unit") == (v.unit if v.type == "Real" else None), con.get("name")
            declared[con.get("name")] = v
        assert set(declared) == {n for n, v in vs.items() if v.causality in ("input", "output")}


def test_the_six_connections_join_an_output_to_an_input_of_the_same_type(ssp):
    ssd, components = ssp
    found = []
    for con in ssd.findall("ssd:System/ssd:Connections/ssd:Connection", NS):
        start = variables(components[con.get("startElement")][1])[con.get("startConnector")]
        end = variables(components[con.get("endElement")][1])[con.get("endConnector")]
        assert (start.causality, end.causality) == ("output", "input")
        assert (start.type, start.unit) == (end.type, end.unit)
        found.append((con.get("startElement"), start.name, con.get("endElement"), end.name))
    measurements = [("robot", q, "controller", q) for q in ("theta", "phi", "theta_dot", "phi_dot")]
    forces = [("controller", u, "robot", u) for u in ("u_F1", "u_F2")]
    assert sorted(found) == sorted(measurements + forces)


def start_value(v):
    if v.type == "Real":
        return float(v.start)
    if v.type in ("Integer", "Enumeration"):
        return int(v.start)
    return v.start in ("true", "1", True)


def bound_value(element):
    kind = etree.QName(element).localname
    value = element.get("value")
    return {"Real": float, "Integer": int, "Boolean": lambda s: s == "true"}[kind](value)


def test_every_parameter_is_bound_to_its_start_value_the_paper_scenario(ssp):
    bindings = {}
    for name, (c, md, _) in ssp[1].items():
        sets = c.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                         "ssv:ParameterSet", NS)
        assert [s.get("name") for s in sets] == ["paper"]
        bound = {p.get("name"): bound_value(p[0])
                 for p in sets[0].findall("ssv:Parameters/ssv:Parameter", NS)}
        params = {n: start_value(v) for n, v in variables(md).items() if v.causality == "parameter"}
        assert bound == params, name
        bindings[name] = bound
    # Spot checks against the paper (Table 1, docs/equations.md §10), independent of the variable tables.
    assert bindings["controller"]["algorithm"] == 1  # AFTC
    assert bindings["controller"]["K2_1"] == 10.0 and bindings["robot"]["mass_factor"] == 1.2
    assert bindings["robot"]["fault_onset"] == 10.0 and bindings["robot"]["fault_enabled"] is True


def test_the_default_experiment_is_60_s_with_the_1_ms_step_libcosim_needs(ssp):
    ex = ssp[0].find("ssd:DefaultExperiment", NS)
    assert (float(ex.get("startTime")), float(ex.get("stopTime"))) == (0.0, 60.0)
    algo = ex.findall("ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
    assert [float(a.get("baseStepSize")) for a in algo] == [0.001]
    for _, md, _ in ssp[1].values():
        assert float(md.defaultExperiment.stepSize) == 0.001
