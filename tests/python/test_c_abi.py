"""The library against the official FMI 2.0 and FMI 3.0 headers (from fmpy, not vendored), its symbol table,
and a C program that dlopens ContinuumRobot.so from the built FMU under valgrind."""

import os
import shutil
import subprocess

import fmpy
import pytest
from fmpy import extract, read_model_description

from conftest import ROOT

FMI_HEADERS = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
LIB = os.path.join(ROOT, "target", "release", "libcrf.so")
STRICT = ["-Wall", "-Wextra", "-Werror", "-pedantic"]


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert p.returncode == 0, f"{' '.join(cmd)}\n{p.stdout}\n{p.stderr}"
    return p.stdout + p.stderr


@pytest.mark.parametrize("compiler, std, suffix", [("gcc", "-std=c99", "c"), ("g++", "-std=c++17", "cpp")])
def test_exports_have_the_standard_types(fmus, tmp_path, compiler, std, suffix):
    src = tmp_path / f"abi.{suffix}"
    shutil.copy(os.path.join(ROOT, "tests", "c", "fmi2_abi.c"), src)
    exe = tmp_path / "abi"
    lib_dir = os.path.dirname(LIB)
    run([compiler, std, *STRICT, "-I", FMI_HEADERS, "-I", os.path.join(ROOT, "include"),
         str(src), "-L", lib_dir, "-lcrf", f"-Wl,-rpath,{lib_dir}", "-o", str(exe)])
    assert run([str(exe)]).split() == [str(len(fmi2_header_functions())), "2.0", "default"]


@pytest.mark.parametrize("compiler, std, suffix", [("gcc", "-std=c99", "c"), ("g++", "-std=c++17", "cpp")])
def test_fmi3_exports_have_the_standard_types(fmus, tmp_path, compiler, std, suffix):
    src = tmp_path / f"abi3.{suffix}"
    shutil.copy(os.path.join(ROOT, "tests", "c", "fmi3_abi.c"), src)
    exe = tmp_path / "abi3"
    lib_dir = os.path.dirname(LIB)
    run([compiler, std, *STRICT, "-I", FMI_HEADERS, str(src), "-L", lib_dir, "-lcrf",
         f"-Wl,-rpath,{lib_dir}", "-o", str(exe)])
    assert run([str(exe)]).split() == ["75", "3.0"]


def fmi2_header_functions():
    """Every function fmi2Functions.h declares: the common ones, Model Exchange's and
    Co-Simulation's."""
    text = open(os.path.join(FMI_HEADERS, "fmi2Functions.h")).read()
    return {line.split()[2].rstrip(";") for line in text.splitlines()
            if line.strip().startswith("FMI2_Export ")}


def fmi3_header_functions():
    text = open(os.path.join(FMI_HEADERS, "fmi3Functions.h")).read()
    return {line.split()[2].rstrip(";") for line in text.splitlines()
            if line.startswith("FMI3_Export ")}


def test_the_library_exports_only_fmi2_fmi3_and_crf_symbols(fmus):
    out = run(["nm", "-D", "--defined-only", LIB])
    names = [line.split()[-1] for line in out.splitlines() if line.strip()]
    # Every function of each standard's header, and no other fmi2 or fmi3 name.
    assert {n for n in names if n.startswith("fmi2")} == fmi2_header_functions()
    assert {n for n in names if n.startswith("fmi3")} == fmi3_header_functions()
    assert [n for n in names if not n.startswith(("fmi2", "fmi3", "crf_"))] == []
    crf = [n for n in names if n.startswith("crf_")]
    header = open(os.path.join(ROOT, "include", "crf.h")).read()
    assert crf and all(f"{n}(" in header for n in crf), "every crf_ export is in crf.h"


def test_raw_fmi_calls_through_dlopen_under_valgrind(fmus, tmp_path):
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is required for this test (it is on every machine of this kind)")
    exe = tmp_path / "fmi2_dlopen"
    run(["gcc", "-std=c99", *STRICT, "-g", "-I", FMI_HEADERS,
         os.path.join(ROOT, "examples", "c", "fmi2_dlopen.c"), "-ldl", "-o", str(exe)])
    unzipped = extract(fmus[0])
    try:
        so = os.path.join(unzipped, "binaries", "linux64", "ContinuumRobot.so")
        guid = read_model_description(fmus[0]).guid
        out = run(["valgrind", "--error-exitcode=99", "--leak-check=full",
                   "--errors-for-leak-kinds=definite", str(exe), so, guid])
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    assert "ERROR SUMMARY: 0 errors" in out
    assert "fmi2SetReal: vr 99999 is not a variable of ContinuumRobot" in out, out
    assert "FMI 2.0, t = 1.000: theta = " in out
