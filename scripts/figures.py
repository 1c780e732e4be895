#!/usr/bin/env python3
"""The measured figures of the documentation: one results file, docs/figures.json, the tables
rendered from it into the marker blocks of README.md and docs/**/*.md, and the recorders that
write the measuring commands' figures into it. Standard library only (Python >= 3.11).

A table sits between `<!-- figures: NAME -->` and `<!-- /figures -->`; nothing inside is
edited by hand.

  scripts/figures.py render                 rewrite every marker block from the file
  scripts/figures.py check                  exit 1 when a block differs from its rendering,
                                            names an unknown table, or the file holds a figure
                                            that no page shows
  scripts/figures.py record GROUP [OUTPUT]  the figures of one measuring command, from its
                                            output (a file, or - for stdin) or, for `core` and
                                            `sizes`, from what it left in target/ and fmu/
  scripts/figures.py simulate [--runs N]    time `crf simulate` (60 s, each algorithm) and
                                            record the medians as group `simulate`
  scripts/figures.py time GROUP KEY [--what TEXT] -- CMD
                                            run CMD, record its wall and CPU time (with its
                                            children's) as KEY of GROUP

The Makefile runs the recorders when RECORD=1 is given (`make bench RECORD=1`, ...). Every
recording sets the group's date and command, and the machine: the file states it once, and a
group measured on another machine names that one instead.
"""

import argparse
import datetime
import glob
import json
import os
import platform
import re
import resource
import statistics
import subprocess
import sys
import time
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILE = os.path.join("docs", "figures.json")
BEGIN = re.compile(r"^<!-- figures: ([a-z0-9-]+) -->$")
END = "<!-- /figures -->"


# ---------------------------------------------------------------------------------------------
# Formatting


def sig(x, digits=3):
    """x to `digits` significant digits, without an exponent for the sizes we print."""
    if x == 0:
        return "0"
    s = f"{x:.{digits}g}"
    if "e" in s:
        s = f"{float(s):f}".rstrip("0").rstrip(".")
    return s


def duration(ns):
    """A time in ns in the unit that reads best."""
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{sig(ns / scale)} {unit}"
    return f"{sig(ns)} ns"


def seconds(s):
    """A wall or CPU time in s: seconds below two minutes, else minutes and seconds."""
    if s < 120:
        return f"{sig(s)} s"
    m, r = divmod(round(s), 60)
    return f"{m} min {r} s" if r else f"{m} min"


def grouped(n):
    """An integer with a space every three digits (25 516)."""
    return f"{int(n):,}".replace(",", " ")


def power(x):
    """x as two significant digits times a power of ten (1.1·10⁵)."""
    mantissa, exponent = f"{x:.1e}".split("e")
    sup = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    return f"{mantissa}·10{str(int(exponent)).translate(sup)}"


def rad(x):
    return "0" if x == 0 else f"{x:.1e}".replace("e-0", "e-")


# ---------------------------------------------------------------------------------------------
# The tables. Each takes a Figures view and returns its lines; `f.get` marks what it shows.


class Figures:
    """The results file, with a record of which figures the rendered tables show."""

    def __init__(self, data):
        self.data = data
        self.shown = set()

    def group(self, name):
        return self.data["groups"][name]

    def get(self, group, key):
        self.shown.add((group, key))
        return self.group(group)["figures"][key]

    def keys(self, group):
        return list(self.group(group)["figures"])

    def all_figures(self):
        return {(g, k) for g, v in self.data["groups"].items() for k in v["figures"]}

    def footer(self, *groups):
        """When and how each group was measured (and on which machine, if not the file's)."""
        parts = []
        for name in groups:
            g = self.group(name)
            # A group recorded entry by entry (masters, build-times) dates each entry.
            entries = [e for e in g["figures"].values() if isinstance(e, dict)]
            dates = sorted({e.get("measured", g["measured"]) for e in entries} or {g["measured"]})
            machines = []
            for e in entries or [{}]:
                m = e.get("machine", g.get("machine"))
                if m and describe(m) not in machines:
                    machines.append(describe(m))
            when = dates[0] if len(dates) == 1 else f"{dates[0]} to {dates[-1]}"
            text = f"{when} with `{g['command']}`"
            if machines:
                text += (", some" if len(entries) > 1 and any(
                    "machine" not in e for e in entries) and "machine" not in g else "")
                text += f" on {' and '.join(machines)}"
            if text not in parts:
                parts.append(text)
        return ["", "Measured " + "; ".join(parts) + "."]


def describe(m):
    return f"{m['cores']} cores, {m['cpu']}, {m['os']}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def t_machine(f):
    return [f"All figures were measured on {describe(f.data['machine'])}, unless a table names "
            "another machine."]


# The headline: each figure with the lower bound the machine allows and its goal.
HEADLINE = [
    # (label, group, key, bound key, goal in the figure's unit, unit)
    ("plant 1 ms step, `fmi2DoStep` from C", "fmi-calls", "plant fmi2DoStep (1 ms)",
     "plant step", 1000.0),
    ("closed loop, plant + AFTC, per 1 ms step through the FMI exports from C", "fmi-calls",
     "closed loop per 1 ms step (plant + AFTC)", "closed loop", 1300.0),
    ("60 s AFTC paper scenario, `crf simulate` (wall)", "simulate", "aftc", "scenario 60 s",
     80e6),
]


def t_performance(f):
    rows = []
    for label, group, key, bound, goal in HEADLINE:
        v = f.get(group, key)
        b = f.get("bounds", bound)
        rows.append([label, duration(v), duration(b), sig(v / b, 2), f"≤ {duration(goal)}",
                     "yes" if v <= goal else "**no**"])
    for key in f.keys("simulate"):
        if key != "aftc":
            rows.append([f"60 s {key.upper()} paper scenario, `crf simulate` (wall)",
                         duration(f.get("simulate", key)), "", "", "", ""])
    camp = f.group("campaign")["figures"]
    for key in camp:
        c = f.get("campaign", key)
        rows.append([f"`crf campaign --n {key} --seed 42` (3 controllers, 2 threads)",
                     f"{seconds(c['wall'])} wall, {seconds(c['cpu'])} CPU", "", "", "", ""])
    lines = table(["per run", "figure", "lower bound", "figure / bound", "goal", "goal met"],
                  rows)
    return lines + f.footer("fmi-calls", "simulate", "campaign") + [
        "", f"The lower bounds are {f.group('bounds')['command']}."]


REFERENCE = ", before (disk loop, RK4 0.1 ms)"


def t_core(f):
    keys = f.keys("core")
    rows = []
    for key in keys:
        if key.endswith(REFERENCE):
            continue
        ref = key + REFERENCE
        rows.append([f"`{key}`", duration(f.get("core", key)),
                     duration(f.get("core", ref)) if ref in keys else ""])
    lines = table(["criterion benchmark (`benches/core.rs`)", "default", "reference configuration"],
                  rows)
    return lines + f.footer("core")


# The FMI calls: the harness name, the core's counterpart in benches/fmi2.rs (or None).
CALLS = [
    ("plant fmi2SetReal (u_F, 2 values)", None),
    ("plant fmi2SetReal (1 value)", None),
    ("plant fmi2GetReal (state, 4 values)", None),
    ("plant fmi2GetReal (1 value)", None),
    ("controller fmi2SetReal (state, 4 values)", None),
    ("controller fmi2SetReal (1 value)", None),
    ("controller fmi2GetReal (u_F, 2 values)", None),
    ("controller fmi2GetReal (1 value)", None),
    ("plant fmi2DoStep (1 ms)", "core Plant::step (1 ms)"),
    ("controller fmi2DoStep (AFTC, 1 ms)", "core ControlUnit sample + advance (AFTC, 1 ms)"),
]


def t_fmi_calls(f):
    rows = []
    for call, core in CALLS:
        ir = f.get("instructions", "c " + call)
        if core:
            own = f.get("instructions", "rust " + core)
            core_cell, over = grouped(own), grouped(ir - own)
        else:
            core_cell, over = "—", grouped(ir)
        rows.append([f"`{call}`", duration(f.get("fmi-calls", call)), grouped(ir), core_cell,
                     over])
    lines = table(["FMI call", "median from C", "instructions", "core's instructions",
                   "adapter's instructions"], rows)
    return lines + f.footer("fmi-calls", "instructions")


def t_closed_loop(f):
    loop = "closed loop per 1 ms step (plant + AFTC)"
    rows = [
        ["core alone, Rust (`benches/fmi2.rs`)", "",
         grouped(f.get("instructions", "rust core closed loop step (plant + AFTC, 1 ms)"))],
        ["FMI exports from Rust (`benches/fmi2.rs`)", "",
         grouped(f.get("instructions", "rust closed loop step via FMI (plant + AFTC, 1 ms)"))],
        ["FMI from C through dlopen (`benches/c/fmi_overhead.c`)",
         duration(f.get("fmi-calls", loop)), grouped(f.get("instructions", "c " + loop))],
    ]
    names = {"raw ctypes": "fmpy, raw ctypes calls, preallocated arrays (`benches/fmpy_loop.py`)",
             "plain FMU2Slave": "fmpy, `FMU2Slave.getReal/setReal/doStep`"}
    for key in f.keys("fmpy-loop"):
        rows.append([names.get(key, f"fmpy, {key}"), duration(f.get("fmpy-loop", key) * 1e3), ""])
    lines = table(["closed loop, plant + AFTC, per 1 ms step", "median", "instructions"], rows)
    return lines + f.footer("fmi-calls", "instructions", "fmpy-loop")


def t_masters(f):
    rows = []
    for key in f.keys("masters"):
        r = f.get("masters", key)
        time_cell = "" if r.get("seconds") is None else ", ".join(
            seconds(s) for s in ([r["seconds"]] if isinstance(r["seconds"], (int, float))
                                 else r["seconds"]))
        result = r["result"] + (f"; {r['note']}" if r.get("note") else "")
        rows.append([r["tool"], r["version"], r["fmus"], result, time_cell, r["run_by"]])
    lines = table(["tool", "version", "FMUs", "result", "wall time", "run by"], rows)
    return lines + f.footer("masters")


def t_platforms(f):
    rows = []
    for key in f.keys("platforms"):
        runs = f.get("platforms", key)
        algs = list(runs)
        de1 = " / ".join(rad(runs[a]["max_de1"]) for a in algs) + " rad"
        times = [runs[a]["seconds"] for a in algs]
        secs = "—" if all(t is None for t in times) else " / ".join(
            "—" if t is None else sig(t, 2) for t in times) + " s"
        rows.append([key, " / ".join(a.upper() for a in algs), de1, secs])
    lines = table(["closed-loop host, libraries", "algorithm",
                   "max \\|Δe₁\\| against `crf simulate`", f.group("platforms")["time"]], rows)
    return lines + f.footer("platforms")


def t_model_exchange(f):
    rows = []
    for key in f.keys("model-exchange"):
        r = f.get("model-exchange", key)
        diff = "—" if r["against"] == "—" else f"{rad(r['max_diff'])} rad"
        rows.append([key, r["against"], diff, seconds(r["seconds"])])
    lines = table(["run", "compared with", "largest difference", "wall time"], rows)
    return lines + f.footer("model-exchange")


def t_sizes(f):
    rows = [[f"`{k}`", grouped(f.get("sizes", k))] for k in f.keys("sizes")]
    return table(["file", "bytes"], rows) + f.footer("sizes")


def t_build_times(f):
    rows = []
    for key in f.keys("build-times"):
        r = f.get("build-times", key)
        cpu = "" if r.get("cpu") is None else seconds(r["cpu"])
        when = r.get("measured", f.group("build-times")["measured"])
        if "machine" in r:
            when += f", {r['machine']['cores']} cores, {r['machine']['cpu']}"
        rows.append([f"`{key}`", r["what"], seconds(r["wall"]), cpu, when])
    lines = table(["command", "what it includes", "wall time", "CPU time", "measured"], rows)
    return lines + f.footer("build-times")


def t_campaign_throughput(f):
    g = f.group("campaign-throughput")
    rows = []
    for key in f.keys("campaign-throughput"):
        if key == PER_SCENARIO:
            continue
        r = f.get("campaign-throughput", key)
        rows.append([key, sig(r["native"]), sig(r["dask"]), f"{r['wall ratio']:.2f}",
                     f"{r['native cpu']:.1f}", f"{r['dask cpu']:.1f}",
                     f"{r['cpu ratio']:.2f} / {r['workers cpu ratio']:.2f}"])
    lines = table(["workers", "`crf campaign` (scenarios/s)", "Dask (scenarios/s)",
                   "Dask / native wall time", "native CPU (s)", "Dask CPU, all (s)",
                   "Dask / native CPU: all / workers"], rows)
    lines += ["", f"N = {g['n']} scenarios × 3 controllers × {sig(g['duration'])} s, chunks of "
              f"{g['chunk']} scenarios, medians of {g['repeat']} interleaved rounds."]
    lines += f.footer("campaign-throughput")
    # Computed, not measured: the projection from the 1-worker native median.
    per = f.get("campaign-throughput", PER_SCENARIO)
    one = f.get("campaign-throughput", "1")
    hours = per * 1e6 / 3600
    lines += ["", f"Computed from the measured medians: one scenario with its three controllers "
              f"costs {per:.3f} CPU s on one core (the median CPU of `crf campaign` on 1 worker, "
              f"divided by N), so N = 10⁶ scenarios are {power(per * 1e6)} CPU s = "
              f"{hours:.0f} core-hours: {hours:.0f} single-threaded workers finish them in an "
              f"hour at the native rate, {hours * one['cpu ratio']:.0f} at Dask's CPU ratio on "
              f"1 worker ({one['cpu ratio']:.2f}), and 2 cores take {hours / 2:.0f} hours."]
    return lines


# The cycle model of docs/embedded.md: cycles = instructions × CPI, at the stated clocks. The
# M7 issues up to two instructions a cycle but waits on the FPU's f64 latencies and on
# branches: CPI 1.0 for code and data in TCM. The M4F runs f64 as integer library calls
# (compiler-builtins' soft float), single issue, with flash wait states hidden by a prefetch
# accelerator (the STM32F4's ART): CPI 1.3.
PIL_CPUS = {
    "mps2-an500": ("cortex-m7", "Cortex-M7, f64 in the FPU", 1.0, (216, 480)),
    "mps2-an386": ("cortex-m4", "Cortex-M4F, f64 in software", 1.3, (168,)),
}
PIL_PERIOD_US = 1000.0  # 1 kHz


def pil_cases(f):
    """(key, entry) of every PIL case, reading each (so each is shown)."""
    return [(k, f.get("pil", k)) for k in f.keys("pil")]


def t_pil_runs(f):
    rows = []
    for _, r in pil_cases(f):
        cpu = PIL_CPUS[r["board"]]
        rows.append([f"{cpu[0]} (`{r['board']}`)", r["law"].upper(), f"`{r['scenario']}`",
                     grouped(r["samples"]), f"{rad(r['max_de1'])} rad", seconds(r["wall_s"])])
    lines = table(["target (QEMU machine)", "law", "scenario", "samples",
                   "max \\|Δe₁\\| against `crf::sim::run`", "wall time"], rows)
    return lines + f.footer("pil")


def t_embedded_cost(f):
    by = {}
    for _, r in pil_cases(f):
        by.setdefault((r["board"], r["law"]), []).append(r)
    rows = []
    for (board, law), runs in by.items():
        _, label, cpi, clocks = PIL_CPUS[board]
        paper = [r for r in runs if r["scenario"] == "paper"] or runs
        median = paper[0]["insn_median"]
        worst = max(r["insn_max"] for r in runs)
        times = [worst * cpi / mhz for mhz in clocks]
        fits = " / ".join(
            f"{sig(t, 2)} µs ({sig(100 * t / PIL_PERIOD_US, 2)} %)" for t in times)
        verdict = "yes" if max(times) < PIL_PERIOD_US else "no"
        rows.append([
            label, law.upper(), grouped(round(median)), grouped(round(worst)),
            f"{cpi:.1f}", " / ".join(f"{m} MHz" for m in clocks), fits, verdict,
            grouped(max(r["stack_controller"] for r in runs)),
            grouped(max(r["stack_total"] for r in runs)),
            grouped(max(r["stack_create"] for r in runs)),
            grouped(runs[0]["flash"]), grouped(runs[0]["ram"]),
        ])
    lines = table(["target", "law", "instructions per sample, median", "max", "CPI (model)",
                   "clock", "worst sample at that clock (share of 1 ms)", "1 kHz fits",
                   "stack per sample below the main loop, bytes",
                   "stack high-water of the samples, bytes",
                   "stack high-water of `crf_controller_create`, bytes",
                   "flash, bytes", "static RAM, bytes"], rows)
    return lines + f.footer("pil")


def t_python_simulate(f):
    g = f.group("python-simulate")
    labels = {"crf simulate": "`crf simulate --t-end 60` (native runner, summary only)",
              "crf simulate --out": "`crf simulate --t-end 60 --out run.csv` (every sample to CSV)",
              "crf.simulate": "`crf.simulate(t_end=60.0)` (every sample into NumPy arrays)"}
    rows = [[labels.get(k, k), duration(f.get("python-simulate", k))]
            for k in f.keys("python-simulate") if k != "ratio"]
    lines = table(["60 s AFTC paper scenario, per run", "median wall time"], rows)
    lines += ["", f"crf.simulate / crf simulate: {f.get('python-simulate', 'ratio'):.2f} "
              f"(goal < 2); medians of {g['runs']} interleaved runs, {g['samples']} samples."]
    return lines + f.footer("python-simulate")


TABLES = {
    "machine": t_machine,
    "python-simulate": t_python_simulate,
    "campaign-throughput": t_campaign_throughput,
    "performance": t_performance,
    "core-benchmarks": t_core,
    "fmi-calls": t_fmi_calls,
    "closed-loop": t_closed_loop,
    "masters": t_masters,
    "platforms": t_platforms,
    "model-exchange": t_model_exchange,
    "sizes": t_sizes,
    "build-times": t_build_times,
    "pil-runs": t_pil_runs,
    "embedded-cost": t_embedded_cost,
}


# ---------------------------------------------------------------------------------------------
# Pages


def pages(root):
    """README.md and docs/**/*.md, relative to root."""
    found = ["README.md"] if os.path.exists(os.path.join(root, "README.md")) else []
    found += sorted(os.path.relpath(p, root) for p in
                    glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))
    return found


def load(root):
    with open(os.path.join(root, FILE), encoding="utf-8") as fh:
        return json.load(fh)


def rewrite(text, figures, where, problems):
    """The page with every block rendered; problems gets each unknown or unclosed block."""
    out, lines, i = [], text.split("\n"), 0
    while i < len(lines):
        out.append(lines[i])
        m = BEGIN.match(lines[i].strip())
        i += 1
        if not m:
            continue
        start = i
        while i < len(lines) and lines[i].strip() != END and not BEGIN.match(lines[i].strip()):
            i += 1
        if i == len(lines) or lines[i].strip() != END:
            problems.append(f"{where}:{start}: block `{m.group(1)}` has no `{END}`")
            out.extend(lines[start:])
            break
        name = m.group(1)
        if name not in TABLES:
            problems.append(f"{where}:{start}: unknown table `{name}` (known: "
                            f"{', '.join(TABLES)})")
            out.extend(lines[start:i])
        else:
            try:
                out.extend(TABLES[name](figures))
            except KeyError as e:
                problems.append(f"{where}:{start}: table `{name}` needs {e} from {FILE}")
                out.extend(lines[start:i])
        out.append(lines[i])
        i += 1
    return "\n".join(out)


def check(root):
    """Every problem of the pages under root against their results file, as text lines."""
    figures, problems = Figures(load(root)), []
    for page in pages(root):
        with open(os.path.join(root, page), encoding="utf-8") as fh:
            text = fh.read()
        new = rewrite(text, figures, page, problems)
        if new != text:
            problems.append(f"{page}: a figures block differs from {FILE} "
                            "(edited by hand? run `make generate`)")
    for group, key in sorted(figures.all_figures() - figures.shown):
        problems.append(f"{FILE}: `{group}` / `{key}` is shown by no page")
    return problems


def render(root):
    figures, problems = Figures(load(root)), []
    for page in pages(root):
        path = os.path.join(root, page)
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        new = rewrite(text, figures, page, problems)
        if new != text:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(new)
            print(f"figures: rewrote {page}")
    return problems


# ---------------------------------------------------------------------------------------------
# Recorders: a measuring command's output to figures


def parse_fmi_calls(text):
    """benches/fmi_overhead.sh: `NAME  median X ns|us  p99 ...` -> {NAME: ns}."""
    out = {}
    for m in re.finditer(r"^(\S.*?)\s+median\s+([0-9.]+) (ns|us)\b", text, re.M):
        out[m.group(1)] = float(m.group(2)) * (1e3 if m.group(3) == "us" else 1.0)
    return out


def parse_instructions(text):
    """benches/fmi_callgrind.sh: `c|rust  NAME  N Ir/call` -> {"c NAME": N}."""
    return {f"{m.group(1)} {m.group(2)}": int(m.group(3)) for m in
            re.finditer(r"^(c|rust)\s+(\S.*?)\s+(-?\d+) Ir/call$", text, re.M)}


def parse_fmpy_loop(text):
    """benches/fmpy_loop.py: `fmpy NAME median X us/step` -> {NAME: µs}."""
    return {m.group(1): float(m.group(2)) for m in
            re.finditer(r"^fmpy (\S.*?)\s+median\s+([0-9.]+) us/step", text, re.M)}


PER_SCENARIO = "CPU per scenario"


def parse_python_simulate(text):
    """benches/python_simulate.py: `python-simulate NAME  median X ms` and the ratio line ->
    ({NAME: ns, "ratio": r}, the run's settings)."""
    setup = re.search(r"^60 s AFTC paper scenario, (\d+) samples x \d+ signals, median of (\d+) "
                      r"interleaved runs:$", text, re.M)
    out = {m.group(1): round(float(m.group(2)) * 1e6) for m in
           re.finditer(r"^python-simulate (\S.*?)  median ([0-9.]+) ms", text, re.M)}
    ratio = re.search(r"^python-simulate ratio  ([0-9.]+)", text, re.M)
    if not setup or not out or not ratio:
        return {}, {}
    out["ratio"] = float(ratio.group(1))
    return out, {"samples": int(setup.group(1)), "runs": int(setup.group(2))}


def parse_campaign_throughput(text):
    """benches/campaign_dask.py: its table of medians, one row per worker count, and the native
    1-worker CPU per scenario -> ({workers: {...}, PER_SCENARIO: s}, the run's settings)."""
    setup = re.search(r"^N = (\d+) scenarios x 3 controllers x ([0-9.]+) s, chunk (\d+) "
                      r"scenarios, median of (\d+):$", text, re.M)
    per = re.search(r"^one scenario \(3 controllers\) on one core: ([0-9.]+) CPU s;", text, re.M)
    if not setup or not per:
        return {}, {}
    out = {}
    num = r"\s*([0-9.]+)\s*"
    for m in re.finditer(r"^\|\s*(\d+)\s*\|" + r"\|".join([num] * 7) + r"\|$", text, re.M):
        v = [float(x) for x in m.groups()[1:]]
        out[m.group(1)] = {"native": v[0], "dask": v[1], "wall ratio": v[2], "native cpu": v[3],
                           "dask cpu": v[4], "cpu ratio": v[5], "workers cpu ratio": v[6]}
    if not out:
        return {}, {}
    out[PER_SCENARIO] = float(per.group(1))
    n, duration, chunk, repeat = setup.groups()
    return out, {"n": int(n), "duration": float(duration), "chunk": int(chunk),
                 "repeat": int(repeat)}


RUN = re.compile(r"^(FMI [23]\.0 .+?), (aftc|pid|afftc): max \|de1\| = (\S+) rad, ([0-9.]+) s$",
                 re.M)


def parse_platforms(text):
    """pytest -s tests/python/test_qemu.py test_wine.py: the foreign closed-loop runs."""
    out = {}
    for m in RUN.finditer(text):
        if "qemu" in m.group(1) or "wine" in m.group(1) or "native host" in m.group(1):
            out.setdefault(m.group(1), {})[m.group(2)] = {
                "max_de1": float(m.group(3)), "seconds": float(m.group(4))}
    return out


def parse_model_exchange(text):
    """pytest -s tests/python/test_model_exchange.py: `[model-exchange] run | against | diff |
    seconds` lines."""
    out = {}
    for m in re.finditer(r"^\[model-exchange\] (.+?) \| (.+?) \| (\S+) \| (\S+)$", text, re.M):
        out[m.group(1)] = {"against": m.group(2), "max_diff": float(m.group(3)),
                           "seconds": float(m.group(4))}
    return out


def parse_pil(text):
    """crf-pil --report: one JSON object per case -> {"<cpu> <law> <scenario>": figures}."""
    out = {}
    for line in text.splitlines():
        if line.strip():
            r = json.loads(line)
            # `machine` is the recording host's in this file: the QEMU board gets its own key.
            keep = {"board": r["machine"]}
            keep.update({k: r[k] for k in ("law", "scenario", "icount_shift", "t_end",
                                      "samples", "max_de1", "ticks_per_insn", "insn_median",
                                      "insn_max", "max_ticks", "stack_total",
                                      "stack_controller", "stack_create", "flash", "ram",
                                      "stack_reserved",
                                      "wall_s")})
            keep["insn_median"] = round(keep["insn_median"], 1)
            keep["insn_max"] = round(keep["insn_max"], 1)
            out[f"{PIL_CPUS[r['machine']][0]} {r['law']} {r['scenario']}"] = keep
    return out


def parse_masters(text):
    """pytest -s of the master tests: {label: (max |Δe₁| θ, φ or None, seconds or None)}."""
    out = {}
    for m in re.finditer(r"^\[interop\] (.+?): (.*?)(?:; ([0-9.]+) s)?$", text, re.M):
        diffs = [float(x) for x in re.findall(r"e1_[12](?:: max\|diff\|)? ([0-9.e+-]+)",
                                              m.group(2))]
        if not diffs:
            diffs = [max(float(x) for x in re.findall(r"\b\w+ ([0-9.]+e[+-]\d+)", m.group(2)))]
        out[m.group(1)] = (diffs, None if m.group(3) is None else float(m.group(3)))
    for m in RUN.finditer(text):
        if "FMU3Slave" in m.group(1):
            out[f"{m.group(1)}, {m.group(2)}"] = ([float(m.group(3))], float(m.group(4)))
    return out


def criterion_medians(target):
    """target/criterion/**/new/estimates.json -> {full benchmark id: median ns}: those written
    since target/.bench-start (`make bench` touches it), so other bench groups stay out."""
    out = {}
    marker = os.path.join(target, ".bench-start")
    since = os.path.getmtime(marker) if os.path.exists(marker) else 0
    for est in sorted(glob.glob(os.path.join(target, "criterion", "**", "new", "estimates.json"),
                                recursive=True)):
        if os.path.getmtime(est) < since:
            continue
        with open(os.path.join(os.path.dirname(est), "benchmark.json"), encoding="utf-8") as fh:
            name = json.load(fh)["full_id"]
        with open(est, encoding="utf-8") as fh:
            out[name] = json.load(fh)["median"]["point_estimate"]
    return out


def fmu_sizes(root):
    """Every FMU of `make fmu` and the size of each library inside the FMI 2.0 and 3.0 plants."""
    out = {}
    for fmu, label in (("fmu/ContinuumRobot.fmu", "FMI 2.0"),
                       ("fmu/fmi3/ContinuumRobot.fmu", "FMI 3.0")):
        with zipfile.ZipFile(os.path.join(root, fmu)) as z:
            for info in sorted(z.infolist(), key=lambda i: i.filename):
                if info.filename.startswith("binaries/") and not info.is_dir():
                    out[f"{label} {info.filename}"] = info.file_size
    for fmu in ("fmu/ContinuumRobot.fmu", "fmu/AftcController.fmu", "fmu/fmi3/ContinuumRobot.fmu",
                "fmu/fmi3/AftcController.fmu", "fmu/ClosedLoop.fmu", "fmu/ClosedLoop.ssp"):
        out[fmu] = os.path.getsize(os.path.join(root, fmu))
    return out


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            names = re.findall(r"^model name\s*:\s*(.+)$", fh.read(), re.M)
        cpu = names[0].strip() if names else cpu
    except OSError:
        pass
    system = platform.system()
    try:
        with open("/etc/os-release", encoding="utf-8") as fh:
            system = re.search(r'^PRETTY_NAME="?([^"\n]+)', fh.read(), re.M).group(1)
    except (OSError, AttributeError):
        pass
    return {"cores": os.cpu_count(), "cpu": f"{cpu} ({platform.machine()})", "os": system}


def store(root, group, figures, command, merge=False, extra=None):
    """Write one group's figures with today's date, the command and (if new) the machine."""
    data = load(root)
    g = data["groups"].setdefault(group, {"figures": {}})
    if not figures:
        sys.exit(f"figures: nothing to record for `{group}` (is that the command's output?)")
    today, here = datetime.date.today().isoformat(), machine()
    if merge:
        # Entry by entry: each new entry carries its own date (and machine, if not the file's).
        for entry in figures.values():
            entry["measured"] = today
            entry.pop("machine", None)
            if here != data["machine"]:
                entry["machine"] = here
        g["figures"] = {**g["figures"], **figures}
        g.setdefault("command", command)
        g.setdefault("measured", today)
        g.setdefault("provenance", "")
        carried = [k for k, e in g["figures"].items()
                   if not (isinstance(e, dict) and e.get("measured") == today)]
        if carried:
            g["provenance"] = (g["provenance"].split(" Recorded ")[0]
                               + f" Recorded {today}: all but {', '.join(carried)}.").strip()
        else:
            # Every entry is fresh: the group is measured, nothing of it is carried.
            g["measured"] = today
            g["command"] = command
            g.pop("provenance", None)
        promote(data, here)
        write(root, data, group, figures)
        return
    g["figures"] = figures
    g["measured"] = today
    g["command"] = command
    g.pop("provenance", None)
    g.update(extra or {})
    if here == data["machine"]:
        g.pop("machine", None)
    else:
        g["machine"] = here
    promote(data, here)
    write(root, data, group, figures)


def promote(data, here):
    """When every measured figure is from the machine `here`, it becomes the file's one machine
    (the computed bounds have no machine)."""
    def on_here(g):
        entries = [e for e in g["figures"].values() if isinstance(e, dict) and "wall" in e
                   or isinstance(e, dict) and "tool" in e]
        if entries and all("measured" in e for e in entries):
            return all(e.get("machine") == here for e in entries)
        return g.get("machine") == here
    measured = [g for g in data["groups"].values() if not g["command"].startswith("computed")]
    if data["machine"] != here and all(on_here(g) for g in measured):
        data["machine"] = here
        for g in data["groups"].values():
            g.pop("machine", None)
            for e in g["figures"].values():
                if isinstance(e, dict):
                    e.pop("machine", None)


def write(root, data, group, figures):
    with open(os.path.join(root, FILE), "w", encoding="utf-8") as fh:
        json.dump(data, fh, indent=2, ensure_ascii=False)
        fh.write("\n")
    print(f"figures: recorded {len(figures)} figures into `{group}` of {FILE}")


COMMANDS = {
    "core": "make bench RECORD=1",
    "fmi-calls": "make bench-fmi RECORD=1",
    "fmpy-loop": "make bench-fmi RECORD=1",
    "instructions": "make bench-fmi-ir RECORD=1",
    "sizes": "make fmu RECORD=1",
    "platforms": "make record-platforms",
    "masters": "make record-masters",
    "model-exchange": "make record-model-exchange",
    "campaign-throughput": "make bench-campaign RECORD=1",
    "pil": "make record-pil",
    "python-simulate": "make bench-py RECORD=1",
}


def record(root, group, source):
    text = ""
    if source:
        with (sys.stdin if source == "-" else open(source, encoding="utf-8")) as fh:
            text = fh.read()
    if group == "core":
        figures = criterion_medians(os.path.join(root, "target"))
    elif group == "sizes":
        figures = fmu_sizes(root)
    elif group == "fmi-calls":
        figures = parse_fmi_calls(text)
    elif group == "instructions":
        figures = parse_instructions(text)
    elif group == "fmpy-loop":
        figures = parse_fmpy_loop(text)
    elif group == "python-simulate":
        figures, extra = parse_python_simulate(text)
        store(root, group, figures, COMMANDS[group], extra=extra)
        return
    elif group == "campaign-throughput":
        figures, extra = parse_campaign_throughput(text)
        store(root, group, figures, COMMANDS[group], extra=extra)
        return
    elif group == "model-exchange":
        figures = parse_model_exchange(text)
        store(root, group, figures, COMMANDS[group],
              extra={"time": "wall time of the run, on one core beside the test's others"})
        return
    elif group == "pil":
        figures = parse_pil(text)
    elif group == "platforms":
        figures = parse_platforms(text)
        extra = {"time": "wall time of the 60 s run, one run in the test"}
        store(root, group, figures, COMMANDS[group], extra=extra)
        return
    elif group == "masters":
        # The rows are the tools; a run updates the result and time of the rows it names.
        runs, rows = parse_masters(text), load(root)["groups"]["masters"]["figures"]
        figures = {}
        for key, row in rows.items():
            hit = [runs[lab] for lab in row.get("labels", []) if lab in runs]
            if hit:
                row = dict(row)
                worst = [max(d) for d, _ in hit]
                row["result"] = (f"max \\|Δe₁\\| {' / '.join(rad(x) for x in worst)} rad from "
                                 "native")
                row["seconds"] = [s for _, s in hit if s is not None] or None
                figures[key] = row
        store(root, group, figures, COMMANDS[group], merge=True)
        return
    else:
        sys.exit(f"figures: no recorder for `{group}` (known: {', '.join(COMMANDS)})")
    store(root, group, figures, COMMANDS[group])


def simulate(root, runs):
    crf = os.path.join(root, "target", "release", "crf")
    figures = {}
    for alg in ("aftc", "pid", "afftc"):
        walls = []
        for _ in range(runs + 1):  # the first run warms the caches
            t0 = time.perf_counter()
            subprocess.run([crf, "simulate", "--controller", alg, "--t-end", "60"], check=True,
                           stdout=subprocess.DEVNULL)
            walls.append((time.perf_counter() - t0) * 1e9)
        figures[alg] = statistics.median(walls[1:])
    store(root, "simulate", figures, "make bench RECORD=1")


def timed(root, group, key, cmd, what=None):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    rc = subprocess.call(cmd)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if rc != 0:
        sys.exit(f"figures: `{' '.join(cmd)}` failed ({rc}): nothing recorded")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    old = load(root)["groups"].get(group, {}).get("figures", {}).get(key, {})
    entry = {"what": what or old.get("what", " ".join(cmd)), "wall": round(wall, 1),
             "cpu": round(cpu, 1)}
    store(root, group, {key: entry}, f"scripts/figures.py time {group} KEY -- COMMAND",
          merge=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=ROOT, help="the repository (default: this script's)")
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("render")
    sub.add_parser("check")
    r = sub.add_parser("record")
    r.add_argument("group")
    r.add_argument("output", nargs="?")
    s = sub.add_parser("simulate")
    s.add_argument("--runs", type=int, default=20)
    t = sub.add_parser("time")
    t.add_argument("group")
    t.add_argument("key")
    t.add_argument("--what", help="what the command includes (default: the entry's, or CMD)")
    argv = sys.argv[1:]
    cmd = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    if a.cmd == "render":
        problems = render(a.root)
    elif a.cmd == "check":
        problems = check(a.root)
    elif a.cmd == "record":
        return record(a.root, a.group, a.output)
    elif a.cmd == "simulate":
        return simulate(a.root, a.runs)
    else:
        if not cmd:
            sys.exit("figures: time GROUP KEY -- COMMAND: the command is missing")
        return timed(a.root, a.group, a.key, cmd, a.what)
    for p in problems:
        print(p, file=sys.stderr)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
