"""The binaries of the built FMUs on every platform (docs/platforms.md), read with the cross tools:
each exports exactly the 34 fmi2 functions, the FMI 3.0 functions of the standard's
fmi3Functions.h and the crf_ functions of include/crf.h, and nothing else of ours; the Windows DLL imports only Windows system DLLs (no MinGW runtime to ship); the
macOS dylib is universal (x86_64 and arm64), links only libSystem, and carries an install name
that means something on a user's machine. All three come from one crate, so their export lists
are the same."""

import glob
import os
import re
import shutil
import subprocess
import zipfile

import pytest

from conftest import CONTROLLER, ROBOT, ROOT
from test_c_abi import fmi3_header_functions

MODELS = {"ContinuumRobot": ROBOT, "AftcController": CONTROLLER}
EXT = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}
# The DLLs every Windows 10/11 has; api-ms-win-* are its API sets.
WINDOWS_SYSTEM = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll",
                  "bcryptprimitives.dll", "advapi32.dll", "bcrypt.dll", "shell32.dll"}
LIBSYSTEM = "/usr/lib/libSystem.B.dylib"
# What each platform's check needs, as `make fmu` / `make sysdeps` install it on Debian.
TOOLS = {"win64": ["x86_64-w64-mingw32-objdump"], "darwin64": ["llvm-nm", "llvm-objdump", "lipo"]}


def tool(name):
    """The tool's path; Debian's llvm has llvm-lipo only with its version in the name."""
    found = shutil.which(name)
    if name == "lipo":
        found = shutil.which("llvm-lipo") or max(glob.glob("/usr/bin/llvm-lipo-*"), default=None)
    if not found:
        pytest.skip(f"LOUD SKIP: {name} is not installed (Debian mingw-w64 / llvm; `make fmu` "
                    "installs them as root), so this platform's binary cannot be read here")
    return found


def out(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, f"{' '.join(cmd)}\n{p.stderr}"
    return p.stdout


def header_functions():
    text = open(os.path.join(ROOT, "include", "crf.h")).read()
    return set(re.findall(r"\b(crf_\w+)\(", text))


@pytest.fixture(scope="module")
def binaries(fmus, tmp_path_factory):
    """{(model, platform): path} of every library in the two FMUs, unpacked."""
    tmp = tmp_path_factory.mktemp("platforms")
    found = {}
    for model, fmu in MODELS.items():
        with zipfile.ZipFile(fmu) as z:
            for platform, ext in EXT.items():
                name = f"binaries/{platform}/{model}.{ext}"
                if name in z.namelist():
                    path = tmp / f"{model}.{platform}.{ext}"
                    path.write_bytes(z.read(name))
                    found[(model, platform)] = str(path)
            others = [n for n in z.namelist() if n.startswith("binaries/")
                      and n not in {f"binaries/{p}/{model}.{e}" for p, e in EXT.items()}]
            assert others == [], f"{fmu}: unexpected files {others}"
    return found


def binary(binaries, model, platform):
    if (model, platform) not in binaries:
        tools = TOOLS.get(platform, [])
        if all(tool(t) for t in tools):  # skips loudly when a tool is missing here
            pytest.fail(f"{model}.fmu has no {platform} binary although this machine has its "
                        f"tools: `make fmu` should have built it (its output says why not)")
    return binaries[(model, platform)]


def check_exports(names, where):
    ours = [n for n in names if n.startswith(("fmi2", "fmi3", "crf_"))]
    assert len([n for n in names if n.startswith("fmi2")]) == 34, where
    assert {n for n in names if n.startswith("fmi3")} == fmi3_header_functions(), where
    assert set(n for n in names if n.startswith("crf_")) == header_functions(), where
    assert sorted(set(names) - set(ours)) == [], f"{where}: exports not ours or not declared"
    return sorted(names)


def elf_exports(path):
    text = out(["nm", "-D", "--defined-only", path])
    return [line.split()[-1] for line in text.splitlines() if line.strip()]


def pe_exports(path):
    text = out([tool("x86_64-w64-mingw32-objdump"), "-p", path])
    table = text.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    return re.findall(r"^\s*\[\s*\d+\]\s+(\S+)$", table, re.M)


def pe_imports(path):
    text = out([tool("x86_64-w64-mingw32-objdump"), "-p", path])
    return re.findall(r"^\s*DLL Name: (\S+)$", text, re.M)


def macho_exports(path, arch):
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


@pytest.mark.parametrize("model", MODELS)
def test_darwin64_is_universal_links_only_libsystem_and_exports_the_same(binaries, model):
    path = binary(binaries, model, "darwin64")
    linux = check_exports(elf_exports(binary(binaries, model, "linux64")), "linux64")
    assert sorted(out([tool("lipo"), "-archs", path]).split()) == ["arm64", "x86_64"]
    for arch in ("x86_64", "arm64"):
        assert check_exports(macho_exports(path, arch), f"{path} {arch}") == linux
        libs = out([tool("llvm-objdump"), "--macho", "--dylibs-used", f"--arch={arch}", path])
        used = [line.split(" (")[0].strip() for line in libs.splitlines()[1:] if line.strip()]
        # The first entry is the dylib's own install name (LC_ID_DYLIB), not a dependency.
        assert used[0] == "@rpath/libcrf.dylib", used
        assert used[1:] == [LIBSYSTEM], f"{arch}: {used}"
        headers = out([tool("llvm-objdump"), "--macho", "--private-headers", f"--arch={arch}",
                       path])
        # Apple silicon refuses to load code without a signature; the linker's ad-hoc one does.
        if arch == "arm64":
            assert "LC_CODE_SIGNATURE" in headers, f"{arch} slice is not signed"


def test_every_platform_is_stripped(binaries):
    """No local symbol table: only the dynamic exports are left to read."""
    for (model, platform), path in binaries.items():
        if platform == "linux64":
            assert ".symtab" not in out(["readelf", "-S", "-W", path]), path
        elif platform == "win64":
            header = out([tool("x86_64-w64-mingw32-objdump"), "-f", path])
            assert "HAS_SYMS" not in header, path
        else:
            for arch in ("x86_64", "arm64"):
                every = out([tool("llvm-nm"), f"--arch={arch}", "--defined-only", path])
                assert macho_exports(path, arch) == [line.split()[-1][1:]
                                                     for line in every.splitlines()], path
