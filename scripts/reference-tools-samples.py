#!/usr/bin/env python3
"""Checks that a Model Exchange run of a sampled model holds its outputs between the samples,
for scripts/reference-tools-run.sh.

    reference-tools-samples.py RUN.csv --period T [--columns c1,c2] [--start T0] [--stop T1]

RUN.csv is fmusim's output (quoted header, one row per output point and two rows at an event
instant: the values before and after the event). The samples are time events at T0 + k T
(T0 defaults to the first row's time). Columns: the given ones, or every column but time.
The check passes when every change of a column between two consecutive rows is across an
event instant (the two rows share their time), every event instant is a sample time (within
1e-9 T), and every sample time after T0 up to T1 (default: the last row's time) is an event
instant. Prints one line: the rows, the event instants, how many of them changed a column,
and the verdict (exit 0 on a pass, 1 on a failure or a value that is not a number, 2 when the
file or a column is missing or there is no event at all).
Standard library only.
"""
import argparse
import csv
import math
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--period", type=float, required=True)
    ap.add_argument("--columns")
    ap.add_argument("--start", type=float)
    ap.add_argument("--stop", type=float)
    args = ap.parse_args()
    try:
        with open(args.run, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        print(f"cannot check: {e}")
        return 2
    if len(rows) < 2:
        print(f"cannot check: {args.run} has no rows")
        return 2
    header = [h.strip() for h in rows[0]]
    cols = args.columns.split(",") if args.columns else [h for h in header if h != "time"]
    missing = [c for c in ["time", *cols] if c not in header]
    if missing:
        print(f"cannot check: column(s) {','.join(missing)} missing")
        return 2
    it = header.index("time")
    idx = [header.index(c) for c in cols]
    data = []
    for r in rows[1:]:
        values = [float(r[it])] + [float(r[j]) for j in idx]
        if any(math.isnan(x) for x in values):
            print(f"{args.run}: a value is not a number at t = {values[0]:.6f} s: FAIL")
            return 1
        data.append(values)
    t0 = data[0][0] if args.start is None else args.start
    t1 = data[-1][0] if args.stop is None else args.stop
    period = args.period
    tol = 1e-9 * period

    def sample_index(t):
        k = round((t - t0) / period)
        return k if abs(t - (t0 + k * period)) <= tol else None

    events = set()
    changed = 0
    for prev, row in zip(data, data[1:]):
        at_event = row[0] == prev[0]
        if at_event:
            k = sample_index(row[0])
            if k is None:
                print(f"an event at t = {row[0]:.9f} s, not a sample time t0 + k T: FAIL")
                return 1
            events.add(k)
        moved = [c for c, a, b in zip(cols, prev[1:], row[1:]) if a != b]
        if moved and not at_event:
            print(f"{moved[0]} changed between t = {prev[0]:.9f} s and {row[0]:.9f} s, "
                  f"not at an event: FAIL")
            return 1
        changed += bool(moved)
    if not events:
        print(f"cannot check: no event instant in {len(data)} rows")
        return 2
    expected = set(range(1, math.floor((t1 - t0) / period + 1e-9) + 1))
    absent = sorted(expected - events)
    if absent:
        print(f"no event at the sample t = {t0 + absent[0] * period:.9f} s "
              f"({len(absent)} of {len(expected)} samples absent): FAIL")
        return 1
    what = ",".join(cols) if len(cols) <= 4 else f"one of {len(cols)} columns"
    print(f"{len(data)} rows, {len(events)} event instants, all at t0 + k T (T = {period:g} s), "
          f"{changed} of them changed {what}, held between: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
