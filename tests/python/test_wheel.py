"""The crf wheels `make wheel` builds with maturin (pyproject.toml, scripts/wheels.sh): standard
platform tags, a RECORD that matches the files, `twine check`, nothing inside but python/crf
and libcrf; the Linux x86-64 wheel installed into a fresh venv runs a scenario as
`crf simulate` does; and the binding of the installed package (cffi declarations maturin
generated from include/crf.h) declares every function of the header with its prototype."""

import base64
import hashlib
import json
import re
import subprocess
import sys
import tomllib
import zipfile

import pytest

from campaign_support import CRF, ROOT

WHEELS = sorted((ROOT / "target" / "wheels").glob("crf-*.whl"))
LINUX64 = [w for w in WHEELS if re.search(r"manylinux.*_x86_64\.whl$", w.name)]
WHEEL_VENV = ROOT / ".venv-wheel"
HEADER = ROOT / "include" / "crf.h"
# The tags PyPI takes for the platforms scripts/wheels.sh builds; manylinux2014 is the glibc
# 2.17 floor zig links against.
TAGS = re.compile(r"py3-none-(manylinux_2_17_(x86_64|aarch64)|win_amd64|macosx_\d+_\d+_(x86_64|arm64))")
LIBRARY = re.compile(r"crf/_native/(lib_native\.so|lib_native\.dylib|_native\.dll)")

def pins(*names, file="requirements-wheel.txt"):
    """The `name==version` lines of tests/python/`file` for names."""
    text = (ROOT / "tests/python" / file).read_text()
    got = {m[1].lower(): m[0] for m in re.findall(r"^(([\w.-]+)==\S+)$", text, re.M)}
    return [got[n.lower()] for n in names]


@pytest.mark.parametrize("wheel", WHEELS, ids=[w.name for w in WHEELS])
def test_a_wheel_has_a_standard_tag_a_whole_record_and_only_the_package(wheel):
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        data = {n: z.read(n) for n in names}
    dist_info = next(n.split("/")[0] for n in names if n.endswith(".dist-info/WHEEL"))
    tags = re.findall(r"^Tag: (\S+)$", data[f"{dist_info}/WHEEL"].decode(), re.M)
    assert tags and all(TAGS.fullmatch(t) or t.startswith("py3-none-manylinux2014_")
                        for t in tags), tags
    assert any(TAGS.fullmatch(t) for t in tags), tags
    # The file name carries the WHEEL file's tags (compressed: one platform field).
    _, version, python, abi, platform = wheel.stem.split("-")
    assert {f"{python}-{abi}-{p}" for p in platform.split(".")} == set(tags)
    assert f"Version: {version}" in data[f"{dist_info}/METADATA"].decode()

    record = {}
    for line in data[f"{dist_info}/RECORD"].decode().splitlines():
        name, digest, size = line.rsplit(",", 2)
        record[name] = (digest, size)
    assert set(record) == set(names), set(record) ^ set(names)
    for name, (digest, size) in record.items():
        if name == f"{dist_info}/RECORD":
            assert (digest, size) == ("", "")
            continue
        sha = base64.urlsafe_b64encode(hashlib.sha256(data[name]).digest()).rstrip(b"=")
        assert (digest, size) == (f"sha256={sha.decode()}", str(len(data[name]))), name

    package = sorted(n for n in names if not n.startswith(dist_info))
    sources = sorted(f"crf/{p.name}" for p in (ROOT / "python/crf").glob("*.py"))
    libraries = [n for n in package if LIBRARY.fullmatch(n)]
    assert len(libraries) == 1, package
    # python/crf as it is, maturin's cffi module and libcrf; no CLI, no packer, no .data.
    assert package == sorted(sources + ["crf/_native/__init__.py", "crf/_native/ffi.py",
                                        libraries[0]])
    for name in sources:
        assert data[name] == (ROOT / "python" / name).read_bytes(), name


@pytest.mark.parametrize("wheel", [w for w in WHEELS if "manylinux" in w.name],
                         ids=[w.name for w in WHEELS if "manylinux" in w.name])
def test_a_manylinux_library_needs_no_glibc_past_2_17(wheel, tmp_path):
    """What the manylinux2014 tag promises, read from the library's own symbol versions."""
    with zipfile.ZipFile(wheel) as z:
        name = next(n for n in z.namelist() if LIBRARY.fullmatch(n))
        lib = tmp_path / "lib.so"
        lib.write_bytes(z.read(name))
    dyn = subprocess.run(["objdump", "-T", str(lib)], check=True, capture_output=True,
                         text=True).stdout
    versions = {tuple(map(int, v.split("."))) for v in re.findall(r"GLIBC_([\d.]+)", dyn)}
    assert versions and max(versions) <= (2, 17), sorted(versions)


def test_twine_check_passes_on_every_wheel():
    twine = WHEEL_VENV / "bin" / "twine"
    o = subprocess.run([str(twine), "check", "--strict", *map(str, WHEELS)],
                       capture_output=True, text=True, timeout=120)
    assert o.returncode == 0, o.stdout + o.stderr
    assert o.stdout.count("PASSED") == len(WHEELS), o.stdout


def test_the_wheel_in_a_fresh_venv_runs_a_scenario_as_crf_simulate(tmp_path):
    assert len(LINUX64) == 1, "no Linux x86-64 wheel in target/wheels: run make py-crf"
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    py = venv / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                    str(LINUX64[0]), *pins("cffi", "pycparser"),
                    *pins("numpy", file="requirements.txt")], check=True, timeout=300)
    toml = tmp_path / "s.toml"
    code = ("import json, sys, crf; "
            "text = crf.scenario(7, 2, 'pid', 3.0); open(sys.argv[1], 'w').write(text); "
            "print(json.dumps([crf.__file__, crf.identity(), crf.run_scenario(text)]))")
    # Out of the source tree, with nothing of it on the path.
    o = subprocess.run([str(py), "-I", "-c", code, str(toml)], capture_output=True,
                       text=True, cwd=tmp_path, env={"PATH": "/usr/bin:/bin"}, timeout=120)
    assert o.returncode == 0, o.stderr
    file, identity, summary = json.loads(o.stdout)
    cli = tomllib.loads(subprocess.run([str(CRF), "simulate", "--scenario", str(toml)],
                                       check=True, capture_output=True, text=True).stdout)
    assert file.startswith(str(venv)) and identity["path"].startswith(str(venv))
    assert identity["version"] == subprocess.run([str(CRF), "--version"], capture_output=True,
                                                 text=True).stdout.split()[1]
    assert summary == cli


def c_type(text, typedefs):
    """A C type of the header as cffi spells it: no const, typedefs resolved, `T * *`."""
    t = re.sub(r"\bconst\b", "", text)
    stars = t.count("*")
    base = " ".join(t.replace("*", " ").split())
    base = typedefs.get(base, base)
    return base + " *" * stars


def header_prototypes():
    """{function: (result, [parameter types])} of every crf_* function of include/crf.h."""
    h = re.sub(r"/\*.*?\*/", "", HEADER.read_text(), flags=re.S)
    h = re.sub(r"//[^\n]*", "", h)
    typedefs = {m[1]: m[0] for m in re.findall(r"typedef\s+(\w+)\s+(\w+);", h)}
    typedefs |= {m: f"struct {m}" for m in re.findall(r"typedef struct (\w+)\s+\1;", h)}
    typedefs |= {m: f"struct {m}" for m in re.findall(r"}\s*(\w+);", h)
                 if re.search(rf"typedef struct {m}\s*\{{", h)}
    out = {}
    for result, name, params in re.findall(r"^([A-Za-z_][\w\s*]*?)\s*\b(crf_\w+)\(([^)]*)\);",
                                           h, re.M):
        types = [] if params.strip() in ("", "void") else [
            c_type(re.sub(r"\w+\s*$", "", p.strip()), typedefs) for p in params.split(",")]
        out[name] = (c_type(result, typedefs), types)
    return out


def test_the_binding_declares_every_function_of_the_header_as_it_does():
    """The installed package's cffi module (`make py-crf`) against include/crf.h as it is: a
    wheel built from another header, or a binding written by hand, fails here; and every
    crf_* name python/crf calls is one of the header's."""
    from crf._native import ffi, lib

    expected = header_prototypes()
    assert len(expected) > 20, sorted(expected)
    declared = {n for n in dir(lib) if n.startswith("crf_")}
    assert declared == set(expected), declared ^ set(expected)
    for name, (result, params) in expected.items():
        t = ffi.typeof(getattr(lib, name))
        assert (t.result.cname, [a.cname for a in t.args]) == (result, params), name
    used = set()
    for p in (ROOT / "python/crf").glob("*.py"):
        used |= set(re.findall(r"\b(crf_\w+)\b", p.read_text()))
    assert used and used <= set(expected), used - set(expected)
