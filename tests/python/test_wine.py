"""The win64 DLLs of the built FMUs, really run: C hosts compiled with mingw-w64 and run under
wine (docs/platforms.md), each LoadLibrary'ing the DLLs taken out of the .fmu files.

(a) tests/c/fmi2_closed_loop.c: the paper scenario (AFTC, 60 s, 1 ms) through the fmi2 calls;
    e1 agrees with the native Linux runner at every sample to 1e-12 rad (msvcrt's libm may round
    differently in the last bits; measured bit for bit since the RK6 plant) and stays strictly
    inside the bounds.
(a') tests/c/fmi3_closed_loop.c on the x86_64-windows DLLs of fmu/fmi3/*.fmu: the same through
    the fmi3 calls, for AFTC, PID and AFFTC (bounds for AFTC).
(b) tests/c/hostile.c, every check passing.
(c) tests/c/fmi2_threads.c: four threads, the same work gives the same bits (the host checks),
    and the same phi as the Linux build of the same host.

Wine 8 lacks bcryptprimitives.dll, which Rust's std imports on Windows 10+: a shim built from
tests/c/wine_bcryptprimitives.c sits beside the hosts (test only, never in an FMU)."""

import os
import shutil
import subprocess
from types import SimpleNamespace

import pytest

from closed_loop_host import (ALGORITHMS, HOSTS, args, check, native_run, timed, unpack,
                              vr_args)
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
    tools = f"{MINGW} and wine"
    libs = {"2.0": unpack("2.0", "win64", "dll", d, tools),
            "3.0": unpack("3.0", "x86_64-windows", "dll", d / "fmi3", tools)}
    guids = {model: md for model, (_, md) in libs["2.0"].items()}
    run([MINGW, "-shared", "-O2", "-Wall", "-Werror", "-o", str(d / "bcryptprimitives.dll"),
         os.path.join(C, "wine_bcryptprimitives.c"), "-ladvapi32"])
    env = dict(os.environ, WINEPREFIX=str(d / "prefix"), WINEDEBUG="-all",
               # No Mono or Gecko installer prompt on the first start of a fresh prefix.
               WINEDLLOVERRIDES="mscoree=d;mshtml=d")

    def wine_run(exe, *args):
        # Plain DLL names, found in the executable's folder as LoadLibrary searches it first.
        return subprocess.run([wine, str(exe), *args], cwd=d, env=env, capture_output=True,
                              text=True, timeout=900)

    def wine_timed(exe, *args):
        """(stdout, wall seconds) of a run that must succeed."""
        return timed([wine, str(exe), *args], cwd=d, env=env)

    return SimpleNamespace(dir=d, mds=guids, libs=libs, run=wine_run, timed=wine_timed)


def mingw(src, exe, *extra):
    """-static: the host needs no MinGW runtime DLL either (winpthreads included)."""
    run([MINGW, "-std=c99", *STRICT, "-O2", "-I", FMI_HEADERS, "-I", C, src, "-o", str(exe),
         "-static", *extra])


def test_paper_scenario_under_wine_matches_the_native_runner(win, tmp_path):
    exe = win.dir / "fmi2_closed_loop.exe"
    mingw(HOSTS["2.0"], exe)
    csv = win.dir / "aftc.csv"
    out, seconds = win.timed(exe, *args(win.libs["2.0"], csv.name, "aftc", "2.0",
                                        lambda p: p.name))
    worst = check(out, csv, native_run("aftc", tmp_path), "aftc")
    print(f"\nFMI 2.0 win64 under wine, aftc: max |de1| = {worst:.3g} rad, {seconds:.1f} s")


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_fmi3_closed_loop_under_wine_matches_the_native_runner(win, algorithm, tmp_path):
    exe = win.dir / "fmi3_closed_loop.exe"
    if not exe.exists():
        mingw(HOSTS["3.0"], exe)
    csv = win.dir / f"fmi3-{algorithm}.csv"
    # Relative to the executable's folder, where LoadLibrary also finds the shim.
    out, seconds = win.timed(exe, *args(win.libs["3.0"], csv.name, algorithm, "3.0",
                                        lambda p: f"fmi3\\{p.name}"))
    worst = check(out, csv, native_run(algorithm, tmp_path), algorithm)
    print(f"\nFMI 3.0 x86_64-windows under wine, {algorithm}: max |de1| = {worst:.3g} rad, "
          f"{seconds:.1f} s")


def test_hostile_host_under_wine(win):
    d, mds, wine_run = win.dir, win.mds, win.run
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
    d, mds, wine_run = win.dir, win.mds, win.run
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
