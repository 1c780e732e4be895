"""The example FMUs in the FMI Cross-Check layout (`make compat`, scripts/compat.py,
docs/compat.md), judged by fmpy 0.3.32's cross-check tools: validate_vendor_repo must report no
problem, and fmpy's cross-check simulation of every FMU of this platform's folders must
reproduce its _ref.csv within the rules' epsilon band (fmpy.util.validate_result: no sample
outside). Tampered copies show that both catch what they are meant to.

The band is 10 % of each signal's range wide; the exact replay checks the files to the bit:
stepped like the native runner (t += h), the FMI 2.0 plant and controller fed their _in.csv
reproduce their _ref.csv exactly, so the inputs are the native run's, on the right rows."""

import os
import re
import shutil
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from conftest import CRF, ROOT, crate_package

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import compat  # noqa: E402

SCRIPT = os.path.join(ROOT, "scripts", "compat.py")
FMU_DIR = Path(ROOT) / "fmu"
EXACT = 1e-12  # the exact replay: the native runner's arithmetic, so 0 measured


@pytest.fixture(scope="module")
def tree(fmus, tmp_path_factory):
    out = tmp_path_factory.mktemp("compat")
    start = time.perf_counter()
    run = subprocess.run([sys.executable, SCRIPT, "--crf", CRF, "--fmu", str(FMU_DIR),
                          "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    print(f"[compat] scripts/compat.py: {time.perf_counter() - start:.1f} s")
    return out


def version():
    return crate_package()["version"]


def folders(root):
    return sorted(p for p in (Path(root) / "fmus").glob("*/*/*/*/*/*") if p.is_dir())


def binaries(fmu, prefix=""):
    with zipfile.ZipFile(fmu) as z:
        return {m.group(1) for n in z.namelist()
                if (m := re.match(re.escape(prefix) + r"binaries/([^/]+)/.+", n))}


def expected_folders():
    """(FMI version, platform, model) of every folder: one per binaries/ folder of the FMU,
    read here from the archives; the container's only where its components have one too."""
    out = set()
    for fmi, path in [("2.0", "ContinuumRobot.fmu"), ("2.0", "AftcController.fmu"),
                      ("3.0", "fmi3/ContinuumRobot.fmu"), ("3.0", "fmi3/AftcController.fmu")]:
        out |= {(fmi, p, Path(path).stem) for p in binaries(FMU_DIR / path)}
    loop = FMU_DIR / "ClosedLoop.fmu"
    plats = binaries(loop)
    for component in ("ContinuumRobot", "AftcController"):
        plats &= binaries(loop, f"resources/{component}/")
    return out | {("3.0", p, "ClosedLoop") for p in plats}


def read_rows(path):
    lines = Path(path).read_text().splitlines()
    return lines[0].split(","), [[float(x) for x in line.split(",")] for line in lines[1:]]


def test_layout_files_and_rules(tree):
    """The folders, one per platform each FMU carries, with the rules' files, names and CSV
    format (what validate_vendor_repo does not look at: quoting, time covering StartTime to
    StopTime, the inputs being all of the FMU's inputs, at most 10 reference variables)."""
    from fmpy import read_model_description
    from fmpy.util import read_ref_opt_file

    v = version()
    assert subprocess.run([CRF, "--version"], capture_output=True, text=True,
                          check=True).stdout.split() == ["crf", v]
    found = {(d.parts[-6], d.parts[-4], d.name) for d in folders(tree)}
    assert found == expected_folders()
    plats = {(fmi, p) for fmi, p, _ in found}
    assert {p for fmi, p in plats if fmi == "2.0"} >= {"linux64", "win64", "darwin64",
                                                      "aarch64-linux"}
    assert {p for fmi, p in plats if fmi == "3.0"} >= {"x86_64-linux", "aarch64-linux",
                                                      "x86_64-windows", "x86_64-darwin",
                                                      "aarch64-darwin"}
    for d in folders(tree):
        fmi, kind, plat, tool, ver, model = d.parts[-6:]
        assert (kind, tool, ver) == ("cs", "crf", v)
        fmu = d / f"{model}.fmu"
        md = read_model_description(str(fmu))
        inputs = [x.name for x in md.modelVariables if x.causality == "input"]
        outputs = {x.name for x in md.modelVariables if x.causality == "output"}
        source = FMU_DIR / ("fmi3" if fmi == "3.0" and model != "ClosedLoop" else "") / fmu.name
        assert fmu.read_bytes() == source.read_bytes(), f"{fmu} is not {source}"
        assert fmu.stat().st_size <= 10e6
        names = {f"{model}.fmu", f"{model}_ref.csv", f"{model}_ref.opt", "README.md"}
        assert {f.name for f in d.iterdir()} == names | ({f"{model}_in.csv"} if inputs else set())
        opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
        assert opt["StepSize"] == float(md.defaultExperiment.stepSize)
        for suffix, allowed in [("_in.csv", inputs), ("_ref.csv", outputs)]:
            path = d / f"{model}{suffix}"
            if not path.exists():
                continue
            assert path.stat().st_size <= 1e6, path
            header, rows = read_rows(path)
            assert all(re.fullmatch(r'"[^"]+"', h) for h in header), f"{path}: {header}"
            names = [h.strip('"') for h in header]
            assert names[0] == "time" and set(names[1:]) <= set(allowed)
            if suffix == "_in.csv":
                assert names[1:] == inputs  # the rules: the inputs of the modelDescription
            else:
                assert 1 <= len(names) - 1 <= 10
            t = np.array([r[0] for r in rows])
            assert np.all(np.diff(t) > 0) and all(len(r) == len(names) for r in rows)
            assert t[0] == opt["StartTime"] and t[-1] == opt["StopTime"], path
        text = (d / "README.md").read_text()
        assert f"crf {v}" in text and f"`{plat}`" in text


def test_validate_vendor_repo_reports_no_problem(tree, monkeypatch):
    """fmpy's validator finds no problem; it validates the FMI 2.0 folders of the rules'
    platforms only and skips FMI 3.0 and aarch64-linux without a word, so those are given to
    its per-folder check, which must find no problem either."""
    from fmpy.cross_check import validate_vendor_repo as vvr

    visited = []
    check = vvr.validate_test_fmu
    monkeypatch.setattr(vvr, "validate_test_fmu", lambda d: visited.append(Path(d)) or check(d))
    count, results, problems = vvr.validate_repo(str(tree))
    assert problems == [] and results == 0
    assert count == len(folders(tree))  # it counts the folders it skips as validated
    inside = [d for d in folders(tree) if d.parts[-6] == "2.0" and d.parts[-4] in
              compat.RULES_PLATFORMS]
    assert sorted(visited) == inside
    print(f"[compat] validate_vendor_repo: {len(problems)} problems, {count} folders counted, "
          f"{len(visited)} validated: " + ", ".join(sorted({d.parts[-4] for d in visited})))
    for d in folders(tree):
        if d not in inside:
            assert check(str(d)) == [], d
    monkeypatch.undo()
    count, problems, skipped = compat.validate(tree)
    assert problems == [] and sorted(skipped) == sorted(set(folders(tree)) - set(inside))


def tampered(tree, tmp_path, fmi, plat, model):
    """A tree of one folder of `tree`, copied."""
    src = next(d for d in folders(tree) if d.parts[-6] == fmi and d.parts[-4] == plat
               and d.name == model)
    dst = tmp_path / src.relative_to(tree)
    shutil.copytree(src, dst)
    return tmp_path, dst


def swap_rows(path):
    lines = path.read_text().splitlines()
    lines[5], lines[6] = lines[6], lines[5]
    path.write_text("\n".join(lines) + "\n")


def rename_column(path):
    lines = path.read_text().splitlines()
    lines[0] = lines[0].replace('"theta"', '"theta_x"')
    path.write_text("\n".join(lines) + "\n")


def drop_rel_tol(path):
    path.write_text("".join(x for x in path.read_text().splitlines(True)
                            if not x.startswith("RelTol")))


def grow(path):
    lines = path.read_text().splitlines()
    t = float(lines[-1].split(",")[0])
    extra = [f"{t + 0.001 * (k + 1):.3f},1.0,1.0" for k in range(60000)]
    path.write_text("\n".join(lines + extra) + "\n")


TAMPERING = {
    "time not increasing": ("_ref.csv", swap_rows, "not monotonically increasing"),
    "unknown variable": ("_ref.csv", rename_column, "'theta_x' does not exist in the FMU"),
    "option missing": ("_ref.opt", drop_rel_tol, "Missing element 'RelTol'"),
    "CSV over 1 MB": ("_in.csv", grow, "is larger than 1 MB"),
}


@pytest.mark.parametrize("what", TAMPERING)
def test_validator_reports_a_broken_folder(tree, tmp_path, what):
    """validate_vendor_repo names each broken rule in an FMI 2.0 linux64 folder; the same break
    in an FMI 3.0 folder it skips, and only compat.validate (its per-folder check) reports it."""
    from fmpy.cross_check.validate_vendor_repo import validate_repo

    suffix, breaks, message = TAMPERING[what]
    for fmi, plat, seen_by_fmpy in [("2.0", "linux64", True), ("3.0", "x86_64-linux", False)]:
        root, d = tampered(tree, tmp_path / fmi, fmi, plat, "ContinuumRobot")
        breaks(d / f"ContinuumRobot{suffix}")
        _, _, problems = validate_repo(str(root))
        assert any(message in p for p in problems) == seen_by_fmpy, problems
        _, problems, _ = compat.validate(root)
        assert len(problems) == 1 and message in problems[0], problems


def test_cross_check_reproduces_every_reference(tree):
    """fmpy's cross-check of this platform's folders (FMI 2.0 by cross_check itself, FMI 3.0,
    which it skips, by its steps): every FMU simulated by simulate_fmu with its _in.csv for
    StopTime at StepSize has no sample outside the band of its _ref.csv."""
    assert compat.HOST, "the cross-check runs the x86_64 Linux folders: run on x86_64 Linux"
    start = time.perf_counter()
    results = compat.check(tree)
    print(f"[compat] cross-check: {time.perf_counter() - start:.1f} s")
    for d, r in sorted(results.items()):
        print(f"[compat] {d.relative_to(Path(tree).resolve() / 'fmus').as_posix()}: "
              + compat.describe(r))
    host = [d for d in folders(Path(tree).resolve()) if d.parts[-4] == compat.HOST[d.parts[-6]]]
    assert sorted(results) == host and len(host) == 5
    for d, r in results.items():
        assert r["rel_out"] == 0, f"{d}: {r['rel_out']:.1%} of the samples outside the band"
        stop = compat.folder_options(d)["stop_time"]
        assert r["samples"] == round(stop / 1e-3) + 1, d
        if d.parts[-6] == "2.0":
            assert r["report"] == ("success", 100), f"{d}: fmpy's report says {r['report']}"


def theta_off(d):
    """theta of the _ref.csv moved by a fifth of its range; returns the move."""
    ref = d / f"{d.name}_ref.csv"
    header, rows = read_rows(ref)
    col = [h.strip('"') for h in header].index("theta")
    theta = np.array([r[col] for r in rows])
    shift = float(0.2 * (theta.max() - theta.min()))
    lines = ref.read_text().splitlines()
    for i, r in enumerate(rows):
        cells = lines[i + 1].split(",")
        cells[col] = repr(r[col] + shift)
        lines[i + 1] = ",".join(cells)
    ref.write_text("\n".join(lines) + "\n")
    return shift


def input_late(d):
    """The _in.csv one row late: row k holds the values of row k - 1."""
    path = d / f"{d.name}_in.csv"
    lines = path.read_text().splitlines()
    cells = [x.split(",") for x in lines[1:]]
    late = [",".join(c[:1] + cells[max(k - 1, 0)][1:]) for k, c in enumerate(cells)]
    path.write_text("\n".join(lines[:1] + late) + "\n")


@pytest.mark.parametrize("fmi, plat, model, breaks", [
    ("2.0", "linux64", "ContinuumRobot", theta_off),
    ("3.0", "x86_64-linux", "ContinuumRobot", theta_off),
    ("2.0", "linux64", "ContinuumRobot", input_late),
    ("2.0", "linux64", "AftcController", input_late),
])
def test_cross_check_fails_a_tampered_folder(tree, tmp_path, fmi, plat, model, breaks):
    """The same cross-check on a copy with theta of the _ref.csv off by a fifth of its range, or
    with the input one row late, fails: more than 10 % of the samples outside the band (fmpy's
    report: danger)."""
    root, d = tampered(tree, tmp_path, fmi, plat, model)
    shift = breaks(d)
    results = compat.check(root)
    assert list(results) == [d.resolve()]
    r = results[d.resolve()]
    print(f"[compat] {model} (FMI {fmi}), {breaks.__name__}: {100 * r['rel_out']:.3g} % "
          f"outside the band")
    assert r["rel_out"] > 0.1
    if shift is not None:
        assert r["deviation"]["theta"] == pytest.approx(shift, rel=1e-3)
    if fmi == "2.0":
        assert r["report"][0] == "danger", r["report"]


def replay(d, shift=0):
    """The FMI 2.0 FMU of folder d stepped like the native runner (t += h, h = StepSize), the
    input of row k set at t_k (row k - shift with a shifted input), the outputs read after the
    input: the largest |output - reference| over the reference's rows and variables."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.util import read_csv, read_ref_opt_file

    model = d.name
    fmu = d / f"{model}.fmu"
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    signals = read_csv(str(d / f"{model}_in.csv"))
    reference = read_csv(str(d / f"{model}_ref.csv"))
    opt = read_ref_opt_file(str(d / f"{model}_ref.opt"))
    h, n = opt["StepSize"], len(signals) - 1
    every = round(opt["OutputIntervalLength"] / h)
    inputs, outputs = list(signals.dtype.names[1:]), list(reference.dtype.names[1:])
    unzipped = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=model)
    try:
        slave.instantiate()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        worst, t = 0.0, 0.0
        for k in range(n + 1):
            row = signals[max(k - shift, 0)]
            slave.setReal([vr[x] for x in inputs], [float(row[x]) for x in inputs])
            if k % every == 0:
                got = slave.getReal([vr[x] for x in outputs])
                want = [float(reference[x][k // every]) for x in outputs]
                worst = max(worst, float(np.max(np.abs(np.subtract(got, want)))))
            if k < n:
                slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t += h
        slave.terminate()
        slave.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    return worst


@pytest.mark.parametrize("model", ["ContinuumRobot", "AftcController"])
def test_inputs_replay_the_native_run_exactly(tree, model):
    """Stepped like the native runner, the FMU fed its _in.csv gives its _ref.csv to the bit:
    the input rows are the native run's, at the right rows. The same input one row late misses
    by far more."""
    d = next(d for d in folders(tree) if d.parts[-6] == "2.0" and d.parts[-4] == "linux64"
             and d.name == model)
    exact, late = replay(d), replay(d, shift=1)
    print(f"[compat] {model} (FMI 2.0) replayed with t += h: max |diff| {exact:.3g}, "
          f"input one row late: {late:.3g}")
    assert exact <= EXACT
    assert late > 1e6 * EXACT
