"""The C closed-loop hosts (tests/c/fmi2_closed_loop.c, tests/c/fmi3_closed_loop.c) as the
foreign-platform tests run them: the libraries taken out of the built .fmu files, the host's
arguments from the model descriptions, and its CSV checked sample by sample against the native
runner (`crf simulate`). Shared by test_wine.py (x86_64-windows under wine) and test_qemu.py
(aarch64-linux under qemu-aarch64); docs/platforms.md describes both."""

import os
import subprocess
import time
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import CONTROLLER, ROBOT, ROOT, enumeration_items
# native_run: every signal of `crf simulate --out` for one algorithm.
from test_fmi3 import ALGORITHMS, CONTROLLER3, ROBOT3, native_run  # noqa: F401

FMUS = {"2.0": (ROBOT, CONTROLLER), "3.0": (ROBOT3, CONTROLLER3)}
HOSTS = {"2.0": os.path.join(ROOT, "tests", "c", "fmi2_closed_loop.c"),
         "3.0": os.path.join(ROOT, "tests", "c", "fmi3_closed_loop.c")}
TOLERANCE = 1e-12  # rad, at every sample
VARIABLES = {"robot": ["u_F1", "u_F2", "theta", "phi", "theta_dot", "phi_dot"],
             "ctrl": ["theta", "phi", "theta_dot", "phi_dot", "u_F1", "u_F2", "e1_1", "e1_2",
                      "k_b1", "k_b2", "k_c1", "k_c2", "bound_ok", "algorithm"]}


def unpack(version, folder, ext, into, tools):
    """{model: (path, model description)} of the FMI `version` FMUs' binaries/`folder`
    libraries, written to `into`; fails (not skips) when an FMU lacks them, since `tools`, the
    tools to run them, are on the host and `make fmu` should have built them."""
    out = {}
    into.mkdir(parents=True, exist_ok=True)
    for fmu in FMUS[version]:
        if not os.path.exists(fmu):
            pytest.fail(f"{fmu} is missing: run `make fmu` first")
        md = read_model_description(fmu)
        model = md.coSimulation.modelIdentifier
        with zipfile.ZipFile(fmu) as z:
            name = f"binaries/{folder}/{model}.{ext}"
            if name not in z.namelist():
                pytest.fail(f"{fmu} has no {name} although {tools} are here: `make fmu` "
                            "should have built it (its output says why not)")
            path = into / f"{model}.{ext}"
            path.write_bytes(z.read(name))
        out[model] = (path, md)
    return out


def vr_args(md, key, names):
    """`key.name=vr` for each of `names`: how the C hosts take their value references."""
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return [f"{key}.{n}={vrs[n]}" for n in names]


def args(libs, csv, algorithm, version, lib_name=str):
    """The host's command line after the executable; lib_name turns a library's path into what
    the host is to open (a bare file name under wine)."""
    robot, ctrl = libs["ContinuumRobot"], libs["AftcController"]
    vrs = vr_args(robot[1], "robot", VARIABLES["robot"]) + vr_args(ctrl[1], "ctrl",
                                                                    VARIABLES["ctrl"])
    head = [lib_name(robot[0]), robot[1].guid, lib_name(ctrl[0]), ctrl[1].guid, str(csv), "60"]
    if version == "3.0":
        head.append(str(enumeration_items(FMUS[version][1], "Algorithm")[algorithm]))
    else:
        assert algorithm == "aftc", "tests/c/fmi2_closed_loop.c runs AFTC only"
    return head + vrs


def timed(cmd, **kw):
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900, **kw)
    seconds = time.perf_counter() - start
    assert p.returncode == 0, f"{' '.join(map(str, cmd))}\n{p.stdout}\n{p.stderr}"
    return p.stdout, seconds


def check(stdout, csv, ref, algorithm):
    """The host's run against the native one: the same clock, e1 within TOLERANCE at every one
    of the 60 001 samples, and for AFTC e1 strictly inside its bounds throughout. Returns the
    largest |delta e1| in rad."""
    assert "closed loop: 60001 samples to t = 60.000000 s" in stdout, stdout
    w = np.genfromtxt(csv, delimiter=",", names=True)
    assert len(w) == len(ref["time"]) == 60001
    assert np.array_equal(w["time"], ref["time"]), "the same clock t_k on both"
    worst = 0.0
    for i in ("1", "2"):
        e1 = w["e1_" + i]
        delta = np.abs(e1 - ref["e1_" + i])
        assert delta.max() <= TOLERANCE, f"e1_{i}: max |delta| {delta.max():.3g} rad at " \
                                         f"sample {int(delta.argmax())}"
        worst = max(worst, float(delta.max()))
        if algorithm == "aftc":
            assert np.all(w["k_b" + i] < e1) and np.all(e1 < w["k_c" + i]), \
                f"e1_{i} left the bounds"
    if algorithm == "aftc":
        assert "0 outside the bounds" in stdout and w["bound_ok"].min() == 1.0, stdout
    return worst
