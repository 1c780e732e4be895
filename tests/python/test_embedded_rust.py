"""The bare-metal Rust firmware (examples/embedded/rust): crf's plant and AFTC controller in the
paper scenario's closed loop, built for thumbv7em-none-eabihf with the Cortex-M7's
double-precision FPU and run under qemu-system-arm (mps2-an500), against `crf simulate` on the
host. The firmware is built to print t and e1 as IEEE 754 bits at every sample; each must have
the host's t bit for bit and e1 within TOLERANCE, and the summary's largest |e1| must agree with
the host's too. e1 is not bit for bit the host's: the firmware's exp is libm's (musl's), the
host's glibc's, and the two differ by an ulp at some of the funnel's arguments
(examples/embedded/rust/README.md)."""

import os
import shutil
import struct
import subprocess
import time

import numpy as np
import pytest

from conftest import CRF, ROOT

FIRMWARE = os.path.join(ROOT, "examples", "embedded", "rust")
TARGET = "thumbv7em-none-eabihf"
ELF = os.path.join(ROOT, "target", "embedded", "rust", TARGET, "release", "crf-firmware")
QEMU = "qemu-system-arm"
T = 1e-3  # the firmware's sampling period, the paper's
TOLERANCE = 1e-12  # rad


def bits(word):
    return struct.unpack("<d", struct.pack("<Q", int(word, 16)))[0]


def rust_target():
    """Adds the rustup target when it is missing; False when rustup cannot."""
    have = subprocess.run(["rustup", "target", "list", "--installed"], capture_output=True,
                          text=True)
    if have.returncode == 0 and TARGET in have.stdout.split():
        return True
    return subprocess.run(["rustup", "target", "add", TARGET]).returncode == 0


@pytest.fixture(scope="module")
def firmware():
    if not shutil.which(QEMU):
        pytest.skip(f"LOUD SKIP: {QEMU} not installed (Debian qemu-system-arm; `make sysdeps` "
                    "installs it as root): the firmware was not run")
    if not shutil.which("rustup") or not rust_target():
        pytest.skip(f"LOUD SKIP: rustup cannot add the target {TARGET}: the firmware was not "
                    "built")
    start = time.perf_counter()
    # The firmware's own workspace and .cargo/config.toml (target, CPU, linker script): cargo
    # is run from its directory, with no CARGO_* settings of an outer cargo leaking in, and no
    # RUSTFLAGS, which would replace the config's flags (the CPU, the linker script).
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("CARGO_") and k not in ("RUSTFLAGS", "RUSTDOCFLAGS")}
    env["CRF_FIRMWARE_PRINT_EVERY"] = "1"
    subprocess.run(["cargo", "build", "--release", "--locked"], cwd=FIRMWARE, env=env,
                   check=True)
    built = time.perf_counter() - start
    start = time.perf_counter()
    p = subprocess.run([QEMU, "-M", "mps2-an500", "-nographic", "-semihosting-config",
                        "enable=on,target=native", "-kernel", ELF],
                       capture_output=True, text=True, timeout=600)
    ran = time.perf_counter() - start
    assert p.returncode == 0, f"firmware exited {p.returncode}\n{p.stdout}\n{p.stderr}"
    samples = {}
    summary = None
    for line in p.stdout.splitlines():
        word = line.split()
        if word and word[0] == "sample":
            samples[int(word[1])] = [bits(w) for w in word[2:5]]
        elif word and word[0] == "summary":
            summary = dict(w.split("=", 1) for w in word[1:])
    assert samples and summary, p.stdout
    size = shutil.which("llvm-size") or shutil.which("arm-none-eabi-size")
    sizes = subprocess.run([size, ELF], capture_output=True, text=True).stdout if size else ""
    print(f"\nfirmware: built in {built:.1f} s, ran under qemu in {ran:.2f} s, "
          f"{len(samples)} samples printed, stack {summary['stack_bytes']} of "
          f"{summary['stack_total']} bytes\n{sizes}")
    return samples, summary


@pytest.fixture(scope="module")
def host(firmware, tmp_path_factory):
    """`crf simulate` over as many periods as the firmware ran, every sample as CSV."""
    samples, _ = firmware
    if not os.path.exists(CRF):
        pytest.fail(f"{CRF} is missing: run `make build` first (make py-test does)")
    csv = tmp_path_factory.mktemp("embedded") / "host.csv"
    # t_end = STEPS * T, rounded as Scenario::steps expects: it gives STEPS full periods.
    t_end = repr(max(samples) * T)
    subprocess.run([CRF, "simulate", "--controller", "aftc", "--t-end", t_end, "--out",
                    str(csv)], check=True, capture_output=True)
    return np.genfromtxt(csv, delimiter=",", names=True)


def test_firmware_closed_loop_matches_the_host(firmware, host):
    samples, summary = firmware
    steps = max(samples)
    assert steps * T >= 2.0, "at least 2 s at 1 ms"
    assert len(host) == steps + 1 == int(summary["samples"]) == len(samples)
    worst, identical = 0.0, 0
    for k, (t, *e1) in sorted(samples.items()):
        assert t == host["time"][k], f"sample {k}: t = {t!r} on the target, " \
                                     f"{host['time'][k]!r} on the host"
        for i, e in enumerate(e1):
            ref = host[f"e1_{i + 1}"][k]
            delta = abs(e - ref)
            assert delta <= TOLERANCE, f"sample {k}, e1[{i}]: {e!r} on the target, " \
                                       f"{ref!r} on the host, |delta| {delta:.3g} rad"
            worst = max(worst, delta)
            identical += e == ref
    # The summary covers every sample, also those not printed.
    for i, word in enumerate(summary["max_abs_e1"].split(",")):
        ref = np.abs(host[f"e1_{i + 1}"]).max()
        assert abs(bits(word) - ref) <= TOLERANCE, f"max |e1[{i}]|: {bits(word)!r} on the " \
                                                   f"target, {ref!r} on the host"
    assert int(summary["outside_bounds"]) == 0
    print(f"firmware vs host, {len(samples)} samples: max |de1| = {worst:.3g} rad, "
          f"{identical} of {2 * len(samples)} e1 values bit-identical")


def test_firmware_stack_stays_inside_its_region(firmware):
    """The painted stack's high-water mark: measured, and short of the whole region (a
    high-water mark equal to the region would mean the paint was never found, or an overflow)."""
    _, summary = firmware
    used, total = int(summary["stack_bytes"]), int(summary["stack_total"])
    assert 0 < used < total
