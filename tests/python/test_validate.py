"""Static validation and a stand-alone simulation of each FMU with fmpy, in Co-Simulation and
in Model Exchange."""

import os

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

FMI3 = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                    "fmu", "fmi3")


def all_four(fmus):
    return [*fmus, os.path.join(FMI3, "ContinuumRobot.fmu"), os.path.join(FMI3, "AftcController.fmu")]


@pytest.mark.parametrize("which", [0, 1, 2, 3])
def test_validate_fmu_reports_no_problem(fmus, which):
    path = all_four(fmus)[which]
    assert os.path.exists(path), f"{path} is missing: run `make fmu` first"
    assert validate_fmu(path) == []


@pytest.mark.parametrize("which", [0, 1])
def test_both_standards_declare_model_exchange_with_the_plant_states(fmus, which):
    robot = read_model_description(all_four(fmus)[2 * which])
    ctrl = read_model_description(all_four(fmus)[2 * which + 1])
    for md in (robot, ctrl):
        assert md.modelExchange is not None and md.coSimulation is not None
        assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
        # Time events only (the fault switches, the samples): no state events to locate.
        assert md.numberOfEventIndicators == 0
    derivatives = {u.variable.name: u.variable.derivative.name for u in robot.derivatives}
    assert derivatives == {f"der({x})": x for x in ("theta", "phi", "theta_dot", "phi_dot")}
    # q' = q_dot: der(theta) depends on theta_dot alone; the accelerations on u_F and the states.
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in robot.derivatives}
    assert deps["der(theta)"] == ["theta_dot"] and deps["der(phi)"] == ["phi_dot"]
    assert deps["der(theta_dot)"] == sorted(["u_F1", "theta", "phi", "theta_dot", "phi_dot"])
    # The controller is sampled: no continuous state.
    assert ctrl.derivatives == []


def test_model_descriptions_declare_capabilities_defaults_and_units(fmus):
    robot = read_model_description(fmus[0])
    ctrl = read_model_description(fmus[1])
    for md in (robot, ctrl):
        cs = md.coSimulation
        assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
        assert cs.canHandleVariableCommunicationStepSize
        assert not cs.providesDirectionalDerivative
        assert md.defaultExperiment.stopTime == "60.0" or float(md.defaultExperiment.stopTime) == 60.0
        assert float(md.defaultExperiment.stepSize) == 0.001
        assert all(v.description for v in md.modelVariables)
        assert {u.name for u in md.unitDefinitions} >= {v.unit for v in md.modelVariables if v.unit}
    names = {v.name: v for v in ctrl.modelVariables}
    assert names["algorithm"].type == "Enumeration" and names["algorithm"].start == "1"
    items = {i.name: int(i.value) for t in ctrl.typeDefinitions if t.name == "Algorithm" for i in t.items}
    assert items == {"AFTC": 1, "PID": 2, "AFFTC": 3}
    # The plant's measured outputs (states, disturbance, friction) depend on no input, so a
    # plant-controller loop has no algebraic loop. The applied force u and the lumped term xi
    # depend on u_F: in Model Exchange they are those of the input at the instant (in
    # Co-Simulation, of the last step, a dependency declared but not used, which costs a master
    # nothing). The controller's force depends on all four inputs (at every sample event in
    # Model Exchange, at every communication point in Co-Simulation).
    deps = {u.variable.name: sorted(d.name for d in u.dependencies if d.causality == "input")
            for u in robot.outputs}
    measured = ["theta", "phi", "theta_dot", "phi_dot", "d1", "d2", "F_b1", "F_b2"]
    assert all(deps[name] == [] for name in measured), deps
    assert deps["u1"] == ["u_F1"] and deps["u2"] == ["u_F2"]
    assert deps["xi1"] == ["u_F1"] and deps["xi2"] == ["u_F2"]
    assert set(deps) == set(measured) | {"u1", "u2", "xi1", "xi2"}
    u_f1 = next(u for u in ctrl.outputs if u.variable.name == "u_F1")
    assert sorted(d.name for d in u_f1.dependencies) == ["phi", "phi_dot", "theta", "theta_dot"]


def test_simulate_fmu_runs_each_alone(fmus):
    robot = simulate_fmu(fmus[0], stop_time=60.0, output_interval=1e-3)
    assert len(robot) == 60001 and np.isfinite(robot["theta"]).all()
    # Unforced, the robot sags under gravity and the friction bias, and stays finite.
    assert abs(robot["theta"][-1]) > 0.01
    ctrl = simulate_fmu(fmus[1], stop_time=5.0, output_interval=1e-3)
    assert len(ctrl) == 5001 and np.isfinite(ctrl["u_F1"]).all()
    # With the inputs left at 0, e1 = -q_d: the bounds are soon violated and reported.
    assert ctrl["bound_ok"][0] and not ctrl["bound_ok"][-1]


@pytest.mark.parametrize("which", [1, 3])
def test_controller_as_model_exchange_holds_u_f_between_the_samples(fmus, which):
    path = all_four(fmus)[which]
    period = 1e-3  # sample_period's start value
    y = {"theta": 0.1, "phi": -0.1, "theta_dot": 0.0, "phi_dot": 0.0}
    me = simulate_fmu(path, fmi_type="ModelExchange", stop_time=2.0, output_interval=period / 4,
                      start_values=y)
    t = me["time"]
    outputs = [v.variable.name for v in read_model_description(path).outputs]
    values = np.stack([np.asarray(me[name], dtype=float) for name in outputs], axis=1)
    changed = np.any(values[1:] != values[:-1], axis=1)
    at_event = t[1:] == t[:-1]
    # Every output changes only at an event, every event is at a sample k T and every k T
    # up to the stop is one.
    assert not np.any(changed & ~at_event), t[1:][changed & ~at_event][:5]
    k = np.round(t[1:][at_event] / period)
    assert np.all(np.abs(t[1:][at_event] - k * period) <= 1e-9 * period)
    assert set(k.astype(int)) >= set(range(1, 2001))
    # The raw command follows the changing reference at every sample (u_F itself sits at its
    # limit for most of this open-loop run).
    raw = np.asarray(me["u_F_raw1"], dtype=float)
    assert np.count_nonzero(raw[1:] != raw[:-1]) >= 1990
    # After each sample event u_F is Co-Simulation's at that communication point.
    cs = simulate_fmu(path, stop_time=2.0, output_interval=period, start_values=y)
    after = {int(round(tk / period)): i for i, tk in enumerate(t)}  # the last row of an instant
    idx = [after[int(round(tk / period))] for tk in cs["time"]]
    for name in ("u_F1", "u_F2", "u_F_raw1"):
        assert np.max(np.abs(me[name][idx] - cs[name])) <= 1e-9 * max(1.0, np.max(np.abs(cs[name])))
