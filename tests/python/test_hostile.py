"""A hostile C host (tests/c/hostile.c) against the .so files of the built FMUs: NULL and foreign
instances, NULL arrays, impossible lengths, unknown and duplicate value references, wrong types,
NaN/Inf, absurd step sizes and communication points, odd instance names and resource locations,
a host that frees its name buffer, format strings in messages, the Model Exchange functions
(NULL arrays, wrong lengths, NaN states, the other interface type's calls); under valgrind;
freed instances natively. Then 10^6
closed-loop steps natively. The same for FMI 3.0 (tests/c/hostile_fmi3.c against the FMI 3.0
FMUs, under valgrind). Also: the shipped binaries carry no fault-injection trigger."""

import os
import shutil
import subprocess

import pytest
from fmpy import extract, read_model_description

from conftest import ROOT
from test_fmi3 import CONTROLLER3, ROBOT3
from test_c_abi import FMI_HEADERS, LIB, STRICT, run

NAMES3 = {
    "robot": ["u_F1", "theta", "disks", "mass_factor", "actuator_limit_enabled"],
    "ctrl": ["u_F1", "theta", "algorithm", "theta_d_omega"],
}
NAMES = {
    "robot": ["u_F1", "u_F2", "theta", "phi", "theta_dot", "phi_dot", "mass_factor", "disks",
              "actuator_limit_enabled"],
    "ctrl": ["u_F1", "u_F2", "e1_1", "theta", "phi", "theta_dot", "phi_dot", "algorithm",
             "theta_d_omega"],
}


@pytest.fixture(scope="module")
def host(fmus, tmp_path_factory):
    """The compiled hostile host and its arguments: both .so files, GUIDs, value references."""
    tmp = tmp_path_factory.mktemp("hostile")
    exe = tmp / "hostile"
    run(["gcc", "-std=c99", *STRICT, "-g", "-O1", "-I", FMI_HEADERS,
         os.path.join(ROOT, "tests", "c", "hostile.c"), "-ldl", "-lm", "-o", str(exe)])
    args, dirs = [], []
    for key, path in zip(("robot", "ctrl"), fmus):
        md = read_model_description(path)
        d = extract(path)
        dirs.append(d)
        so = os.path.join(d, "binaries", "linux64", md.coSimulation.modelIdentifier + ".so")
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        outs = [str(v.valueReference) for v in md.modelVariables
                if v.causality == "output" and v.type == "Real"]
        args.append((so, md.guid, [f"{key}.{n}={vrs[n]}" for n in NAMES[key]]
                     + [f"{key}.outputs={','.join(outs)}"]))
    yield exe, [args[0][0], args[0][1], args[1][0], args[1][1], *args[0][2], *args[1][2]], dirs
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)


def memcheck(cmd):
    """Runs cmd under valgrind memcheck; returns its output after asserting zero errors."""
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is required for this test (it is on every machine of this kind)")
    p = subprocess.run(["valgrind", "--error-exitcode=99", "--leak-check=full",
                        "--errors-for-leak-kinds=definite", *cmd],
                       capture_output=True, text=True)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out
    assert "ERROR SUMMARY: 0 errors" in out, out
    return out


def test_hostile_host_under_valgrind(host):
    exe, args, _ = host
    assert "hostile all: 0 failures" in memcheck([str(exe), "all", *args])


@pytest.fixture(scope="module")
def host3(tmp_path_factory):
    """The FMI 3.0 hostile host and its arguments, from the FMI 3.0 FMUs' model descriptions."""
    for path in (ROBOT3, CONTROLLER3):
        if not os.path.exists(path):
            pytest.fail(f"{path} is missing: run `make fmu` first")
    tmp = tmp_path_factory.mktemp("hostile3")
    exe = tmp / "hostile_fmi3"
    run(["gcc", "-std=c99", *STRICT, "-g", "-O1", "-I", FMI_HEADERS,
         os.path.join(ROOT, "tests", "c", "hostile_fmi3.c"), "-ldl", "-lm", "-o", str(exe)])
    libs, names, dirs = [], [], []
    for key, path in zip(("robot", "ctrl"), (ROBOT3, CONTROLLER3)):
        md = read_model_description(path)
        d = extract(path)
        dirs.append(d)
        ident = md.coSimulation.modelIdentifier
        libs += [os.path.join(d, "binaries", "x86_64-linux", ident + ".so"), md.instantiationToken]
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        outs = [str(v.valueReference) for v in md.modelVariables
                if v.causality == "output" and v.type == "Float64"]
        names += [f"{key}.{n}={vrs[n]}" for n in NAMES3[key]] + [f"{key}.outputs={','.join(outs)}"]
    yield exe, libs + names
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)


def test_hostile_fmi3_host_under_valgrind(host3):
    exe, args = host3
    assert "hostile fmi3: 0 failures" in memcheck([str(exe), *args])


def test_freed_instances_natively(host, host3):
    """Calls through freed instances (Model Exchange and Co-Simulation) are refused: natively,
    as valgrind rightly calls reading freed memory invalid."""
    exe, args, _ = host
    out = run([str(exe), "freed", *args])
    assert "hostile freed: 0 failures" in out, out
    exe3, args3 = host3
    p = subprocess.run([str(exe3), *args3], capture_output=True, text=True,
                       env={**os.environ, "HOSTILE_FREED": "1"})
    assert p.returncode == 0 and "hostile fmi3 freed: 0 failures" in p.stdout, p.stdout + p.stderr


def test_a_million_closed_loop_steps(host):
    exe, args, _ = host
    out = run([str(exe), "long", *args])
    assert "hostile long: 0 failures" in out, out
    assert "long run: 1000000 closed-loop steps to t = 1000.000000 s" in out, out


def test_shipped_binaries_have_no_fault_injection(host):
    """The `fault-injection` feature's trigger (src/fmi/fault.rs) is absent from what ships."""
    _, args, _ = host
    for so in (args[0], args[2]):
        blob = open(so, "rb").read()
        assert b"crf fault injection" not in blob, so
    # The FMUs carry the stripped copy of this build (scripts/platform-libs.sh): its symbols.
    symbols = subprocess.run(["nm", "-C", LIB], capture_output=True, text=True).stdout
    assert "crf::fmi" in symbols, "no symbol table to search"
    assert "fmi::fault" not in symbols and "fmi2::fault" not in symbols, LIB
