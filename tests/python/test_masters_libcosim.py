"""DNV's libcosim (Open Simulation Platform) through libcosimpy 0.0.6 as the master: once from
fmu/ClosedLoop.ssp, once with the two FMUs connected in code. libcosim steps in Jacobi order, so
the trajectory is compared with the one-step-lag tolerance of interop.py."""

import numpy as np
import pytest
from libcosimpy.CosimEnums import CosimExecutionState
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import CONTROLLER, ROBOT
from interop import (H, REALS, SSP, T_END, Stopwatch, check_against_native, lag_tolerance,
                     report, ssp_parameters)

MEASUREMENTS = ["theta", "phi", "theta_dot", "phi_dot"]
FORCES = ["u_F1", "u_F2"]
NANOSECONDS = 1_000_000_000

# Its FMI library reports a harmless "Start attribute is required" for independent variables
# and warns that the Enumeration parameters are not supported (their start value, AFTC, holds).
log_output_level(CosimLogLevel.ERROR)


def variables(execution, slave):
    """{name: (value reference, type)}; libcosim gives the names as bytes."""
    return {v.name.decode(): (v.reference, v.type) for v in execution.slave_variables(slave)}


def run_to_end(execution, controller):
    """Steps to 60 s, recording the controller's e1, bounds and bound_ok after every step."""
    names = variables(execution, controller)
    reals = [names[n][0] for n in REALS]
    flag = [names["bound_ok"][0]]
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    n = int(round(T_END / H))
    rows = np.empty((n, len(REALS)))
    ok = np.empty(n)
    for k in range(n):
        assert execution.step()
        rows[k] = observer.last_real_values(controller, reals)
        ok[k] = observer.last_boolean_values(controller, flag)[0]
    status = execution.status()
    assert status.current_time == round(T_END * NANOSECONDS)
    assert status.state != CosimExecutionState.ERROR.value
    # After step k the observer holds the values at t_k: the run starts at native index 1.
    return {**{name: rows[:, i] for i, name in enumerate(REALS)}, "bound_ok": ok}


def test_libcosim_from_the_ssp_file(fmus, native_trajectory):
    with Stopwatch() as clock:
        execution = CosimExecution.from_ssp_file(SSP)
        assert execution.num_slaves() == 2
        run = run_to_end(execution, execution.slave_index_from_instance_name("controller"))
    stats = check_against_native("libcosim from ClosedLoop.ssp", run, native_trajectory,
                                 lag_tolerance(native_trajectory), first=1)
    report("libcosim from ClosedLoop.ssp", stats, clock.seconds)


def set_initial_values(execution, slave, values):
    names = variables(execution, slave)
    for name, value in values.items():
        if name not in names:  # an Enumeration: libcosim does not see it (its start holds)
            continue
        vr, _ = names[name]
        if isinstance(value, bool):
            assert execution.boolean_initial_value(slave, vr, value), name
        elif isinstance(value, int):
            assert execution.integer_initial_value(slave, vr, value), name
        else:
            assert execution.real_initial_value(slave, vr, value), name


def connected_in_code(forces=FORCES):
    execution = CosimExecution.from_step_size(round(H * NANOSECONDS))
    robot = execution.add_local_slave(CosimLocalSlave(ROBOT, "robot"))
    controller = execution.add_local_slave(CosimLocalSlave(CONTROLLER, "controller"))
    assert (robot, controller) == (0, 1)
    r, c = variables(execution, robot), variables(execution, controller)
    # connect_* return the C status: 0 is success.
    for q in MEASUREMENTS:
        assert execution.connect_real_variables(robot, r[q][0], controller, c[q][0]) == 0, q
    for u in forces:
        assert execution.connect_real_variables(controller, c[u][0], robot, r[u][0]) == 0, u
    params = ssp_parameters()
    set_initial_values(execution, robot, params["robot"])
    set_initial_values(execution, controller, params["controller"])
    return run_to_end(execution, controller)


def test_libcosim_with_the_fmus_connected_in_code(fmus, native_trajectory):
    with Stopwatch() as clock:
        run = connected_in_code()
    stats = check_against_native("libcosim connected in code", run, native_trajectory,
                                 lag_tolerance(native_trajectory), first=1)
    report("libcosim connected in code", stats, clock.seconds)


def test_the_comparison_catches_a_lost_force_connection(fmus, native_trajectory):
    # Measured: without u_F2 the phi error is 1e5 TOL off the native run (theta 160 TOL).
    run = connected_in_code(forces=["u_F1"])
    with pytest.raises(AssertionError, match="e1_1|e1_2"):
        check_against_native("libcosim without u_F2", run, native_trajectory,
                             lag_tolerance(native_trajectory), first=1)


def test_a_wrong_connection_is_refused(fmus):
    execution = CosimExecution.from_step_size(round(H * NANOSECONDS))
    robot = execution.add_local_slave(CosimLocalSlave(ROBOT, "robot"))
    controller = execution.add_local_slave(CosimLocalSlave(CONTROLLER, "controller"))
    r, c = variables(execution, robot), variables(execution, controller)
    # Output to output: libcosim checks causalities against our model descriptions.
    status = execution.connect_real_variables(robot, r["theta"][0], controller, c["u_F1"][0])
    assert status != 0
