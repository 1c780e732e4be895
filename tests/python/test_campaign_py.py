"""The crf Python package without Dask: the binding against the CLI, the local campaign byte
for byte against `crf campaign`, atomic chunks and resume, error rows, the version check."""

import subprocess
import sys
import tomllib

import pytest

import crf
import crf._lib
from crf import campaign

from campaign_support import (CRF, ROOT, assert_same_files, chunk_files, files,
                              native_campaign, other_version_library)

N, SEED, DURATION = 12, 31, 4.0


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    return native_campaign(tmp_path_factory.mktemp("native"), N, SEED, DURATION)


def test_the_package_carries_this_build_of_the_library():
    """The installed library is the one of the wheel `make wheel` built last (maturin builds
    it, zig links it: not target/release/libcrf.so)."""
    import hashlib
    import re
    import zipfile

    wheels = sorted((ROOT / "target/wheels").glob("crf-*manylinux*_x86_64.whl"))
    assert len(wheels) == 1, "no Linux x86-64 wheel: run make py-crf"
    with zipfile.ZipFile(wheels[0]) as z:
        name = next(n for n in z.namelist() if re.fullmatch(r"crf/_native/[^/]+\.so", n))
        built = hashlib.sha256(z.read(name)).hexdigest()
    assert crf.identity()["sha256"] == built, "stale wheel: run make py-crf"
    assert crf.__version__ == subprocess.run([str(CRF), "--version"], capture_output=True,
                                             text=True).stdout.split()[1]


def test_the_enumerations_are_the_headers():
    """crf._lib's numbers, read from the library at import, are the enum members of
    include/crf.h, and ALGORITHMS spells the controllers as the CLI does."""
    import re

    header = (ROOT / "include/crf.h").read_text()
    declared = {}
    for ty, body in re.findall(r"^enum (Crf\w+)\n.*?\{(.*?)^\};", header, re.M | re.S):
        declared[ty] = {m[0]: int(m[1]) for m in re.findall(r"^\s+(CRF_\w+) = (-?\d+),", body, re.M)}
    assert declared and {ty: {c: v for c, (_, v) in items.items()}
                         for ty, items in crf._lib.ENUMERATIONS.items()} == declared
    assert crf._lib.STATUS == declared["CrfStatus"]
    assert sorted(crf._lib.ALGORITHMS.values()) == sorted(declared["CrfAlgorithm"].values())
    for name, value in crf._lib.ALGORITHMS.items():
        assert crf._lib.algorithm(name.upper()) == value
        text = crf.scenario(SEED, 0, name, DURATION)
        assert tomllib.loads(text)["controller"]["algorithm"] == name


def test_run_scenario_is_crf_simulate(tmp_path):
    text = crf.scenario(SEED, 5, "pid", DURATION)
    (tmp_path / "s.toml").write_text(text)
    cli = tomllib.loads(subprocess.run([str(CRF), "simulate", "--scenario", str(tmp_path / "s.toml")],
                                       check=True, capture_output=True, text=True).stdout)
    assert crf.run_scenario(text) == cli
    assert crf.run_scenario(seed=SEED, index=5, controller="pid", duration=DURATION) == cli
    aftc = crf.run_scenario(text, controller="aftc")
    assert aftc["results"]["algorithm"] == "aftc" and aftc != cli
    with pytest.raises(crf.CrfError, match="(?s)CRF_ERR_INVALID_PARAMETER: .*t_end"):
        crf.run_scenario('t_end = "soon"')
    with pytest.raises(ValueError, match="controller 'lqr'"):
        crf.run_scenario(text, controller="lqr")


def test_a_failing_scenario_is_a_row_that_says_why():
    row = crf.campaign_row(SEED, 3, -1.0, "aftc").rstrip("\n").split(",")
    header = crf._lib.campaign_header().rstrip("\n").split(",")
    cell = dict(zip(header, row))
    assert cell["inside"] == "false" and cell["rmse_theta"] == ""
    assert "t_end" in cell["error"] and "must be > 0" in cell["error"]
    with pytest.raises(crf.CrfError, match="CRF_ERR_NON_FINITE: t_end = NaN"):
        crf.campaign_row(SEED, 3, float("nan"), "aftc")


def test_local_campaign_is_crf_campaign_byte_for_byte(native, tmp_path):
    r = campaign.run(N, SEED, out=tmp_path, chunk=5, duration=DURATION)
    assert_same_files(native, tmp_path)
    assert r["table"] == (native / "summary.md").read_text()
    assert (r["run"], r["skipped"]) == ([0, 5, 10], [])
    assert [p.name for p in chunk_files(tmp_path)] == [
        "000000000-000000005.csv", "000000005-000000010.csv", "000000010-000000012.csv"]
    assert not list((tmp_path / "chunks").glob(".*"))  # no temporary file left


def test_a_resumed_campaign_runs_only_the_missing_chunks(native, tmp_path):
    campaign.run(N, SEED, out=tmp_path, chunk=4, duration=DURATION)
    kept = {p: p.stat().st_mtime_ns for p in chunk_files(tmp_path)}
    lost = chunk_files(tmp_path)[1]
    lost.unlink()
    del kept[lost]
    (tmp_path / "campaign.csv").unlink()
    (tmp_path / "chunks" / f".{lost.name}.999.tmp").write_text("half a chu")  # a killed write
    r = campaign.run(N, SEED, out=tmp_path, chunk=4, duration=DURATION)
    assert (r["run"], r["skipped"]) == ([4], [0, 8])
    assert {p: p.stat().st_mtime_ns for p in kept} == kept, "a chunk on disk was rewritten"
    assert_same_files(native, tmp_path)
    assert not list((tmp_path / "chunks").glob(".*"))
    # Other settings into the same folder would mix two campaigns: refused.
    with pytest.raises(ValueError, match="holds chunks of another campaign"):
        campaign.run(N, SEED + 1, out=tmp_path, chunk=4, duration=DURATION)


def test_the_cli_writes_the_same_files_and_prints_the_table(native, tmp_path):
    o = subprocess.run([sys.executable, "-m", "crf.campaign", "--n", str(N), "--seed", str(SEED),
                        "--duration", str(DURATION), "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300)
    assert o.returncode == 0, o.stderr
    assert o.stdout == (native / "summary.md").read_text()
    assert "0 on disk, 2 run" in o.stderr and "\r" not in o.stderr  # no progress bar off a TTY
    assert files(tmp_path) == files(native)
    bad = subprocess.run([sys.executable, "-m", "crf.campaign", "--n", "2", "--seed", "1",
                          "--out", str(tmp_path / "x"), "--controllers", "aftc,lqr"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "'lqr' is not one of aftc, pid, afftc" in bad.stderr


def test_a_library_of_another_version_is_refused(tmp_path):
    lib = other_version_library(tmp_path)
    code = ("import crf, crf.campaign as c; print(crf.__version__); "
            f"c.run_chunk({SEED}, 2.0, ['aftc'], 0, 1, {crf.identity()!r})")
    o = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={"CRF_LIBRARY": str(lib), "PATH": "/usr/bin:/bin"}, timeout=60)
    assert o.stdout == "9.9.9\n"
    assert o.returncode == 1 and "CrfVersionError: this worker has libcrf 9.9.9" in o.stderr
    assert f"the driver libcrf {crf.__version__}" in o.stderr
    assert "install the driver's crf wheel on every worker" in o.stderr


def _stderr_on_a_terminal(cmd, timeout=300):
    """Runs cmd with stderr on a pseudo-terminal; what it wrote there."""
    import os
    import pty

    master, slave = pty.openpty()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=slave, cwd=ROOT)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # EIO: the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    assert p.wait(timeout=timeout) == 0
    os.close(master)
    return b"".join(chunks).decode()


@pytest.mark.parametrize("runner", ["crf", "python"])
def test_a_progress_bar_with_an_eta_on_a_terminal_only(runner, tmp_path):
    flags = ["--n", "6", "--seed", "1", "--duration", "2", "--out", str(tmp_path)]
    if runner == "crf":
        cmd, done = [str(CRF), "campaign", *flags], "18/18 100.0 %"
    else:
        cmd, done = [sys.executable, "-m", "crf.campaign", *flags, "--chunk", "2"], \
            "3/3 chunks 100.0 %"
    err = _stderr_on_a_terminal(cmd)
    assert "\r[" in err and "ETA" in err, err
    assert f"[{'#' * 30}] {done}" in err, err
    # Off a terminal (the test_the_cli_... test above for Python): no bar.
    o = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert o.returncode == 0 and "\r" not in o.stderr and "ETA" not in o.stderr
