#!/usr/bin/env python3
"""Compares two CSV trajectories sample by sample, for scripts/reference-tools-run.sh.

    reference-tools-compare.py A.csv B.csv [--columns c1,c2] [--step H] [--tol TOL]

Rows are matched by their sample index round(time / H) (default H = 0.001 s), so a file that
covers only part of the other's time range (a run restarted from a saved state) compares over
the samples both have. A Model Exchange run has two rows at an event instant, the values before
and after the event; in each file the last row of a sample index stands for it (the values
after the event, which hold from that instant on, as a Co-Simulation run's row does). Columns: the given ones, or every column both files have except time.
Prints one line: the samples compared, the largest |A - B| and where, and the verdict
(exit 0 when it is at most TOL, 1 when larger or a value is not a number, 2 when a file or a
column is missing or no sample is shared). Standard library only: the CSVs are fmusim's
(quoted header, %.16g) and `crf simulate --out`'s (plain header, shortest round-trip).
"""
import argparse
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path} is empty")
    header = [h.strip() for h in rows[0]]
    if "time" not in header:
        raise ValueError(f"{path} has no time column")
    return header, rows[1:]


def last_rows(rows, it, step):
    """{sample index: the last row with that index}, in the file's order."""
    by_index = {}
    for r in rows:
        by_index[round(float(r[it]) / step)] = r
    return by_index


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--columns")
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--tol", type=float, default=0.0)
    args = ap.parse_args()
    try:
        ha, ra = read(args.a)
        hb, rb = read(args.b)
    except (OSError, ValueError) as e:
        print(f"cannot compare: {e}")
        return 2
    cols = args.columns.split(",") if args.columns else [c for c in ha if c in hb and c != "time"]
    missing = [c for c in cols if c not in ha or c not in hb]
    if missing or not cols:
        print(f"cannot compare: column(s) {','.join(missing) or '(none shared)'} missing")
        return 2
    ia, ib = ha.index("time"), hb.index("time")
    pairs = [(c, ha.index(c), hb.index(c)) for c in cols]
    by_a = last_rows(ra, ia, args.step)
    by_b = last_rows(rb, ib, args.step)
    worst = (0.0, None, None)
    n = 0
    for k, r in by_a.items():
        other = by_b.get(k)
        if other is None:
            continue
        n += 1
        for c, ja, jb in pairs:
            x, y = float(r[ja]), float(other[jb])
            d = abs(x - y)
            if math.isnan(d):
                print(f"{n} samples: {c} is not a number at t = {k * args.step:.3f} s: FAIL")
                return 1
            if d > worst[0] or worst[1] is None:
                worst = (d, c, k)
    if n == 0:
        print(f"cannot compare: no shared sample ({len(ra)} and {len(rb)} rows)")
        return 2
    d, c, k = worst
    ok = d <= args.tol
    print(f"{n} samples ({len(ra)} and {len(rb)} rows), {len(cols)} columns: max|diff| {d:.3g} "
          f"({c} at t = {k * args.step:.3f} s), tol {args.tol:g}: {'ok' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
