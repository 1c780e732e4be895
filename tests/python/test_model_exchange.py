"""Model Exchange beside Co-Simulation (docs/model-exchange.md).

The plant: fmpy's own Model Exchange loop (CVode) integrates its four states under a constant
force and must agree with the Co-Simulation plant (RK6 at 1 ms, accurate to 1e-12 rad here) to
within CVode's own error, with the fault switches handled as time events. The closed loop:
examples/python/me_closed_loop.py runs both FMUs as Model Exchange (the controller's samples are
time events) and is held against `crf simulate`, sample by sample.
"""

import os
import subprocess
import time

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import CONTROLLER, CRF, ROBOT, ROOT

FMI3 = {name: os.path.join(ROOT, "fmu", "fmi3", os.path.basename(path))
        for name, path in (("robot", ROBOT), ("controller", CONTROLLER))}
PLANTS = {"2.0": ROBOT, "3.0": FMI3["robot"]}
LOOPS = {"2.0": (ROBOT, CONTROLLER), "3.0": (FMI3["robot"], FMI3["controller"])}
ANGLES = ["theta", "phi"]
FORCE = {"u_F1": 1.0, "u_F2": 0.5}
# Three switches inside the run: the gain and bias fault from 4 s, phi's actuator stuck from 6
# to 7.5 s.
FAULTS = {"fault_onset": 4.0, "stuck_enabled": True, "stuck_joint": 2, "stuck_start": 6.0,
          "stuck_duration": 1.5}


def figure(what, against, diff, seconds):
    """One line that `make record-model-exchange` records into docs/figures.json."""
    print(f"\n[model-exchange] {what} | {against} | {diff:.2e} | {seconds:.2f}")


def plant_runs(path, start_values, rtol, t_end=10.0):
    """Co-Simulation and Model Exchange runs, with the wall time of each."""
    common = dict(stop_time=t_end, output_interval=1e-3, start_values=start_values, output=ANGLES)
    t0 = time.perf_counter()
    cs = simulate_fmu(path, fmi_type="CoSimulation", step_size=1e-3, **common)
    t1 = time.perf_counter()
    me = simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                      **common)
    return cs, me, (t1 - t0, time.perf_counter() - t1)


def at_samples(run, times):
    """The row at each of `times`: at an event time fmpy writes the values before and after
    the event, and the later one is the value at that time."""
    idx = np.searchsorted(run["time"], times, side="right") - 1
    assert np.allclose(run["time"][idx], times, rtol=0, atol=1e-12)
    return run[idx]


def largest_difference(a, b):
    return max(float(np.max(np.abs(a[q] - b[q]))) for q in ANGLES)


@pytest.mark.parametrize("version", sorted(PLANTS))
def test_plant_model_exchange_matches_co_simulation(fmus, version):
    cs, me, (t_cs, t_me) = plant_runs(PLANTS[version], FORCE, rtol=1e-10)
    diff = largest_difference(cs, at_samples(me, cs["time"]))
    figure(f"FMI {version} plant, u_F = (1, 0.5) N, 10 s: fmpy Co-Simulation, step 1 ms",
           "—", 0.0, t_cs)
    figure(f"FMI {version} plant, u_F = (1, 0.5) N, 10 s: fmpy Model Exchange, CVode rtol "
           "1e-10", "Co-Simulation (θ, φ)", diff, t_me)
    assert diff <= 1e-8


def test_fault_switches_are_time_events(fmus):
    start = dict(FORCE, **FAULTS)
    cs, me, (_, t_me) = plant_runs(ROBOT, start, rtol=1e-12)
    # Each switch is an event: fmpy records the instant twice, before and after.
    times, counts = np.unique(me["time"], return_counts=True)
    assert list(times[counts > 1]) == [4.0, 6.0, 7.5]
    diff = largest_difference(cs, at_samples(me, cs["time"]))
    healthy = simulate_fmu(ROBOT, fmi_type="ModelExchange", solver="CVode",
                           relative_tolerance=1e-12, stop_time=10.0, output_interval=1e-3,
                           start_values=dict(start, fault_enabled=False), output=ANGLES)
    effect = largest_difference(at_samples(me, cs["time"]), at_samples(healthy, cs["time"]))
    figure(f"FMI 2.0 plant, faults switching at 4, 6 and 7.5 s (they move it by {effect:.2f} "
           "rad), 10 s: Model Exchange, CVode rtol 1e-12", "Co-Simulation (θ, φ)", diff, t_me)
    assert effect > 0.1
    assert diff <= 1e-9


def native_run(algorithm, tmp_path, integrator="rk6"):
    scenario = subprocess.run([CRF, "scenario"], check=True, capture_output=True,
                              text=True).stdout
    assert 'integrator = "rk6"' in scenario
    path = tmp_path / f"{integrator}.toml"
    path.write_text(scenario.replace('integrator = "rk6"', f'integrator = "{integrator}"'))
    csv = tmp_path / f"{algorithm}-{integrator}.csv"
    subprocess.run([CRF, "simulate", "--scenario", str(path), "--controller", algorithm,
                    "--out", str(csv)], check=True, capture_output=True)
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def e1_difference(run, native):
    assert len(run["time"]) == len(native["time"])
    assert np.max(np.abs(run["time"] - native["time"])) < 1e-9
    return np.maximum(np.abs(run["e1_1"] - native["e1_1"]), np.abs(run["e1_2"] - native["e1_2"]))


def inside_bounds(run):
    return bool(np.all((run["k_b1"] < run["e1_1"]) & (run["e1_1"] < run["k_c1"])
                       & (run["k_b2"] < run["e1_2"]) & (run["e1_2"] < run["k_c2"])))


@pytest.mark.parametrize("algorithm,version", [("aftc", "2.0"), ("pid", "2.0")])
def test_model_exchange_closed_loop_follows_the_native_runner(fmus, tmp_path, algorithm,
                                                               version):
    from me_closed_loop import closed_loop

    t0 = time.perf_counter()
    run = closed_loop(*LOOPS[version], algorithm=algorithm, t_end=60.0)
    seconds = time.perf_counter() - t0
    native = native_run(algorithm, tmp_path)
    diff = float(np.max(e1_difference(run, native)))
    figure(f"FMI {version} Model Exchange closed loop, {algorithm.upper()}, 60 s, RK4 at 1 ms",
           "`crf simulate` (RK6), e₁ at every sample", diff, seconds)
    assert diff <= 1e-6
    if algorithm == "aftc":
        assert inside_bounds(run) and np.all(run["bound_ok"] == 1)


def test_model_exchange_aftc_loop_is_the_native_rk4_loop(fmus, tmp_path):
    """The loop's RK4 at the sample period is the plant's own RK4 with internal_step = T: the
    two closed loops differ by rounding only, so the samples, the event times and the commits
    agree exactly."""
    from me_closed_loop import closed_loop

    t0 = time.perf_counter()
    run = closed_loop(*LOOPS["3.0"], algorithm="aftc", t_end=60.0)
    seconds = time.perf_counter() - t0
    diff = float(np.max(e1_difference(run, native_run("aftc", tmp_path, "rk4"))))
    figure("FMI 3.0 Model Exchange closed loop, AFTC, 60 s, RK4 at 1 ms",
           "`crf simulate` with the plant's RK4, e₁ at every sample", diff, seconds)
    assert diff <= 1e-12
    assert inside_bounds(run)


def test_model_exchange_afftc_loop_agrees_as_long_as_two_native_integrators_do(fmus, tmp_path):
    """AFFTC's closed loop amplifies any difference in the plant's integration (two native runs
    with RK6 and RK4 part by 6e-3 rad): the Model Exchange loop must follow the native one for
    as long as those two agree to 1e-6 rad."""
    from me_closed_loop import closed_loop

    t0 = time.perf_counter()
    run = closed_loop(*LOOPS["3.0"], algorithm="afftc", t_end=60.0)
    seconds = time.perf_counter() - t0
    rk6, rk4 = native_run("afftc", tmp_path), native_run("afftc", tmp_path, "rk4")
    parting = e1_difference(rk4, rk6) > 1e-6
    assert parting.any(), "the two native integrators never part: tighten this test"
    until = int(np.argmax(parting))
    diff = e1_difference(run, rk6)
    t_part = rk6["time"][until]
    figure(f"FMI 3.0 Model Exchange closed loop, AFFTC, first {t_part:.3f} s (until native "
           "RK6 and RK4 part by 1e-6 rad), RK4 at 1 ms", "`crf simulate` (RK6)",
           float(np.max(diff[:until])), seconds)
    figure("FMI 3.0 Model Exchange closed loop, AFFTC, 60 s, RK4 at 1 ms",
           "`crf simulate` (RK6); native RK6 against native RK4 differ by "
           f"{np.max(e1_difference(rk4, rk6)):.1e} rad", float(np.max(diff)), seconds)
    assert np.max(diff[:until]) <= 1e-6
    # The command stays within the controller's output range, as in Co-Simulation.
    start = {v.name: float(v.start) for v in read_model_description(CONTROLLER).modelVariables
             if v.name.startswith("u_F_m")}
    for j in ("1", "2"):
        u = run["u_F" + j]
        assert np.all(np.isfinite(u))
        assert start["u_F_min" + j] <= u.min() and u.max() <= start["u_F_max" + j]
