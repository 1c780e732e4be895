"""The figure tables of README.md and docs/ against their one results file, docs/figures.json
(scripts/figures.py): every block is the rendering of the file, every table name is known, every
figure in the file is shown by a page, and the recorders read what the measuring commands print."""
import datetime
import importlib.util
import json
import os
import re
import shutil
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
spec = importlib.util.spec_from_file_location("figures", os.path.join(ROOT, "scripts", "figures.py"))
figures = importlib.util.module_from_spec(spec)
spec.loader.exec_module(figures)


def test_every_figures_block_is_the_rendering_of_the_results_file():
    problems = figures.check(ROOT)
    assert not problems, "\n".join(problems) + "\n(run `make generate`)"


def test_the_pages_have_the_tables_the_file_feeds():
    names = set()
    for page in figures.pages(ROOT):
        with open(os.path.join(ROOT, page), encoding="utf-8") as fh:
            names |= {m.group(1) for m in re.finditer(r"^<!-- figures: ([a-z0-9-]+) -->$",
                                                      fh.read(), re.M)}
    assert names == set(figures.TABLES), "a table is on no page, or a page names an unknown one"


@pytest.fixture
def copy(tmp_path):
    """README.md and docs/ in a scratch root, for the checker to find faults in."""
    shutil.copy(os.path.join(ROOT, "README.md"), tmp_path / "README.md")
    shutil.copytree(os.path.join(ROOT, "docs"), tmp_path / "docs")
    return tmp_path


def edit(path, old, new):
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def block(path, name):
    text = path.read_text(encoding="utf-8")
    start = text.index(f"<!-- figures: {name} -->")
    return text[start:text.index("<!-- /figures -->", start)]


def test_a_hand_edited_table_is_caught_and_render_restores_it(copy):
    page = copy / "docs" / "performance.md"
    original = page.read_text(encoding="utf-8")
    row = next(l for l in block(page, "core-benchmarks").splitlines() if "plant 1 ms step" in l)
    edit(page, row, row.replace("|", "| 1 |", 1))
    assert any("docs/performance.md" in p and "differs" in p for p in figures.check(copy))
    figures.render(copy)
    assert page.read_text(encoding="utf-8") == original
    assert figures.check(copy) == []


def test_an_unknown_table_name_is_caught(copy):
    edit(copy / "docs" / "platforms.md", "<!-- figures: sizes -->",
         "<!-- figures: nosuch -->\n<!-- /figures -->\n<!-- figures: sizes -->")
    assert any("unknown table `nosuch`" in p for p in figures.check(copy))


def test_a_block_without_its_end_is_caught(copy):
    edit(copy / "docs" / "platforms.md", "## Sizes", "<!-- figures: sizes -->\n\n## Sizes")
    assert any("docs/platforms.md" in p and "has no" in p for p in figures.check(copy))
    page = copy / "docs" / "compatibility.md"
    page.write_text(page.read_text(encoding="utf-8") + "\n<!-- figures: masters -->\n",
                    encoding="utf-8")
    assert any("docs/compatibility.md" in p and "has no" in p for p in figures.check(copy))


def test_a_figure_no_page_shows_is_caught(copy):
    path = copy / "docs" / "figures.json"
    data = json.loads(path.read_text(encoding="utf-8"))
    data["groups"]["fmi-calls"]["figures"]["plant fmi2GetInteger (1 value)"] = 5.0
    path.write_text(json.dumps(data), encoding="utf-8")
    assert any("`fmi-calls` / `plant fmi2GetInteger (1 value)` is shown by no page" in p
               for p in figures.check(copy))


def test_a_table_on_no_page_leaves_its_figures_unshown(copy):
    page = copy / "docs" / "platforms.md"
    text = page.read_text(encoding="utf-8")
    start = text.index("<!-- figures: sizes -->")
    end = text.index("<!-- /figures -->", start) + len("<!-- /figures -->")
    page.write_text(text[:start] + text[end:], encoding="utf-8")
    unshown = [p for p in figures.check(copy) if "is shown by no page" in p]
    assert unshown and all("`sizes`" in p for p in unshown)


def test_every_group_names_a_command_that_exists():
    with open(os.path.join(ROOT, "Makefile"), encoding="utf-8") as fh:
        targets = set(re.findall(r"^([A-Za-z0-9_-]+):", fh.read(), re.M))
    data = figures.load(ROOT)
    for name, group in data["groups"].items():
        datetime.date.fromisoformat(group["measured"])
        command = group["command"]
        if command.startswith("make "):
            assert command.split()[1] in targets, f"{name}: {command}"
        elif command.startswith("scripts/"):
            assert os.path.exists(os.path.join(ROOT, command.split()[0])), f"{name}: {command}"
        else:
            assert name == "bounds" and command.startswith("computed"), f"{name}: {command}"
    assert set(data["machine"]) == {"cores", "cpu", "os"}


def test_the_harness_output_is_read_in_ns():
    out = """library: ./target/release/libcrf.so
plant fmi2SetReal (u_F, 2 values)            median      9.52 ns   p99     12.00 ns   (1000 batches of 2000)
plant fmi2DoStep (1 ms)                      median      0.50 us   p99      0.61 us   (1000 batches of 100)
all calls returned fmi2OK
"""
    assert figures.parse_fmi_calls(out) == {"plant fmi2SetReal (u_F, 2 values)": 9.52,
                                            "plant fmi2DoStep (1 ms)": 500.0}


def test_the_callgrind_and_fmpy_outputs_are_read():
    ir = ("c        plant fmi2DoStep (1 ms)                               3851 Ir/call\n"
          "rust     core Plant::step (1 ms)                               3662 Ir/call\n")
    assert figures.parse_instructions(ir) == {"c plant fmi2DoStep (1 ms)": 3851,
                                              "rust core Plant::step (1 ms)": 3662}
    loop = ("fmpy plain FMU2Slave  median    12.50 us/step   worst    13.00 us/step   (5 runs of 10000 steps)\n"
            "fmpy raw ctypes       median     5.20 us/step   worst     5.90 us/step   (5 runs of 10000 steps)\n")
    assert figures.parse_fmpy_loop(loop) == {"plain FMU2Slave": 12.5, "raw ctypes": 5.2}


def test_the_python_simulate_bench_output_is_read():
    out = ("60 s AFTC paper scenario, 60001 samples x 38 signals, median of 11 interleaved runs:\n"
           "python-simulate crf simulate  median 128.64 ms  (min 89.07, max 166.56)\n"
           "python-simulate crf simulate --out  median 887.71 ms  (min 859.99, max 1074.40)\n"
           "python-simulate crf.simulate  median 179.25 ms  (min 112.48, max 215.47)\n"
           "python-simulate ratio  1.393  (crf.simulate / crf simulate; goal < 2)\n")
    assert figures.parse_python_simulate(out) == (
        {"crf simulate": 128_640_000, "crf simulate --out": 887_710_000, "crf.simulate": 179_250_000,
         "ratio": 1.393}, {"samples": 60001, "runs": 11})
    assert figures.parse_python_simulate(out.split("python-simulate ratio")[0]) == ({}, {})


def test_the_platform_and_master_test_lines_are_read():
    out = """
FMI 3.0 aarch64-linux under qemu, aftc: max |de1| = 0 rad, 3.4 s
.
FMI 2.0 win64 under wine, aftc: max |de1| = 2e-16 rad, 0.9 s
FMI 3.0 FMU3Slave loop, pid: max |de1| = 0.000e+00 rad, 1.1 s
[interop] libcosim from ClosedLoop.ssp: e1_1: max|diff| 9.96e-05 (tol 1.00e-03), RMSE 0.000161 (native 0.000161), e1_2: max|diff| 2.10e-04 (tol 1.00e-03), RMSE 0.001 (native 0.001); 1.7 s
[interop] fmpy FMU2Slave loop: e1_1: max|diff| 0.00e+00 (tol 0.00e+00), RMSE 0.000161 (native 0.000161)
[interop] fmi-sim, FMI 3.0 plant alone, u_F = (3.0, 1.0) N: max|diff| theta 1.0e-12, phi_dot 4.5e-11; 0.2 s
"""
    assert figures.parse_platforms(out) == {
        "FMI 3.0 aarch64-linux under qemu": {"aftc": {"max_de1": 0.0, "seconds": 3.4}},
        "FMI 2.0 win64 under wine": {"aftc": {"max_de1": 2e-16, "seconds": 0.9}}}
    masters = figures.parse_masters(out)
    assert masters["libcosim from ClosedLoop.ssp"] == ([9.96e-5, 2.10e-4], 1.7)
    assert masters["fmpy FMU2Slave loop"] == ([0.0], None)
    assert masters["fmi-sim, FMI 3.0 plant alone, u_F = (3.0, 1.0) N"] == ([4.5e-11], 0.2)
    assert masters["FMI 3.0 FMU3Slave loop, pid"] == ([0.0], 1.1)


def test_every_master_label_is_one_the_tests_print():
    text = ""
    for name in sorted(os.listdir(os.path.join(ROOT, "tests", "python"))):
        if name.endswith(".py") and name != "test_figures.py":
            with open(os.path.join(ROOT, "tests", "python", name), encoding="utf-8") as fh:
                text += fh.read()
    patterns = [re.escape(label) for label in re.findall(r'report\(\s*"([^"]+)"', text)]
    for template in re.findall(r'print\(f"(?:\\n|\[interop\] )([^"]*?): max', text):
        parts = re.split(r"\{[^}]*\}", template)
        patterns.append(".+?".join(re.escape(p) for p in parts))
    assert len(patterns) > 10
    for key, row in figures.load(ROOT)["groups"]["masters"]["figures"].items():
        for label in row["labels"]:
            assert any(re.fullmatch(p, label) for p in patterns), (key, label)


def test_criterion_medians_come_from_this_run_only(tmp_path):
    def bench(name, median, when):
        d = tmp_path / "criterion" / name.replace("/", "_") / "new"
        d.mkdir(parents=True)
        (d / "benchmark.json").write_text(json.dumps({"full_id": name}))
        (d / "estimates.json").write_text(json.dumps({"median": {"point_estimate": median}}))
        os.utime(d / "estimates.json", (when, when))
    bench("core Plant::step (1 ms)", 3000.0, 1000)  # another bench group, earlier
    (tmp_path / ".bench-start").touch()
    os.utime(tmp_path / ".bench-start", (2000, 2000))
    bench("plant 1 ms step", 455.5, 3000)
    assert figures.criterion_medians(str(tmp_path)) == {"plant 1 ms step": 455.5}


def test_a_recording_dates_the_group_and_names_a_different_machine(copy):
    figures.store(str(copy), "fmpy-loop", {"raw ctypes": 6.0, "plain FMU2Slave": 13.0},
                  "make bench-fmi RECORD=1")
    data = figures.load(str(copy))
    group = data["groups"]["fmpy-loop"]
    assert group["figures"] == {"raw ctypes": 6.0, "plain FMU2Slave": 13.0}
    assert group["measured"] == datetime.date.today().isoformat()
    assert "provenance" not in group
    if figures.machine() != data["machine"]:
        assert group["machine"] == figures.machine()
    figures.render(str(copy))
    assert "6 µs" in block(copy / "docs" / "performance.md", "closed-loop")
    assert figures.check(str(copy)) == []


def test_the_timing_wrapper_records_wall_and_cpu_and_nothing_on_failure(copy):
    busy = [sys.executable, "-c", "import time; t = time.process_time()\n"
            "while time.process_time() - t < 0.3: pass"]
    figures.timed(str(copy), "build-times", "make demo", busy, "the paper scenario, plots")
    entry = figures.load(str(copy))["groups"]["build-times"]["figures"]["make demo"]
    assert entry["what"] == "the paper scenario, plots"
    assert entry["cpu"] >= 0.3 and entry["wall"] >= entry["cpu"] - 0.05
    assert entry["measured"] == datetime.date.today().isoformat()
    with pytest.raises(SystemExit):
        figures.timed(str(copy), "build-times", "failing", [sys.executable, "-c", "exit(3)"])
    assert "failing" not in figures.load(str(copy))["groups"]["build-times"]["figures"]
    figures.render(str(copy))
    assert "| `make demo` | the paper scenario, plots |" in block(copy / "docs" / "platforms.md",
                                                                "build-times")


def test_a_master_run_updates_the_rows_it_names(copy, tmp_path):
    out = tmp_path / "pytest.txt"
    out.write_text("[interop] fmpy simulate_ssp: e1_1: max|diff| 1.00e-04 (tol 1.00e-03), RMSE 1 "
                   "(native 1), e1_2: max|diff| 3.00e-04 (tol 1.00e-03), RMSE 1 (native 1); 7.5 s\n")
    before = figures.load(str(copy))["groups"]["masters"]["figures"]
    figures.record(str(copy), "masters", str(out))
    after = figures.load(str(copy))["groups"]["masters"]["figures"]
    assert after["fmpy simulate_ssp"]["result"] == "max \\|Δe₁\\| 3.0e-4 rad from native"
    assert after["fmpy simulate_ssp"]["seconds"] == [7.5]
    assert after["fmpy simulate_ssp"]["measured"] == datetime.date.today().isoformat()
    assert {k: v for k, v in after.items() if k != "fmpy simulate_ssp"} == {
        k: v for k, v in before.items() if k != "fmpy simulate_ssp"}


def test_the_recording_machine_becomes_the_file_s_machine_once_everything_is_from_it(copy):
    path = copy / "docs" / "figures.json"
    data = json.loads(path.read_text(encoding="utf-8"))
    data["machine"] = {"cores": 64, "cpu": "another CPU", "os": "another OS"}
    # Every figure from that other machine, also those the file records as from this one.
    for g in data["groups"].values():
        g.pop("machine", None)
        for e in g["figures"].values():
            if isinstance(e, dict):
                e.pop("machine", None)
    path.write_text(json.dumps(data), encoding="utf-8")
    here = figures.machine()
    groups = [name for name, g in data["groups"].items() if not g["command"].startswith("computed")]
    for name in groups:
        g = data["groups"][name]
        assert figures.load(str(copy))["machine"] != here
        if name in ("masters", "build-times", "campaign"):
            figures.store(str(copy), name, {k: dict(v) for k, v in g["figures"].items()},
                          g["command"], merge=True)
        else:
            figures.store(str(copy), name, g["figures"], g["command"])
    data = figures.load(str(copy))
    assert data["machine"] == here
    assert not any("machine" in g for g in data["groups"].values())
    assert not any("machine" in e for g in data["groups"].values() for e in g["figures"].values()
                   if isinstance(e, dict))
    figures.render(str(copy))
    assert figures.check(str(copy)) == []


def test_the_lower_bounds_are_those_the_performance_page_derives():
    """The bounds are computed, not measured: the file holds what docs/performance.md derives."""
    with open(os.path.join(ROOT, "docs", "performance.md"), encoding="utf-8") as fh:
        text = fh.read()
    derivation = text[text.index("## 7. One RK6 step per 1 ms"):]
    bounds = figures.load(ROOT)["groups"]["bounds"]["figures"]
    for key, phrase in (("plant step", "a latency bound of {}"), ("closed loop", "{};"),
                        ("scenario 60 s", "60 001 of those, {}")):
        value = bounds[key]
        shown = f"{value / 1e3:.2f} µs" if value < 1e6 else f"{value / 1e9:.3f} s"
        assert phrase.format(shown) in derivation, (key, shown)


# The output of `make bench-campaign` (benches/campaign_dask.py --n 32 --chunk 4 --repeat 2).
CAMPAIGN_DASK = """round 1: native K=1: 6.50 s wall, 5.48 s CPU (5.48 s in the runner or its workers)
round 1: dask K=1: 6.17 s wall, 5.71 s CPU (5.12 s in the runner or its workers)
round 1: native K=2: 4.84 s wall, 4.75 s CPU (4.75 s in the runner or its workers)
round 1: dask K=2: 5.49 s wall, 6.46 s CPU (5.87 s in the runner or its workers)
round 2: native K=1: 6.80 s wall, 5.42 s CPU (5.42 s in the runner or its workers)

N = 32 scenarios x 3 controllers x 60.0 s, chunk 4 scenarios, median of 2:
| workers | crf campaign (scen/s) | Dask (scen/s) | Dask / native wall | native CPU (s) | Dask CPU (s) | Dask / native CPU | Dask workers' CPU / native |
|---|---|---|---|---|---|---|---|
| 1 | 4.815 | 4.627 | 1.041 | 5.5 | 6.3 | 1.159 | 1.035 |
| 2 | 6.744 | 6.544 | 1.031 | 4.7 | 6.0 | 1.269 | 1.161 |

one scenario (3 controllers) on one core: 0.170 CPU s; N = 1e6: 47 core-hours, so 47 workers for one hour, 53 with 10 % overhead
"""


def test_the_campaign_bench_output_is_read():
    rows, setup = figures.parse_campaign_throughput(CAMPAIGN_DASK)
    assert setup == {"n": 32, "duration": 60.0, "chunk": 4, "repeat": 2}
    assert rows == {
        "1": {"native": 4.815, "dask": 4.627, "wall ratio": 1.041, "native cpu": 5.5,
              "dask cpu": 6.3, "cpu ratio": 1.159, "workers cpu ratio": 1.035},
        "2": {"native": 6.744, "dask": 6.544, "wall ratio": 1.031, "native cpu": 4.7,
              "dask cpu": 6.0, "cpu ratio": 1.269, "workers cpu ratio": 1.161},
        "CPU per scenario": 0.17}
    # A run cut short (no table, or no projection line) records nothing.
    assert figures.parse_campaign_throughput(CAMPAIGN_DASK.split("\nN = ")[0]) == ({}, {})
    assert figures.parse_campaign_throughput(CAMPAIGN_DASK.split("\none scenario")[0]) == ({}, {})


def test_a_campaign_bench_recording_renders_the_table_and_its_projection(copy, tmp_path):
    out = tmp_path / "bench-campaign.txt"
    out.write_text(CAMPAIGN_DASK.replace("median of 2:", "median of 3:"), encoding="utf-8")
    figures.record(str(copy), "campaign-throughput", str(out))
    group = figures.load(str(copy))["groups"]["campaign-throughput"]
    assert group["measured"] == datetime.date.today().isoformat()
    assert group["command"] == "make bench-campaign RECORD=1" and "provenance" not in group
    assert figures.check(str(copy)) != []  # the page still shows the carried figures
    figures.render(str(copy))
    assert figures.check(str(copy)) == []
    shown = block(copy / "docs" / "campaign.md", "campaign-throughput")
    assert "| 1 | 4.82 | 4.63 | 1.04 | 5.5 | 6.3 | 1.16 / 1.03 |" in shown
    assert "| 2 | 6.74 | 6.54 | 1.03 | 4.7 | 6.0 | 1.27 / 1.16 |" in shown
    assert "medians of 3 interleaved rounds" in shown
    # 0.170 CPU s x 10⁶ = 1.7·10⁵ CPU s = 47 core-hours; × 1.159 = 55 workers; 24 h on 2 cores.
    assert "costs 0.170 CPU s" in shown and "1.7·10⁵ CPU s = 47 core-hours" in shown
    assert "55 at Dask's CPU ratio on 1 worker (1.16)" in shown
    assert "2 cores take 24 hours" in shown
    empty = tmp_path / "empty.txt"
    empty.write_text("round 1: native K=1: 6.50 s wall\n", encoding="utf-8")
    with pytest.raises(SystemExit):
        figures.record(str(copy), "campaign-throughput", str(empty))
