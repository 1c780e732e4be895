"""The C/C++ archives of `make dist` (docs/platforms.md), used the way the docs say: the paper
scenario of examples/c/closed_loop.c compiled against each archive's headers and library and run,
its RMSE against `crf simulate`. Linux x86-64 natively, Linux aarch64 cross-compiled and run under
qemu-aarch64; Windows with mingw under wine, once through the
MinGW import library and once through an import library made from the archive's .def file (what
MSVC's `lib /def:` does), so a missing export in the .def fails the link. The macOS archive can
only be read here: its contents are checked."""

import os
import shutil
import subprocess
import tarfile
import zipfile

import pytest

from conftest import ROOT, crate_package
from test_c_abi import STRICT, run
from test_qemu import CROSS_GCC, QEMU, SYSROOT
from test_wine import MINGW, wine_loader

DIST = os.path.join(ROOT, "dist")
VERSION = crate_package()["version"]
EXAMPLE = os.path.join(ROOT, "examples", "c", "closed_loop.c")
HEADERS = ["include/crf.h", "include/crf_fmi2.h"]


def archive(name):
    path = os.path.join(DIST, name)
    if not os.path.exists(path):
        pytest.fail(f"{path} is missing: `make dist` writes it (make py-test runs it)")
    return path


def summary(text):
    return {k.strip(): v.strip() for k, v in
            (line.split("=", 1) for line in text.splitlines() if "=" in line)}


def check_rmse(out, native):
    s, ref = summary(out), native("aftc")
    assert s["samples"] == "60001" and s["samples_outside_bounds"] == "0", out
    for key in ("rmse_theta", "rmse_phi"):
        assert abs(float(s[key]) - ref[key]) < 1e-12, (key, s[key], ref[key])


@pytest.mark.parametrize("arch", ["x86_64", "aarch64"])
def test_linux_archive_links_and_runs(tmp_path, native, arch):
    name = f"crf-{VERSION}-linux-{arch}"
    cc, runner = "gcc", []
    if arch == "aarch64":
        cc, runner = CROSS_GCC, [QEMU, "-L", SYSROOT]
        if not (shutil.which(CROSS_GCC) and shutil.which(QEMU)):
            pytest.skip(f"LOUD SKIP: {CROSS_GCC} or {QEMU} not installed (`make sysdeps` "
                        "installs them as root): the aarch64 archive was not tried")
    with tarfile.open(archive(name + ".tar.gz")) as t:
        t.extractall(tmp_path, filter="data")
    d = tmp_path / name
    assert sorted(str(p.relative_to(d)) for p in d.rglob("*") if p.is_file()) == \
        sorted(HEADERS + ["lib/libcrf.so"])
    exe = d / "bin" / "closed_loop"
    exe.parent.mkdir()
    run([cc, "-std=c99", *STRICT, "-O2", "-I", str(d / "include"), EXAMPLE, "-L", str(d / "lib"),
         "-lcrf", "-Wl,-rpath,$ORIGIN/../lib", "-lm", "-o", str(exe)])
    check_rmse(run([*runner, str(exe)]), native)


@pytest.fixture(scope="module")
def windows(tmp_path_factory):
    wine = wine_loader()
    if not (shutil.which(MINGW) and wine):
        pytest.skip("LOUD SKIP: mingw-w64 or wine64 not installed (`make sysdeps` installs them "
                    "as root): the Windows archive was not tried")
    d = tmp_path_factory.mktemp("dist-win")
    name = f"crf-{VERSION}-windows-x86_64"
    with zipfile.ZipFile(archive(name + ".zip")) as z:
        z.extractall(d)
    root = d / name
    assert sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()) == \
        sorted(HEADERS + ["bin/crf.dll", "lib/crf.def", "lib/libcrf.dll.a"])
    run([MINGW, "-shared", "-O2", "-o", str(root / "bin" / "bcryptprimitives.dll"),
         os.path.join(ROOT, "tests", "c", "wine_bcryptprimitives.c"), "-ladvapi32"])
    env = dict(os.environ, WINEPREFIX=str(d / "prefix"), WINEDEBUG="-all",
               WINEDLLOVERRIDES="mscoree=d;mshtml=d")
    return root, wine, env


@pytest.mark.parametrize("implib", ["mingw", "def"])
def test_windows_archive_links_and_runs_under_wine(windows, implib, native):
    root, wine, env = windows
    lib = root / "lib"
    if implib == "def":
        # lib.exe /def:crf.def /machine:x64 /out:crf.lib, done by binutils' dlltool here.
        made = root / "made-from-def"
        made.mkdir(exist_ok=True)
        run(["x86_64-w64-mingw32-dlltool", "-d", str(lib / "crf.def"), "-D", "crf.dll",
             "-l", str(made / "crf.lib")])
        link = [str(made / "crf.lib")]
    else:
        link = ["-L", str(lib), "-lcrf"]
    # The executable beside crf.dll, where Windows looks first.
    exe = root / "bin" / f"closed_loop_{implib}.exe"
    run([MINGW, "-std=c99", *STRICT, "-O2", "-I", str(root / "include"), EXAMPLE, *link,
         "-o", str(exe)])
    p = subprocess.run([wine, str(exe)], cwd=root / "bin", env=env, capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    check_rmse(p.stdout, native)


def test_macos_archive_holds_the_universal_dylib():
    name = f"crf-{VERSION}-macos-universal"
    with tarfile.open(archive(name + ".tar.gz")) as t:
        files = sorted(m.name[len(name) + 1:] for m in t.getmembers() if m.isfile())
        dylib = t.extractfile(f"{name}/lib/libcrf.dylib").read()
    assert files == sorted(HEADERS + ["lib/libcrf.dylib"])
    assert dylib[:4] == bytes.fromhex("cafebabe"), "not a universal Mach-O file"
