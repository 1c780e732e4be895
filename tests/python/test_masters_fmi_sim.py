"""fmi-sim 0.7.0 (the Rust crate, `make interop` installs it into the tool cache) as the master
of one FMU: ContinuumRobot.fmu alone for 60 s at h = 1 ms under a constant commanded force, against the
native plant through the C API (tests/c/plant_constant_input.c) on the same clock t_k = k h.
Same code, same times, one master and no coupling: the trajectories must agree to 1e-12."""

import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import ROBOT, ROOT
from interop import H, T_END, Stopwatch

# Where the Makefile's $(TOOLS) puts it: the cache outside the clone, keyed by version.
TOOLS = os.environ.get("CRF_TOOLS") or os.path.join(os.path.expanduser("~"), ".cache", "crf-tools")
FMI_SIM = os.path.join(TOOLS, "fmi-sim-0.7.0", "bin", "fmi-sim")
LIB_DIR = os.path.join(ROOT, "target", "release")
FORCE = (3.0, 1.0)  # N; the paper scenario's faults act on it from 10 s
STATE = ["theta", "phi", "theta_dot", "phi_dot"]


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


def test_fmi_sim_runs_the_plant_under_a_constant_force_like_the_native_plant(
        fmus, fmi_sim, tmp_path):
    out = tmp_path / "fmi_sim.csv"
    with Stopwatch() as clock:
        subprocess.run([fmi_sim, "-q", "--model", ROBOT, "-o", str(out), "co-simulation",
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
        assert diffs[name] <= 1e-12, f"{name}: max |fmi-sim - native| = {diffs[name]:.3g}"
    assert np.ptp(run["theta"]) > 0.5  # the plant really moved
    print(f"[interop] fmi-sim (plant alone, u_F = {FORCE} N): max|diff| "
          + ", ".join(f"{k} {v:.1e}" for k, v in diffs.items()) + f"; {clock.seconds:.1f} s")
