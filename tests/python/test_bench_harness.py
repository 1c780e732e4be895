"""The FMI overhead benchmarks cannot rot: benches/fmi_overhead.sh compiles the C harness with
-Wall -Wextra -Werror -pedantic against the official headers and runs it briefly (every call
must return fmi2OK) on the release library and on the binary inside the FMU; the fmpy loop
runs a few steps. No timing is asserted (timings are for `make bench-fmi`)."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPT = os.path.join(ROOT, "benches", "fmi_overhead.sh")
BENCHES = ["plant fmi2SetReal", "plant fmi2GetReal", "controller fmi2SetReal",
           "controller fmi2GetReal", "plant fmi2DoStep", "controller fmi2DoStep", "closed loop"]


def harness(tmp_path, *args):
    env = {**os.environ, "PY": sys.executable, "OUT": str(tmp_path)}
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, env=env)


@pytest.mark.parametrize("source", [[], ["--from-fmu"]], ids=["libcrf.so", "fmu"])
def test_c_harness_builds_strictly_and_every_call_returns_ok(fmus, tmp_path, source):
    p = harness(tmp_path, "--quick", *source)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.rstrip().endswith("all calls returned fmi2OK")
    for name in BENCHES:
        assert any(line.startswith(name) and "median" in line for line in p.stdout.splitlines()), name
    assert p.stderr == "", "nothing was logged: no call failed"


def test_c_harness_fails_on_a_failing_call(fmus, tmp_path):
    assert harness(tmp_path, "--quick").returncode == 0
    exe = os.path.join(tmp_path, "fmi_overhead")
    lib = os.path.join(ROOT, "target", "release", "libcrf.so")
    p = subprocess.run([exe, lib, "{00000000-0000-0000-0000-000000000000}", "x", "--quick"],
                       capture_output=True, text=True)
    assert p.returncode == 3
    assert "matches no model" in p.stderr and "fmi2Instantiate(plant) failed" in p.stderr


def test_fmpy_loop_runs(fmus):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "benches", "fmpy_loop.py"),
                        "--seconds", "0.05", "--runs", "1"], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "fmpy plain FMU2Slave" in p.stdout and "fmpy raw ctypes" in p.stdout
