"""Instances on four threads of a C host (tests/c/fmi2_threads.c, dlopen of libcrf.so) under
valgrind's two thread checkers, helgrind and DRD: no data race on anything of the library's.

The one report either tool makes is on std's CPU-feature cache (`is_x86_feature_detected!`,
filled on first use by whichever thread gets there, with relaxed atomics that valgrind does not
model; every thread writes the same value, so the race is benign by construction). The "warm"
run fills the cache on the main thread first and must be clean; the cold run must report
nothing but that cache."""

import os
import re
import shutil
import subprocess

import fmpy
import pytest
from fmpy import read_model_description

from conftest import ROOT

FMI_HEADERS = os.path.join(os.path.dirname(fmpy.__file__), "c-code")
LIB = os.path.join(ROOT, "target", "release", "libcrf.so")
CACHE = "std_detect6detect5cache5CACHE"
CACHE_WRITER = "std_detect::detect::cache::detect_and_initialize"


def cache_size():
    text = subprocess.run(["nm", "-S", LIB], capture_output=True, text=True, check=True).stdout
    sizes = [int(line.split()[1], 16) for line in text.splitlines() if CACHE in line]
    assert len(sizes) == 1, "std's CPU-feature cache not found in the symbol table"
    return sizes[0]


@pytest.fixture(scope="module")
def host(fmus, tmp_path_factory):
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is required for this test (it is on every machine of this kind)")
    exe = tmp_path_factory.mktemp("threads") / "fmi2_threads"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-g", "-pthread",
                    "-I", FMI_HEADERS, os.path.join(ROOT, "tests", "c", "fmi2_threads.c"), "-ldl",
                    "-o", str(exe)], check=True)
    guids = [read_model_description(f).guid for f in fmus]
    return [str(exe), LIB, *guids, "200"]


def valgrind(tool, cmd):
    p = subprocess.run(["valgrind", f"--tool={tool}", "--error-exitcode=99", *cmd],
                       capture_output=True, text=True, timeout=600)
    assert "4 threads x 200 steps" in p.stdout, p.stdout + p.stderr
    return p


@pytest.mark.parametrize("tool", ["helgrind", "drd"])
def test_no_race_once_the_cpu_feature_cache_is_filled(host, tool):
    p = valgrind(tool, host + ["warm"])
    assert p.returncode == 0, p.stderr
    assert re.search(r"ERROR SUMMARY: 0 errors from 0 contexts", p.stderr), p.stderr


def test_cold_start_races_only_on_the_cpu_feature_cache(host):
    p = valgrind("helgrind", host)
    races = p.stderr.split("Possible data race")[1:]
    contexts = int(re.search(r"ERROR SUMMARY: \d+ errors from (\d+) contexts", p.stderr).group(1))
    assert len(races) == contexts, p.stderr
    addresses = []
    for r in races:
        head = r.split("----------------")[0]
        # Valgrind names the data symbol only when the library's layout lets it: with .bss on a
        # page shared with .data it says "in a rw- mapped file segment" instead. Then the race
        # is known by its other side: the one write to the cache, in std's feature detection.
        if CACHE not in head:
            sides = re.split(r"This conflicts with a previous (?:read|write)", head)
            assert len(sides) == 2, r
            top = [re.search(r"\bat 0x[0-9A-F]+: (.*)", side).group(1) for side in sides]
            assert any(f.startswith(CACHE_WRITER) for f in top), r
        addresses.append(int(re.search(r"of size \d+ at (0x[0-9A-F]+)", head).group(1), 16))
    # And every report is on the one cache object, not on some other word of ours.
    assert max(addresses) - min(addresses) < cache_size(), p.stderr
