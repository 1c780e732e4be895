"""scripts/reference-tools-compare.py and scripts/reference-tools-samples.py, the checks behind
scripts/reference-tools-run.sh (docs/compatibility.md §2): rows matched by sample index across
fmusim's quoted CSV and the native runner's plain one, the row after an event standing for its
instant, the largest difference found where it is, and each verdict's exit status (0 within
the tolerance, 1 beyond it or on a NaN, 2 when there is nothing to compare); a Model Exchange
run's outputs held between the sample events at k T."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMPARE = os.path.join(ROOT, "scripts", "reference-tools-compare.py")
SAMPLES = os.path.join(ROOT, "scripts", "reference-tools-samples.py")


def write(path, header, rows, quoted=False):
    names = [f'"{h}"' for h in header] if quoted else header
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    return str(path)


def run(script, *args):
    p = subprocess.run([sys.executable, script, *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout


def compare(*args):
    return run(COMPARE, *args)


def samples(*args):
    return run(SAMPLES, *args)


def trajectory(n, offset=0.0, at=None):
    rows = []
    for k in range(n):
        e = 1e-3 * k
        rows.append([k * 1e-3, e + (offset if k == at else 0.0), -e])
    return rows


def test_identical_trajectories_agree(tmp_path):
    a = write(tmp_path / "a.csv", ["time", "e1_1", "e1_2"], trajectory(50), quoted=True)
    b = write(tmp_path / "b.csv", ["time", "e1_1", "e1_2"], trajectory(50))
    code, out = compare(a, b, "--tol", "0")
    assert code == 0, out
    assert out.startswith("50 samples") and "max|diff| 0 " in out, out


def test_a_difference_beyond_the_tolerance_fails_and_is_located(tmp_path):
    a = write(tmp_path / "a.csv", ["time", "e1_1", "e1_2"], trajectory(50, 3e-9, at=37))
    b = write(tmp_path / "b.csv", ["time", "e1_1", "e1_2"], trajectory(50))
    code, out = compare(a, b, "--tol", "1e-9", "--columns", "e1_1,e1_2")
    assert code == 1, out
    assert "e1_1 at t = 0.037 s" in out and "FAIL" in out, out
    assert compare(a, b, "--tol", "1e-8")[0] == 0


def test_a_partial_run_compares_over_the_shared_samples(tmp_path):
    full = trajectory(100)
    a = write(tmp_path / "tail.csv", ["time", "e1_1", "e1_2"], full[60:])
    b = write(tmp_path / "full.csv", ["time", "e1_1", "e1_2"], full)
    code, out = compare(a, b)
    assert code == 0 and out.startswith("40 samples"), out


def test_nan_fails(tmp_path):
    rows = trajectory(10)
    rows[4][1] = float("nan")
    a = write(tmp_path / "a.csv", ["time", "e1_1", "e1_2"], rows)
    b = write(tmp_path / "b.csv", ["time", "e1_1", "e1_2"], trajectory(10))
    code, out = compare(a, b, "--tol", "1")
    assert code == 1 and "not a number" in out, out


def test_nothing_to_compare_is_not_a_pass(tmp_path):
    b = write(tmp_path / "b.csv", ["time", "e1_1", "e1_2"], trajectory(10))
    header_only = write(tmp_path / "h.csv", ["time", "e1_1", "e1_2"], [], quoted=True)
    assert compare(header_only, b)[0] == 2
    assert compare(tmp_path / "missing.csv", b)[0] == 2
    other = write(tmp_path / "o.csv", ["time", "theta"], trajectory(10))
    assert compare(other, b, "--columns", "e1_1")[0] == 2


def test_an_event_instant_compares_its_row_after_the_event(tmp_path):
    # ME: two rows at t = 0.002 s, the value jumps there; CS: one row, the value after the jump.
    me = [[0.0, 1.0], [0.001, 1.0], [0.002, 1.0], [0.002, 2.0], [0.003, 2.0]]
    cs = [[0.0, 1.0], [0.001, 1.0], [0.002, 2.0], [0.003, 2.0]]
    a = write(tmp_path / "me.csv", ["time", "u1"], me, quoted=True)
    b = write(tmp_path / "cs.csv", ["time", "u1"], cs)
    code, out = compare(a, b, "--tol", "0")
    assert code == 0 and out.startswith("4 samples (5 and 4 rows)"), out
    # In either file: the CS run against itself with the jump's rows swapped.
    swapped = write(tmp_path / "sw.csv", ["time", "u1"], me[:2] + [me[3], me[2]] + me[4:])
    code, out = compare(swapped, b, "--tol", "0.5")
    assert code == 1 and "u1 at t = 0.002 s" in out, out
    assert compare(b, swapped, "--tol", "0.5")[0] == 1


def sampled(period, n, per_sample=4, jump_at=None, extra_event=None):
    """fmusim-like ME rows of a model sampled every `period`: `per_sample` output points per
    sample, two rows at each sample instant, the value k after sample k."""
    rows = [[0.0, 0.0]]
    for k in range(n):
        for j in range(1, per_sample + 1):
            t = (k * per_sample + j) * period / per_sample
            rows.append([t, float(k) + (0.5 if jump_at == (k, j) else 0.0)])
            if j == per_sample:
                rows.append([t, float(k + 1)])
    if extra_event is not None:
        i = next(i for i, r in enumerate(rows) if r[0] > extra_event)
        rows[i:i] = [[extra_event, rows[i - 1][1]], [extra_event, rows[i - 1][1]]]
    return rows


def test_outputs_held_between_the_samples_pass(tmp_path):
    f = write(tmp_path / "me.csv", ["time", "u_F1"], sampled(1e-3, 20), quoted=True)
    code, out = samples(f, "--period", "1e-3")
    assert code == 0, out
    assert "20 event instants" in out and "20 of them changed u_F1" in out, out


def test_a_change_between_samples_fails_and_is_located(tmp_path):
    f = write(tmp_path / "me.csv", ["time", "u_F1"], sampled(1e-3, 20, jump_at=(7, 2)), quoted=True)
    code, out = samples(f, "--period", "1e-3")
    assert code == 1 and "u_F1 changed between t = 0.007250000 s" in out, out


def test_an_event_off_the_sample_times_fails(tmp_path):
    f = write(tmp_path / "me.csv", ["time", "u_F1"], sampled(1e-3, 20, extra_event=0.0105),
              quoted=True)
    code, out = samples(f, "--period", "1e-3")
    assert code == 1 and "event at t = 0.010500000 s" in out, out


def test_a_sample_without_an_event_fails(tmp_path):
    f = write(tmp_path / "me.csv", ["time", "u_F1"], sampled(1e-3, 20), quoted=True)
    assert samples(f, "--period", "5e-4")[0] == 1
    code, out = samples(f, "--period", "1e-3", "--stop", "0.025")
    assert code == 1 and "no event at the sample t = 0.021000000 s" in out, out


def test_a_continuous_output_fails(tmp_path):
    f = write(tmp_path / "run.csv", ["time", "e1_1", "e1_2"], trajectory(10), quoted=True)
    code, out = samples(f, "--period", "1e-3")
    assert code == 1 and "not at an event" in out, out


def test_no_event_is_not_a_pass(tmp_path):
    constant = [[k * 1e-3, 1.0] for k in range(10)]
    f = write(tmp_path / "run.csv", ["time", "u_F1"], constant, quoted=True)
    assert samples(f, "--period", "1e-3")[0] == 2
    assert samples(tmp_path / "missing.csv", "--period", "1e-3")[0] == 2
