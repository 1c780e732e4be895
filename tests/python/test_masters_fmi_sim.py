"""fmi-sim 0.7.0 (the Rust crate, `make interop` installs it into the tool cache) as the master
of one FMU: ContinuumRobot.fmu, FMI 2.0 and FMI 3.0, alone for 60 s at h = 1 ms under a constant
commanded force, against the native plant through the C API (tests/c/plant_constant_input.c) on
the same clock t_k = k h. Same code, same times, one master and no coupling: the trajectories
must agree to 1e-12. And ClosedLoop.fmu, which needs no input, in the paper scenario against the
native runner, like test_closed_loop_fmu.py runs it in fmpy.

fmi-sim's FMI 3.0 reader (fmi-schema 0.8.0) refuses the `unit` and `nominal` attributes of a
Float64 variable, which FMI 3.0 allows (fmi3RealBaseAttributes, fmi3RealVariableAttributes),
with `unknown field "unit" in element "FmiFloat64"` (and "nominal"): it runs a copy of the
FMI 3.0 FMU whose variables carry neither, the only change.
Its FMI 3.0 loop also steps by (k+1) h - k h where its FMI 2.0 loop steps by h: every point t_k
is the same, but 59 992 of the 60 000 steps are up to 4.8e-15 s longer or shorter than h. That
moved the state by up to 4.5e-11 (phi_dot) over 60 s (an FMU3Slave loop taking fmi-sim's steps
reproduced its run to the bit); FMI 3.0 is allowed 1e-10."""

import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest

from conftest import ROBOT, ROOT
from interop import H, SAMPLES, T_END, Stopwatch, check_against_native, lag_tolerance, report
from lxml import etree
from test_closed_loop_fmu import CLOCK

ROBOT3 = os.path.join(ROOT, "fmu", "fmi3", "ContinuumRobot.fmu")
CLOSED_LOOP = os.path.join(ROOT, "fmu", "ClosedLoop.fmu")

# Where the Makefile's $(TOOLS) puts it: the cache outside the clone, keyed by version.
TOOLS = os.environ.get("CRF_TOOLS") or os.path.join(os.path.expanduser("~"), ".cache", "crf-tools")
FMI_SIM = os.path.join(TOOLS, "fmi-sim-0.7.0", "bin", "fmi-sim")
LIB_DIR = os.path.join(ROOT, "target", "release")
FORCE = (3.0, 1.0)  # N; the paper scenario's faults act on it from 10 s
STATE = ["theta", "phi", "theta_dot", "phi_dot"]
TOL = {"2.0": 1e-12, "3.0": 1e-10}  # rad, rad/s (module docstring)


def libclang_installed():
    p = subprocess.run(["dpkg-query", "-W", "-f=${Status}", "libclang-dev"],
                       capture_output=True, text=True)
    return "ok installed" in p.stdout


@pytest.fixture(scope="module")
def fmi_sim():
    if not os.path.exists(FMI_SIM):
        if shutil.which("dpkg-query") and not libclang_installed():
            pytest.skip("fmi-sim is not built: it needs the Debian package libclang-dev, which "
                        "`make sysdeps` installs when run as root")
        pytest.fail(f"{FMI_SIM} is missing: `make interop` builds it")
    return FMI_SIM


def native_plant(tmp_path):
    exe = tmp_path / "plant_constant_input"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic",
                    "-I", os.path.join(ROOT, "include"),
                    os.path.join(ROOT, "tests", "c", "plant_constant_input.c"),
                    "-L", LIB_DIR, "-lcrf", f"-Wl,-rpath,{LIB_DIR}", "-lm", "-o", str(exe)],
                   check=True)
    out = tmp_path / "native.csv"
    with open(out, "w") as f:
        subprocess.run([str(exe), *map(str, FORCE), str(T_END)], check=True, stdout=f)
    return np.genfromtxt(out, delimiter=",", names=True)


def without_variable_units(fmu, out):
    """A copy of `fmu` whose model variables have no `unit` and `nominal` attributes (module
    docstring)."""
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            data = src.read(info)
            if info.filename == "modelDescription.xml":
                root = etree.fromstring(data)
                for v in root.find("ModelVariables"):
                    v.attrib.pop("unit", None)
                    v.attrib.pop("nominal", None)
                data = etree.tostring(root, xml_declaration=True, encoding="UTF-8")
            dst.writestr(info, data)
    return str(out)


@pytest.mark.parametrize("fmi", ["2.0", "3.0"])
def test_fmi_sim_runs_the_plant_under_a_constant_force_like_the_native_plant(
        fmus, fmi_sim, tmp_path, fmi):
    if fmi == "2.0":
        model = ROBOT
    elif not os.path.exists(ROBOT3):
        pytest.fail(f"{ROBOT3} is missing: run `make fmu` first")
    else:
        model = without_variable_units(ROBOT3, tmp_path / "ContinuumRobot.fmu")
    out = tmp_path / "fmi_sim.csv"
    with Stopwatch() as clock:
        subprocess.run([fmi_sim, "-q", "--model", model, "-o", str(out), "co-simulation",
                        "--step", str(H), "--output-interval", str(H), "-n", "0",
                        "-f", str(T_END), "--init-values", f"u_F1={FORCE[0]}",
                        "--init-values", f"u_F2={FORCE[1]}"],
                       check=True, capture_output=True)
    run = np.genfromtxt(out, delimiter=",", names=True)
    ref = native_plant(tmp_path)
    assert len(run) == len(ref) == int(round(T_END / H)) + 1
    assert np.array_equal(run["time"], ref["time"])
    # The force arrived: applied unchanged until the faults start at 10 s, then rho u + bias.
    before = (run["time"] > 0) & (run["time"] < 10.0 - H / 2)
    assert np.all(run["u1"][before] == FORCE[0]) and np.all(run["u2"][before] == FORCE[1])
    assert np.all(run["u1"][run["time"] >= 10.0] != FORCE[0])
    diffs = {}
    for name in STATE:
        diffs[name] = float(np.max(np.abs(run[name] - ref[name])))
        assert diffs[name] <= TOL[fmi], f"{name}: max |fmi-sim - native| = {diffs[name]:.3g}"
    assert np.ptp(run["theta"]) > 0.5  # the plant really moved
    print(f"[interop] fmi-sim, FMI {fmi} plant alone, u_F = {FORCE} N: max|diff| "
          + ", ".join(f"{k} {v:.1e}" for k, v in diffs.items()) + f"; {clock.seconds:.1f} s")


def test_fmi_sim_runs_closed_loop_fmu_like_the_native_runner(fmi_sim, native_trajectory, tmp_path):
    if not os.path.exists(CLOSED_LOOP):
        pytest.fail(f"{CLOSED_LOOP} is missing: run `make fmu` first")
    model = without_variable_units(CLOSED_LOOP, tmp_path / "ClosedLoop.fmu")
    out = tmp_path / "fmi_sim.csv"
    with Stopwatch() as clock:
        subprocess.run([fmi_sim, "-q", "--model", model, "-o", str(out), "co-simulation",
                        "--step", str(H), "--output-interval", str(H), "-n", "0",
                        "-f", str(T_END)], check=True, capture_output=True)
    data = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding=None)
    run = {n: data[n] for n in data.dtype.names}
    assert len(data) == SAMPLES and run["bound_ok"].dtype == bool
    ref = native_trajectory
    stats = check_against_native("fmi-sim ClosedLoop.fmu", run, ref, lag_tolerance(ref))
    report("fmi-sim, ClosedLoop.fmu", stats, clock.seconds)
    # The container's own fixed step sets the clock, whatever steps fmi-sim takes.
    assert all(s["max_diff"] <= CLOCK for s in stats.values())
