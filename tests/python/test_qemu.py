"""The aarch64-linux libraries of the built FMUs, really run: C hosts cross-compiled with Debian's
aarch64-linux-gnu-gcc and run under qemu-aarch64 (user mode, the cross glibc as its root), each
dlopen'ing the .so files taken out of the .fmu files (docs/platforms.md).

(a) tests/c/fmi3_closed_loop.c on fmu/fmi3/*.fmu, binaries/aarch64-linux/: the paper scenario
    (60 s, 1 ms) for AFTC, PID and AFFTC through the fmi3 calls; e1 agrees with the native runner
    at every sample to 1e-12 rad, and under AFTC stays strictly inside the bounds. The same host
    built natively on the x86_64-linux libraries is held to the same.
(b) tests/c/fmi2_closed_loop.c on fmu/*.fmu, binaries/aarch64-linux/ (FMI 2.0.4's name for the
    platform): the same for AFTC through the fmi2 calls."""

import os
import shutil

import pytest

from closed_loop_host import ALGORITHMS, HOSTS, args, check, native_run, timed, unpack
from test_c_abi import FMI_HEADERS, STRICT, run

CROSS_GCC = "aarch64-linux-gnu-gcc"
QEMU = "qemu-aarch64"
SYSROOT = "/usr/aarch64-linux-gnu"  # libc6-arm64-cross: ld-linux-aarch64.so.1, libc, libgcc_s
C = os.path.dirname(HOSTS["3.0"])


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    missing = [t for t in (CROSS_GCC, QEMU) if not shutil.which(t)]
    if missing or not os.path.isdir(SYSROOT):
        pytest.skip(f"LOUD SKIP: {', '.join(missing) or SYSROOT} not installed (Debian "
                    "gcc-aarch64-linux-gnu, libc6-dev-arm64-cross, qemu-user; `make fmu` and "
                    "`make sysdeps` install them as root): the aarch64-linux binaries were not run")
    d = tmp_path_factory.mktemp("qemu")
    libs = {v: unpack(v, "aarch64-linux", "so", d / f"fmi{v[0]}", f"{CROSS_GCC} and {QEMU}")
            for v in ("2.0", "3.0")}
    hosts = {}
    for version, src in HOSTS.items():
        exe = d / f"fmi{version[0]}_closed_loop"
        run([CROSS_GCC, "-std=c99", *STRICT, "-O2", "-I", FMI_HEADERS, "-I", C, src, "-ldl",
             "-o", str(exe)])
        hosts[version] = exe
    return d, libs, hosts


def qemu(exe, *rest):
    return [QEMU, "-L", SYSROOT, str(exe), *rest]


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_fmi3_closed_loop_under_qemu_matches_the_native_runner(arm, algorithm, tmp_path):
    d, libs, hosts = arm
    csv = tmp_path / "qemu.csv"
    out, seconds = timed(qemu(hosts["3.0"], *args(libs["3.0"], csv, algorithm, "3.0")))
    worst = check(out, csv, native_run(algorithm, tmp_path), algorithm)
    print(f"\nFMI 3.0 aarch64-linux under qemu, {algorithm}: max |de1| = {worst:.3g} rad, "
          f"{seconds:.1f} s")


def test_fmi2_closed_loop_under_qemu_matches_the_native_runner(arm, tmp_path):
    d, libs, hosts = arm
    csv = tmp_path / "qemu.csv"
    out, seconds = timed(qemu(hosts["2.0"], *args(libs["2.0"], csv, "aftc", "2.0")))
    worst = check(out, csv, native_run("aftc", tmp_path), "aftc")
    print(f"\nFMI 2.0 aarch64-linux under qemu, aftc: max |de1| = {worst:.3g} rad, {seconds:.1f} s")


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_fmi3_closed_loop_natively_matches_the_native_runner(fmus, algorithm, tmp_path):
    """The reference for the foreign runs: the same host on the x86_64-linux libraries."""
    libs = unpack("3.0", "x86_64-linux", "so", tmp_path / "lib", "gcc")
    exe = tmp_path / "fmi3_closed_loop"
    run(["gcc", "-std=c99", *STRICT, "-O2", "-I", FMI_HEADERS, "-I", C, HOSTS["3.0"], "-ldl",
         "-o", str(exe)])
    csv = tmp_path / "native-host.csv"
    out, seconds = timed([str(exe), *args(libs, csv, algorithm, "3.0")])
    worst = check(out, csv, native_run(algorithm, tmp_path), algorithm)
    print(f"\nFMI 3.0 x86_64-linux, native host, {algorithm}: max |de1| = {worst:.3g} rad, "
          f"{seconds:.1f} s")
