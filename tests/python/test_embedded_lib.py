"""libcrf_controller.a (docs/embedded.md §2), built for both CPUs by scripts/embedded-lib.sh: it
exports exactly the header's functions that are not desktop-only, each declared in
include/crf.h; it needs no heap, and of the C library only fmax and fmin on the M4F; the M7 build does f64 in the FPU, the M4F
build in software."""

import os
import re
import shutil
import subprocess

import pytest

from conftest import ROOT

HEADER = os.path.join(ROOT, "include", "crf.h")
NM = shutil.which("arm-none-eabi-nm")
OBJDUMP = shutil.which("arm-none-eabi-objdump")
# What docs/embedded.md §2 says stays on the desktop: the plant, the campaign, whole runs from
# scenario files, saved states.
DESKTOP_ONLY = re.compile(
    r"^crf_(plant_|campaign_|run_scenario$|simulate|scenario_params$|.*_state(_size)?$)")

pytestmark = pytest.mark.skipif(NM is None, reason="arm-none-eabi-nm (binutils-arm-none-eabi) "
                                "is missing: `make sysdeps` installs it")


def archive(cpu):
    out = subprocess.run([os.path.join(ROOT, "scripts", "embedded-lib.sh"), cpu], cwd=ROOT,
                         check=True, capture_output=True, text=True)
    return out.stdout.strip().splitlines()[-1]


@pytest.fixture(scope="module", params=["cortex-m7", "cortex-m4"])
def lib(request):
    return request.param, archive(request.param)


def symbols(path, *flags):
    out = subprocess.run([NM, *flags, path], check=True, capture_output=True, text=True).stdout
    return [line.split() for line in out.splitlines() if line.strip() and ":" not in line]


def header_functions():
    text = open(HEADER).read()
    return set(re.findall(r"^[A-Za-z][^;()]*?\b(crf_[a-z0-9_]+)\(", text, re.M))


def test_exports_the_controller_part_of_the_header(lib):
    _, path = lib
    exported = {s[2] for s in symbols(path, "-g", "--defined-only")
                if len(s) == 3 and s[1] == "T" and s[2].startswith("crf_")}
    declared = header_functions()
    assert exported <= declared, f"exported but not in crf.h: {sorted(exported - declared)}"
    expected = {f for f in declared if not DESKTOP_ONLY.match(f)}
    assert exported == expected, (f"missing {sorted(expected - exported)}, "
                                  f"unexpected {sorted(exported - expected)}")
    assert {"crf_controller_create", "crf_controller_step", "crf_last_error"} <= exported


def test_needs_no_heap_and_only_fmax_fmin_from_the_c_library(lib):
    cpu, path = lib
    undefined = {s[1] for s in symbols(path, "-u") if len(s) == 2}
    # The AEABI helpers and memcpy/memset come with the archive (compiler-builtins).
    foreign = {u for u in undefined if not u.startswith(("__aeabi_", "__compilerrt_"))}
    defined = {s[2] for s in symbols(path, "--defined-only") if len(s) == 3}
    # Without a double-precision FPU, LLVM lowers f64::max/min to the C functions (-lm).
    allowed = {"fmax", "fmin"} if cpu == "cortex-m4" else set()
    assert foreign - defined == allowed, f"needs from the firmware: {sorted(foreign - defined)}"
    for name in ("malloc", "free", "__rust_alloc", "__rust_alloc_error_handler"):
        assert name not in undefined | defined, name


@pytest.mark.skipif(OBJDUMP is None, reason="arm-none-eabi-objdump is missing")
def test_f64_is_in_the_fpu_on_the_m7_and_in_software_on_the_m4(lib):
    cpu, path = lib
    asm = subprocess.run([OBJDUMP, "-d", "-C", path], check=True, capture_output=True,
                         text=True).stdout
    # Only the controller's own code: compiler-builtins carries soft-float routines either way.
    own, keep = [], False
    for line in asm.splitlines():
        if line.startswith("Disassembly of section") or line.endswith("file format elf32-littlearm"):
            continue
        if re.match(r"^[0-9a-f]+ <.*>:$", line):
            keep = "crf::" in line
        elif keep:
            own.append(line)
    own = "\n".join(own)
    fpu = len(re.findall(r"\bvmul\.f64\b", own))
    soft = len(re.findall(r"\bbl\b.*<__aeabi_dmul>", own))
    if cpu == "cortex-m7":
        assert fpu > 100 and soft == 0, (fpu, soft)
    else:
        assert fpu == 0 and soft > 100, (fpu, soft)
