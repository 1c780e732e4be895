"""The FMI 3.0 FMUs (fmu/fmi3/, `make fmu`): fmpy's validation, and the paper scenario through a
hand-written fmpy FMU3Slave loop against the native runner, sample by sample (docs/fmi3.md §3)."""

import os
import shutil
import subprocess
import time
from ctypes import byref, c_bool, c_double, c_uint

import numpy as np
import pytest
from conftest import CRF, ROOT, enumeration_items
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

ROBOT3 = os.path.join(ROOT, "fmu", "fmi3", "ContinuumRobot.fmu")
CONTROLLER3 = os.path.join(ROOT, "fmu", "fmi3", "AftcController.fmu")
# The controllers by name; their numbers come from the FMU (enumeration_items).
ALGORITHMS = ("aftc", "pid", "afftc")
T_END, H = 60.0, 1e-3


@pytest.fixture(scope="module")
def fmus3():
    for path in (ROBOT3, CONTROLLER3, CRF):
        if not os.path.exists(path):
            pytest.fail(f"{path} is missing: run `make fmu` first")
    return ROBOT3, CONTROLLER3


@pytest.mark.parametrize("path", [ROBOT3, CONTROLLER3])
def test_fmpy_validates_the_fmi3_fmus(fmus3, path):
    assert validate_fmu(path) == []


class Slave3:
    """One FMI 3.0 instance through fmpy's FMU3Slave, with raw ctypes calls in the loop."""

    def __init__(self, path, name, log=None, categories=None):
        """`log(status, category, message)` receives what the FMU logs (fmpy prints it when
        None). With `categories`, the instance is created with loggingOn = fmi3True and then
        logs those categories only (FMI 3.0 §2.3.1: with loggingOn = fmi3False an FMU must not
        call logMessage at all)."""
        self.md = read_model_description(path)
        assert self.md.fmiVersion == "3.0"
        self.dir = extract(path)
        self.fmu = FMU3Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log, self.categories = log, categories
        self.instantiate()

    def instantiate(self):
        log = self.log
        callback = None if log is None else (
            lambda env, status, category, message:
                log(status, (category or b"").decode(), message.decode()))
        self.fmu.instantiate(loggingOn=self.categories is not None, logMessage=callback)
        if self.categories is not None:
            self.fmu.setDebugLogging(False, [])
            self.fmu.setDebugLogging(True, self.categories)

    def renew(self):
        """A fresh instance from the loaded library (fmi3FreeInstance, fmi3InstantiateCoSimulation)."""
        self.fmu.fmi3FreeInstance(self.fmu.component)
        self.instantiate()

    def floats(self, names):
        n = len(names)
        return (c_uint * n)(*[self.vars[x].valueReference for x in names]), (c_double * n)(), n

    def get(self, arrays):
        vrs, values, n = arrays
        assert self.fmu.fmi3GetFloat64(self.fmu.component, vrs, n, values, n) == 0
        return values

    def set(self, arrays, source):
        vrs, values, n = arrays
        for i in range(n):
            values[i] = source[i]
        assert self.fmu.fmi3SetFloat64(self.fmu.component, vrs, n, values, n) == 0

    def step(self, t, h):
        event, terminate, early, last = c_bool(), c_bool(), c_bool(), c_double()
        status = self.fmu.fmi3DoStep(self.fmu.component, t, h, c_bool(True), byref(event),
                                     byref(terminate), byref(early), byref(last))
        assert status == 0
        # Reported truthfully: no events, no stop request, no early return, the step's end.
        assert not event.value and not terminate.value and not early.value
        assert last.value == t + h

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def loop3(algorithm):
    """The native runner's Gauss-Seidel order (examples/python/crf_master.py), in FMI 3.0."""
    robot, ctrl = Slave3(ROBOT3, "robot"), Slave3(CONTROLLER3, "controller")
    try:
        vr = ctrl.vars["algorithm"].valueReference
        # The algorithm is an Enumeration: FMI 3.0 sets it through Int64.
        ctrl.fmu.setInt64([vr], [enumeration_items(CONTROLLER3, "Algorithm")[algorithm]])
        for s in (robot, ctrl):
            s.fmu.enterInitializationMode(startTime=0.0, stopTime=T_END)
            s.fmu.exitInitializationMode()
        state = ["theta", "phi", "theta_dot", "phi_dot"]
        robot_state, ctrl_state = robot.floats(state), ctrl.floats(state)
        force, robot_force = ctrl.floats(["u_F1", "u_F2"]), robot.floats(["u_F1", "u_F2"])
        watch = ctrl.floats(["e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2"])
        n = int(round(T_END / H))
        rec = np.empty((n + 1, 7))
        t = 0.0
        for k in range(n + 1):
            ctrl.set(ctrl_state, robot.get(robot_state))
            u = ctrl.get(force)
            rec[k, 0] = t
            rec[k, 1:] = ctrl.get(watch)
            if k < n:
                robot.set(robot_force, u)
                robot.step(t, H)
                ctrl.step(t, H)
                t += H
        names = ["time", "e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2"]
        return {name: rec[:, i] for i, name in enumerate(names)}
    finally:
        robot.close()
        ctrl.close()


def native_run(algorithm, tmp_path):
    csv = tmp_path / f"{algorithm}.csv"
    subprocess.run([CRF, "simulate", "--controller", algorithm, "--out", str(csv)],
                   check=True, capture_output=True)
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_fmu3slave_loop_matches_the_native_runner_at_every_sample(fmus3, algorithm, tmp_path):
    start = time.perf_counter()
    run = loop3(algorithm)
    seconds = time.perf_counter() - start
    ref = native_run(algorithm, tmp_path)
    assert np.array_equal(run["time"], ref["time"])
    worst = max(float(np.max(np.abs(run[x] - ref[x]))) for x in ("e1_1", "e1_2"))
    print(f"\nFMI 3.0 FMU3Slave loop, {algorithm}: max |de1| = {worst:.3e} rad, {seconds:.1f} s")
    assert worst <= 1e-12
    if algorithm == "aftc":
        for i in ("1", "2"):
            assert np.all(run["k_b" + i] < run["e1_" + i])
            assert np.all(run["e1_" + i] < run["k_c" + i])


def test_event_mode_and_early_return_are_refused(fmus3):
    md = read_model_description(CONTROLLER3)
    d = extract(CONTROLLER3)
    try:
        for kwargs in ({"eventModeUsed": True}, {"earlyReturnAllowed": True}):
            fmu = FMU3Slave(guid=md.guid, unzipDirectory=d,
                            modelIdentifier=md.coSimulation.modelIdentifier, instanceName="x")
            with pytest.raises(Exception):
                fmu.instantiate(**kwargs)
    finally:
        shutil.rmtree(d, ignore_errors=True)
