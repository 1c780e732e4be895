"""The win64 DLLs of the built FMUs, really run: C hosts compiled with mingw-w64 and run under
wine (docs/platforms.md), each LoadLibrary'ing the DLLs taken out of the .fmu files.

(a) tests/c/fmi2_closed_loop.c: the paper scenario (AFTC, 60 s, 1 ms) through the fmi2 calls;
    e1 agrees with the native Linux runner at every sample to 1e-12 rad (msvcrt's libm rounds
    differently in the last bits, so not bit for bit) and stays strictly inside the bounds.
(b) tests/c/hostile.c, every check passing.
(c) tests/c/fmi2_threads.c: four threads, the same work gives the same bits (the host checks),
    and the same phi as the Linux build of the same host.

Wine 8 lacks bcryptprimitives.dll, which Rust's std imports on Windows 10+: a shim built from
tests/c/wine_bcryptprimitives.c sits beside the hosts (test only, never in an FMU)."""

import os
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import ROOT
from test_c_abi import FMI_HEADERS, LIB, STRICT, run
from test_hostile import NAMES

MINGW = "x86_64-w64-mingw32-gcc"
C = os.path.join(ROOT, "tests", "c")


def wine_loader():
    """Debian's wine64 keeps its loader off PATH (in /usr/lib/wine)."""
    for candidate in ("wine64", "wine", "/usr/lib/wine/wine64"):
        path = shutil.which(candidate) or (candidate if os.access(candidate, os.X_OK) else None)
        if path:
            return path
    return None


@pytest.fixture(scope="module")
def win(fmus, tmp_path_factory):
    """A folder with both DLLs out of the FMUs, the shim, and a run(exe, args) under wine."""
    wine = wine_loader()
    missing = [name for name, found in ((MINGW, shutil.which(MINGW)), ("wine64", wine))
               if not found]
    if missing:
        pytest.skip(f"LOUD SKIP: {', '.join(missing)} not installed (Debian gcc-mingw-w64-x86-64,"
                    " wine64; `make sysdeps` installs them as root): the Windows DLLs were not run")
    d = tmp_path_factory.mktemp("wine")
    guids = {}
    for fmu in fmus:
        md = read_model_description(fmu)
        model = md.coSimulation.modelIdentifier
        with zipfile.ZipFile(fmu) as z:
            name = f"binaries/win64/{model}.dll"
            if name not in z.namelist():
                pytest.fail(f"{fmu} has no {name} although mingw and wine are here: "
                            "`make fmu` should have built it (its output says why not)")
            (d / f"{model}.dll").write_bytes(z.read(name))
        guids[model] = md
    run([MINGW, "-shared", "-O2", "-Wall", "-Werror", "-o", str(d / "bcryptprimitives.dll"),
         os.path.join(C, "wine_bcryptprimitives.c"), "-ladvapi32"])
    env = dict(os.environ, WINEPREFIX=str(d / "prefix"), WINEDEBUG="-all",
               # No Mono or Gecko installer prompt on the first start of a fresh prefix.
               WINEDLLOVERRIDES="mscoree=d;mshtml=d")

    def wine_run(exe, *args):
        # Plain DLL names, found in the executable's folder as LoadLibrary searches it first.
        return subprocess.run([wine, str(exe), *args], cwd=d, env=env, capture_output=True,
                              text=True, timeout=900)

    return d, guids, wine_run


def mingw(src, exe, *extra):
    """-static: the host needs no MinGW runtime DLL either (winpthreads included)."""
    run([MINGW, "-std=c99", *STRICT, "-O2", "-I", FMI_HEADERS, "-I", C, src, "-o", str(exe),
         "-static", *extra])


def vr_args(md, key, names):
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return [f"{key}.{n}={vrs[n]}" for n in names]


def test_paper_scenario_under_wine_matches_the_native_runner(win, native_trajectory):
    d, mds, wine_run = win
    exe = d / "fmi2_closed_loop.exe"
    mingw(os.path.join(C, "fmi2_closed_loop.c"), exe)
    robot, ctrl = mds["ContinuumRobot"], mds["AftcController"]
    args = (["ContinuumRobot.dll", robot.guid, "AftcController.dll", ctrl.guid, "aftc.csv", "60"]
            + vr_args(robot, "robot", ["u_F1", "u_F2", "theta", "phi", "theta_dot", "phi_dot"])
            + vr_args(ctrl, "ctrl", ["theta", "phi", "theta_dot", "phi_dot", "u_F1", "u_F2",
                                     "e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2", "bound_ok",
                                     "algorithm"]))
    p = wine_run(exe, *args)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "closed loop: 60001 samples to t = 60.000000 s, 0 outside the bounds" in p.stdout
    w = np.genfromtxt(d / "aftc.csv", delimiter=",", names=True)
    ref = native_trajectory
    assert len(w) == len(ref["time"]) == 60001
    assert np.array_equal(w["time"], ref["time"]), "the same clock t_k on both"
    for i in ("1", "2"):
        e1 = w["e1_" + i]
        delta = np.abs(e1 - ref["e1_" + i])
        assert delta.max() <= 1e-12, f"e1_{i}: max |delta| {delta.max():.3g} rad at sample " \
                                     f"{int(delta.argmax())}"
        assert np.all(w["k_b" + i] < e1) and np.all(e1 < w["k_c" + i]), f"e1_{i} left the bounds"
    assert w["bound_ok"].min() == 1.0


def test_hostile_host_under_wine(win):
    d, mds, wine_run = win
    exe = d / "hostile.exe"
    mingw(os.path.join(C, "hostile.c"), exe, "-pthread", "-lm")  # clock_gettime: winpthreads
    args = []
    for model, key in (("ContinuumRobot", "robot"), ("AftcController", "ctrl")):
        md = mds[model]
        outs = [str(v.valueReference) for v in md.modelVariables
                if v.causality == "output" and v.type == "Real"]
        args.append((f"{model}.dll", md.guid,
                     vr_args(md, key, NAMES[key]) + [f"{key}.outputs={','.join(outs)}"]))
    p = wine_run(exe, "all", args[0][0], args[0][1], args[1][0], args[1][1],
                 *args[0][2], *args[1][2])
    out = p.stdout + p.stderr
    assert "hostile all: 0 failures" in out, out
    assert p.returncode == 0, out


def test_four_threads_under_wine_agree_with_each_other_and_with_linux(win, tmp_path):
    d, mds, wine_run = win
    exe = d / "fmi2_threads.exe"
    src = os.path.join(C, "fmi2_threads.c")
    mingw(src, exe, "-pthread")
    guids = [mds["ContinuumRobot"].guid, mds["AftcController"].guid]
    p = wine_run(exe, "ContinuumRobot.dll", *guids, "2000")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "4 threads x 2000 steps" in p.stdout, p.stdout
    linux = tmp_path / "fmi2_threads"
    run(["gcc", "-std=c99", *STRICT, "-O2", "-pthread", "-I", FMI_HEADERS, src, "-ldl",
         "-o", str(linux)])
    native = run([str(linux), LIB, *guids, "2000"])
    # phi printed to 1e-9 rad on each: the two builds of one host on one scenario.
    assert p.stdout.strip() == native.strip()
