"""A hostile C host (tests/c/hostile.c) against the .so files of the built FMUs: NULL and foreign
instances, NULL arrays, impossible lengths, unknown and duplicate value references, wrong types,
NaN/Inf, absurd step sizes and communication points, odd instance names and resource locations,
a host that frees its name buffer, format strings in messages; under valgrind. Then 10^6
closed-loop steps natively. Also: the shipped binaries carry no fault-injection trigger."""

import os
import shutil
import subprocess

import pytest
from fmpy import extract, read_model_description

from conftest import ROOT
from test_c_abi import FMI_HEADERS, LIB, STRICT, run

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


def test_hostile_host_under_valgrind(host):
    exe, args, _ = host
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is required for this test (it is on every machine of this kind)")
    p = subprocess.run(["valgrind", "--error-exitcode=99", "--leak-check=full",
                        "--errors-for-leak-kinds=definite", str(exe), "all", *args],
                       capture_output=True, text=True)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out
    assert "ERROR SUMMARY: 0 errors" in out, out
    assert "hostile all: 0 failures" in out, out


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
