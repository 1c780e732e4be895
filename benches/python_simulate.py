"""crf.simulate against the native runner: the 60 s paper scenario (AFTC), wall time per run.

Interleaved rounds, each timing `crf simulate --t-end 60` (the native runner as a process, as
`make bench RECORD=1` times it), the same with `--out` (the native runner writing every
sample, the data crf.simulate returns, to a CSV) and `crf.simulate(t_end=60.0)` in this
process (every signal at every sample into NumPy arrays). The first round warms the caches
and is not counted. Prints the medians and the ratio crf.simulate / crf simulate.

    .venv/bin/python benches/python_simulate.py [--runs 11]
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import crf

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CRF = os.path.join(ROOT, "target", "release", "crf")


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=11)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "run.csv")
        runs = {
            "crf simulate": lambda: subprocess.run([CRF, "simulate", "--t-end", "60"],
                                                   check=True, stdout=subprocess.DEVNULL),
            "crf simulate --out": lambda: subprocess.run(
                [CRF, "simulate", "--t-end", "60", "--out", csv], check=True,
                stdout=subprocess.DEVNULL),
            "crf.simulate": lambda: crf.simulate(t_end=60.0),
        }
        walls = {k: [] for k in runs}
        for r in range(a.runs + 1):
            for name, f in runs.items():
                w = timed(f)
                if r:
                    walls[name].append(w)
    rows = len(crf.simulate(t_end=60.0)["time"])
    print(f"60 s AFTC paper scenario, {rows} samples x {len(crf.columns())} signals, "
          f"median of {a.runs} interleaved runs:")
    med = {k: statistics.median(v) for k, v in walls.items()}
    for name, m in med.items():
        print(f"python-simulate {name}  median {m * 1e3:.2f} ms  "
              f"(min {min(walls[name]) * 1e3:.2f}, max {max(walls[name]) * 1e3:.2f})")
    ratio = med["crf.simulate"] / med["crf simulate"]
    print(f"python-simulate ratio  {ratio:.3f}  (crf.simulate / crf simulate; goal < 2)")
    return 0 if ratio < 2 else 1


if __name__ == "__main__":
    sys.exit(main())
