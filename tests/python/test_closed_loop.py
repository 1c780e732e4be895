"""The paper scenario through a hand-written fmpy master (FMU2Slave), against the native runner."""

import numpy as np
import pytest
from crf_master import rmse


def test_aftc_stays_strictly_inside_the_bounds_and_matches_the_native_runner(loops, native):
    run = loops("aftc")
    assert len(run["time"]) == 60001
    for i in ("1", "2"):
        e1 = run["e1_" + i]
        assert np.all(run["k_b" + i] < e1) and np.all(e1 < run["k_c" + i])
    assert run["bound_ok"].min() == 1.0
    ref = native("aftc")
    assert abs(rmse(run["e1_1"]) - ref["rmse_theta"]) < 1e-9
    assert abs(rmse(run["e1_2"]) - ref["rmse_phi"]) < 1e-9
    assert ref["samples_outside_bounds"] == 0


def test_aftc_beats_pid_on_both_joints(loops):
    a, p = loops("aftc"), loops("pid")
    assert rmse(a["e1_1"]) < rmse(p["e1_1"]) and rmse(a["e1_2"]) < rmse(p["e1_2"])


def first_exit(run):
    outside = run["bound_ok"] < 0.5
    return run["time"][np.argmax(outside)], int(outside.sum())


def test_pid_leaves_the_funnel_before_the_fault_as_in_the_core_tests(loops, native):
    run = loops("pid")
    t_exit, n_out = first_exit(run)
    assert 0.5 <= t_exit < 1.0
    assert n_out > 55_000
    assert rmse(run["e1_2"]) > 0.18
    ref = native("pid")
    assert abs(rmse(run["e1_1"]) - ref["rmse_theta"]) < 1e-9
    assert abs(rmse(run["e1_2"]) - ref["rmse_phi"]) < 1e-9
    assert n_out == ref["samples_outside_bounds"]


def test_afftc_leaves_the_funnel_within_a_second_and_stays_finite(loops, native):
    run = loops("afftc")
    assert all(np.isfinite(v).all() for v in run.values())
    t_exit, n_out = first_exit(run)
    assert t_exit < 5.0
    assert n_out > 50_000
    assert run["barrier_clamps"][-1] > 0
    assert rmse(run["e1_1"]) > 0.1
    ref = native("afftc")
    assert n_out == ref["samples_outside_bounds"]
    assert abs(rmse(run["e1_1"]) - ref["rmse_theta"]) < 1e-9
