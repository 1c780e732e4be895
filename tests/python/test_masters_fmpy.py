"""fmpy as the master: the hand-written Gauss-Seidel FMU2Slave loop (examples/python/crf_master.py)
and fmpy.ssp.simulation.simulate_ssp on fmu/ClosedLoop.ssp, each against the native runner's
trajectory (tolerances: interop.py)."""

import numpy as np
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet

from interop import (H, SSP, T_END, Stopwatch, check_against_native, lag_tolerance, report,
                     ssp_parameters)


def test_hand_written_loop_follows_the_native_trajectory_exactly(loops, native_trajectory):
    run = loops("aftc")  # the session's run, shared with test_closed_loop.py
    assert np.array_equal(run["time"], native_trajectory["time"])
    stats = check_against_native("fmpy FMU2Slave loop", run, native_trajectory, 1e-12)
    report("fmpy FMU2Slave loop", stats, None)


def test_simulate_ssp_runs_the_closed_loop_with_the_bound_parameter_set(fmus, native_trajectory):
    # simulate_ssp ignores the SSD's bindings unless given them, named component.variable.
    params = ParameterSet(name="paper")
    for component, values in ssp_parameters().items():
        for name, value in values.items():
            params.parameters.append(Parameter(name=f"{component}.{name}", value=value))
    with Stopwatch() as clock:
        result = simulate_ssp(SSP, stop_time=T_END, step_size=H, parameter_set=params)
    # Each row holds the connectors after the step that starts at its time stamp, i.e. the
    # values at t_k+1; summing t += h makes it take one step past 60 s, which is dropped.
    assert np.allclose(result["time"][:3], [0.0, H, 2 * H])
    n = int(round(T_END / H))
    run = {name: result["controller." + name][:n]
           for name in ("e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2", "bound_ok")}
    stats = check_against_native("fmpy simulate_ssp", run, native_trajectory,
                                 lag_tolerance(native_trajectory), first=1)
    report("fmpy simulate_ssp", stats, clock.seconds)
