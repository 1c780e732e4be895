"""The binaries of the built FMUs on every platform (docs/platforms.md), read with the cross tools:
each exports exactly the FMI 2.0 functions of the standard's fmi2Functions.h, the FMI 3.0
functions of its fmi3Functions.h and the crf_ functions of include/crf.h, and nothing else of ours; the Windows DLL
imports only Windows system DLLs (no MinGW runtime to ship); the aarch64 ELF needs only glibc and
libgcc_s; the FMI 2.0 macOS dylib is universal (x86_64 and arm64), the FMI 3.0 ones are one thin
file per architecture, byte for byte the universal file's slices; each Mach-O file links only
libSystem and carries an install name that means something on a user's machine, and arm64 code
is signed. All come from one crate, so their export lists are the same; where both standards
carry a platform, they carry the same file."""

import glob
import os
import re
import shutil
import subprocess
import zipfile

import pytest

from conftest import CONTROLLER, ROBOT, ROOT
from test_c_abi import fmi2_header_functions, fmi3_header_functions
from test_fmi3 import CONTROLLER3, ROBOT3

MODELS = {"ContinuumRobot": ROBOT, "AftcController": CONTROLLER}
FMI3 = {"ContinuumRobot": ROBOT3, "AftcController": CONTROLLER3}
# The folders each standard's FMUs carry (tools/crf-fmu/src/platforms.rs), and their files' suffix.
EXT = {"linux64": "so", "aarch64-linux": "so", "win64": "dll", "darwin64": "dylib"}
EXT3 = {"x86_64-linux": "so", "aarch64-linux": "so", "x86_64-windows": "dll",
        "x86_64-darwin": "dylib", "aarch64-darwin": "dylib"}
# The same file in both standards: FMI 3.0 folder -> FMI 2.0 folder.
SAME = {"x86_64-linux": "linux64", "aarch64-linux": "aarch64-linux", "x86_64-windows": "win64"}
THIN = {"x86_64-darwin": "x86_64", "aarch64-darwin": "arm64"}
# glibc and GCC's unwinder, on every aarch64 Linux with a C runtime.
LINUX_SYSTEM = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-aarch64.so.1"}
# The DLLs every Windows 10/11 has; api-ms-win-* are its API sets.
WINDOWS_SYSTEM = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll",
                  "bcryptprimitives.dll", "advapi32.dll", "bcrypt.dll", "shell32.dll"}
LIBSYSTEM = "/usr/lib/libSystem.B.dylib"
# What each platform's check needs, as `make fmu` / `make sysdeps` install it on Debian.
DARWIN_TOOLS = ["llvm-nm", "llvm-objdump", "lipo"]
TOOLS = {"win64": ["x86_64-w64-mingw32-objdump"], "x86_64-windows": ["x86_64-w64-mingw32-objdump"],
         "aarch64-linux": ["aarch64-linux-gnu-nm", "aarch64-linux-gnu-readelf"],
         "darwin64": DARWIN_TOOLS, "x86_64-darwin": DARWIN_TOOLS, "aarch64-darwin": DARWIN_TOOLS}


def tool(name):
    """The tool's path; Debian's llvm has llvm-lipo only with its version in the name."""
    found = shutil.which(name)
    if name == "lipo":
        found = shutil.which("llvm-lipo") or max(glob.glob("/usr/bin/llvm-lipo-*"), default=None)
    if not found:
        pytest.skip(f"LOUD SKIP: {name} is not installed (Debian mingw-w64 / llvm / "
                    "binutils-aarch64-linux-gnu; `make fmu` installs them as root), so this "
                    "platform's binary cannot be read here")
    return found


def out(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, f"{' '.join(cmd)}\n{p.stderr}"
    return p.stdout


def header_functions():
    text = open(os.path.join(ROOT, "include", "crf.h")).read()
    return set(re.findall(r"\b(crf_\w+)\(", text))


def unpack(fmu, model, folders, into, tag):
    """{folder: path} of the libraries in one FMU; nothing else may be under binaries/."""
    found = {}
    with zipfile.ZipFile(fmu) as z:
        expected = {f"binaries/{f}/{model}.{e}": f for f, e in folders.items()}
        for name, folder in expected.items():
            if name in z.namelist():
                path = into / f"{model}.{tag}.{folder}.{folders[folder]}"
                path.write_bytes(z.read(name))
                found[folder] = str(path)
        others = [n for n in z.namelist() if n.startswith("binaries/") and n not in expected]
        assert others == [], f"{fmu}: unexpected files {others}"
    return found


@pytest.fixture(scope="module")
def binaries(fmus, tmp_path_factory):
    """{(model, folder): path} of every library in the two FMI 2.0 FMUs, unpacked."""
    tmp = tmp_path_factory.mktemp("platforms")
    return {(model, folder): path for model, fmu in MODELS.items()
            for folder, path in unpack(fmu, model, EXT, tmp, "fmi2").items()}


@pytest.fixture(scope="module")
def binaries3(fmus, tmp_path_factory):
    """The same for the two FMI 3.0 FMUs (fmu/fmi3/), by FMI 3.0 platform tuple."""
    tmp = tmp_path_factory.mktemp("platforms3")
    for fmu in FMI3.values():
        if not os.path.exists(fmu):
            pytest.fail(f"{fmu} is missing: run `make fmu` first")
    return {(model, folder): path for model, fmu in FMI3.items()
            for folder, path in unpack(fmu, model, EXT3, tmp, "fmi3").items()}


def binary(binaries, model, platform):
    if (model, platform) not in binaries:
        tools = TOOLS.get(platform, [])
        if all(tool(t) for t in tools):  # skips loudly when a tool is missing here
            pytest.fail(f"{model}.fmu has no {platform} binary although this machine has its "
                        f"tools: `make fmu` should have built it (its output says why not)")
    return binaries[(model, platform)]


def check_exports(names, where):
    ours = [n for n in names if n.startswith(("fmi2", "fmi3", "crf_"))]
    assert {n for n in names if n.startswith("fmi2")} == fmi2_header_functions(), where
    assert {n for n in names if n.startswith("fmi3")} == fmi3_header_functions(), where
    assert set(n for n in names if n.startswith("crf_")) == header_functions(), where
    assert sorted(set(names) - set(ours)) == [], f"{where}: exports not ours or not declared"
    return sorted(names)


def elf_exports(path, nm="nm"):
    text = out([nm, "-D", "--defined-only", path])
    return [line.split()[-1] for line in text.splitlines() if line.strip()]


def pe_exports(path):
    text = out([tool("x86_64-w64-mingw32-objdump"), "-p", path])
    table = text.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    return re.findall(r"^\s*\[\s*\d+\]\s+(\S+)$", table, re.M)


def pe_imports(path):
    text = out([tool("x86_64-w64-mingw32-objdump"), "-p", path])
    return re.findall(r"^\s*DLL Name: (\S+)$", text, re.M)


def macho_exports(path, arch):
    """--arch picks a slice of a universal file; a thin file must be of that architecture."""
    text = out([tool("llvm-nm"), "--extern-only", "--defined-only", f"--arch={arch}", path])
    names = [line.split()[-1] for line in text.splitlines() if line.strip()]
    assert all(n.startswith("_") for n in names), names
    return [n[1:] for n in names]


@pytest.mark.parametrize("model", MODELS)
def test_linux64_exports_only_the_fmi2_fmi3_and_crf_functions(binaries, model):
    path = binary(binaries, model, "linux64")
    check_exports(elf_exports(path), path)


@pytest.mark.parametrize("model", MODELS)
def test_win64_exports_the_same_and_imports_only_windows_system_dlls(binaries, model):
    path = binary(binaries, model, "win64")
    linux = check_exports(elf_exports(binary(binaries, model, "linux64")), "linux64")
    assert check_exports(pe_exports(path), path) == linux
    imports = pe_imports(path)
    assert imports, "no import table read"
    foreign = [d for d in imports
               if d.lower() not in WINDOWS_SYSTEM and not d.lower().startswith("api-ms-win-")]
    assert foreign == [], f"{path} needs DLLs that Windows does not have: {foreign}"
    assert not any(re.match(r"lib(gcc|winpthread|stdc)", d, re.I) for d in imports)


def check_macho_slice(path, arch, linux):
    """One architecture of a Mach-O file: our exports, the install name, libSystem only, and
    for arm64 the linker's ad-hoc signature (Apple silicon refuses to load unsigned code)."""
    assert check_exports(macho_exports(path, arch), f"{path} {arch}") == linux
    libs = out([tool("llvm-objdump"), "--macho", "--dylibs-used", f"--arch={arch}", path])
    used = [line.split(" (")[0].strip() for line in libs.splitlines()[1:] if line.strip()]
    # The first entry is the dylib's own install name (LC_ID_DYLIB), not a dependency.
    assert used[0] == "@rpath/libcrf.dylib", used
    assert used[1:] == [LIBSYSTEM], f"{arch}: {used}"
    headers = out([tool("llvm-objdump"), "--macho", "--private-headers", f"--arch={arch}", path])
    if arch == "arm64":
        assert "LC_CODE_SIGNATURE" in headers, f"{path}: {arch} slice is not signed"


@pytest.mark.parametrize("model", MODELS)
def test_darwin64_is_universal_links_only_libsystem_and_exports_the_same(binaries, model):
    path = binary(binaries, model, "darwin64")
    linux = check_exports(elf_exports(binary(binaries, model, "linux64")), "linux64")
    assert sorted(out([tool("lipo"), "-archs", path]).split()) == ["arm64", "x86_64"]
    for arch in ("x86_64", "arm64"):
        check_macho_slice(path, arch, linux)


@pytest.mark.parametrize("model", MODELS)
def test_aarch64_linux_is_an_arm_elf_needing_only_glibc_and_exports_the_same(binaries, model):
    path = binary(binaries, model, "aarch64-linux")
    linux = check_exports(elf_exports(binary(binaries, model, "linux64")), "linux64")
    header = out([tool("aarch64-linux-gnu-readelf"), "-h", path])
    assert re.search(r"Class:\s+ELF64", header) and re.search(r"Machine:\s+AArch64", header), header
    exports = elf_exports(path, tool("aarch64-linux-gnu-nm"))
    assert check_exports(exports, path) == linux
    dynamic = out([tool("aarch64-linux-gnu-readelf"), "-d", path])
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[(\S+)\]", dynamic))
    assert needed and needed <= LINUX_SYSTEM, f"{path} needs {needed - LINUX_SYSTEM}"


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_darwin_folders_hold_the_thin_slices_of_the_universal_dylib(binaries, binaries3,
                                                                          model, tmp_path):
    universal = binary(binaries, model, "darwin64")
    linux = check_exports(elf_exports(binary(binaries, model, "linux64")), "linux64")
    for folder, arch in THIN.items():
        path = binary(binaries3, model, folder)
        assert out([tool("lipo"), "-info", path]).startswith("Non-fat file"), path
        assert out([tool("lipo"), "-archs", path]).split() == [arch], path
        check_macho_slice(path, arch, linux)
        # The slice FMI 2.0 ships, so both standards run the same code on a Mac.
        slice_ = tmp_path / f"{folder}.dylib"
        out([tool("lipo"), "-thin", arch, universal, "-output", str(slice_)])
        assert slice_.read_bytes() == open(path, "rb").read(), f"{path} is not {universal}'s"


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmus_carry_the_fmi2_files_where_both_have_the_platform(binaries, binaries3, model):
    for fmi3, fmi2 in SAME.items():
        path3 = binary(binaries3, model, fmi3)
        path2 = binary(binaries, model, fmi2)
        assert open(path3, "rb").read() == open(path2, "rb").read(), (path3, path2)


def test_every_platform_is_stripped(binaries, binaries3):
    """No local symbol table: only the dynamic exports are left to read."""
    for (model, platform), path in {**binaries, **binaries3}.items():
        if EXT.get(platform, EXT3.get(platform)) == "so":
            assert ".symtab" not in out(["readelf", "-S", "-W", path]), path
        elif platform in ("win64", "x86_64-windows"):
            header = out([tool("x86_64-w64-mingw32-objdump"), "-f", path])
            assert "HAS_SYMS" not in header, path
        else:
            for arch in THIN.values() if platform == "darwin64" else [THIN[platform]]:
                every = out([tool("llvm-nm"), f"--arch={arch}", "--defined-only", path])
                assert macho_exports(path, arch) == [line.split()[-1][1:]
                                                     for line in every.splitlines()], path
