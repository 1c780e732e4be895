"""A Model Exchange closed loop: ContinuumRobot (4 continuous states) and AftcController (a
sampled system whose samples are time events), both as Model Exchange FMUs under fmpy's
FMU2Model (FMI 2.0) or FMU3Model (FMI 3.0), with this script's own solver on the plant's states.

The loop runs from event to event. At each event (the controller's samples t_k = k T and the
plant's fault switches) both FMUs are in Event Mode: the plant's joint state goes to the
controller, its event update takes the sample at t_k and gives u_F, which goes to the plant,
whose own update switches the fault phase when one is due. Between events the plant's states
are integrated with u_F held by classical RK4, `substeps` equal steps per interval, landing
exactly on the next event.

    from me_closed_loop import closed_loop
    run = closed_loop("fmu/ContinuumRobot.fmu", "fmu/AftcController.fmu", algorithm="aftc")
    run["time"], run["e1_1"], run["k_b1"], ...   # numpy arrays, one row per sample

Run as a script it prints the largest |e1| and the samples outside the bounds.
"""

import argparse
import shutil
from ctypes import c_double

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model

from crf_master import enumeration

JOINT = ("theta", "phi", "theta_dot", "phi_dot")
FORCE = ("u_F1", "u_F2")
RECORDED = ("u_F1", "u_F2", "theta_d", "phi_d", "e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2")


class Model:
    """One Model Exchange instance with name -> value-reference maps and ctypes arrays."""

    def __init__(self, path, instance_name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.fmi3 = self.md.fmiVersion.startswith("3")
        cls = FMU3Model if self.fmi3 else FMU2Model
        # fmpy passes `guid` on as FMI 3.0's instantiationToken.
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir, instanceName=instance_name,
                       modelIdentifier=self.md.modelExchange.modelIdentifier)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.nx = self.md.numberOfContinuousStates
        self.x = (c_double * max(self.nx, 1))()
        self.dx = (c_double * max(self.nx, 1))()

    def start(self, t0, parameters):
        f = self.fmu
        f.instantiate()
        # Enumerations and integers: FMI 3.0's Int64, FMI 2.0's Integer.
        set_int = f.setInt64 if self.fmi3 else f.setInteger
        set_real = f.setFloat64 if self.fmi3 else f.setReal
        for name, value in parameters.items():
            if isinstance(value, int) and not isinstance(value, bool):
                set_int([self.vr[name]], [value])
            else:
                set_real([self.vr[name]], [float(value)])
        if self.fmi3:
            f.enterInitializationMode(startTime=t0)
        else:
            f.setupExperiment(startTime=t0)
            f.enterInitializationMode()
        f.exitInitializationMode()  # Event Mode at t0

    def get(self, names):
        vrs = [self.vr[n] for n in names]
        return np.array(self.fmu.getFloat64(vrs) if self.fmi3 else self.fmu.getReal(vrs))

    def set(self, names, values):
        vrs = [self.vr[n] for n in names]
        (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)(vrs, list(map(float, values)))

    def update(self):
        """The event update; returns the next time event (or inf)."""
        r = self.fmu.updateDiscreteStates() if self.fmi3 else self.fmu.newDiscreteStates()
        need, defined, next_time = r[0], r[4], r[5]
        assert not need, "one update settles an event of these models"
        return next_time if defined else np.inf

    def states(self):
        (self.fmu.getContinuousStates)(self.x, self.nx)
        return np.array(self.x[:self.nx])

    def derivatives(self, t, x):
        self.fmu.setTime(t)
        self.x[:] = x
        self.fmu.setContinuousStates(self.x, self.nx)
        if self.fmi3:
            self.fmu.getContinuousStateDerivatives(self.dx, self.nx)
        else:
            self.fmu.getDerivatives(self.dx, self.nx)
        return np.array(self.dx[:self.nx])

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def rk4(f, t0, t1, x, substeps):
    h = (t1 - t0) / substeps
    for i in range(substeps):
        t = t0 + i * h
        k1 = f(t, x)
        k2 = f(t + 0.5 * h, x + 0.5 * h * k1)
        k3 = f(t + 0.5 * h, x + 0.5 * h * k2)
        k4 = f(t1 if i == substeps - 1 else t + h, x + h * k3)
        x = x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
    return x


def closed_loop(robot_fmu, controller_fmu, algorithm="aftc", t_end=60.0, sample_period=1e-3,
                substeps=1, robot_parameters=None):
    robot = Model(robot_fmu, "robot")
    ctrl = Model(controller_fmu, "controller")
    assert robot.nx == 4 and ctrl.nx == 0
    items = enumeration(ctrl.md, "Algorithm")
    ctrl.start(0.0, {"algorithm": items[algorithm], "sample_period": sample_period})
    robot.start(0.0, robot_parameters or {})
    n = int(round(t_end / sample_period)) + 1
    rows = {name: np.empty(n) for name in RECORDED + ("time", "bound_ok")}
    bound_ok = [ctrl.vr["bound_ok"]]
    k, t = 0, 0.0
    x = robot.states()
    while True:
        # Event Mode at t: the plant's state to the controller, its u_F back to the plant.
        ctrl.set(JOINT, robot.get(JOINT))
        next_sample = ctrl.update()
        u = ctrl.get(FORCE)
        robot.set(FORCE, u)
        next_switch = robot.update()
        if k < n and abs(t - k * sample_period) <= 1e-9 * sample_period:
            values = ctrl.get(RECORDED)
            rows["time"][k] = t
            for name, value in zip(RECORDED, values):
                rows[name][k] = value
            rows["bound_ok"][k] = ctrl.fmu.getBoolean(bound_ok)[0]
            k += 1
        if k == n:
            break
        t_next = min(next_sample, next_switch, t_end)
        robot.fmu.enterContinuousTimeMode()
        ctrl.fmu.enterContinuousTimeMode()
        x = rk4(robot.derivatives, t, t_next, x, substeps)
        t = t_next
        robot.derivatives(t, x)  # the states at the event, before it is handled
        robot.fmu.completedIntegratorStep()
        robot.fmu.enterEventMode()
        ctrl.fmu.setTime(t)
        ctrl.fmu.enterEventMode()
    robot.free()
    ctrl.free()
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", default="fmu/ContinuumRobot.fmu")
    p.add_argument("--controller", default="fmu/AftcController.fmu")
    p.add_argument("--algorithm", default="aftc")
    p.add_argument("--t-end", type=float, default=60.0)
    p.add_argument("--substeps", type=int, default=1, help="RK4 steps per sample period")
    a = p.parse_args()
    run = closed_loop(a.robot, a.controller, a.algorithm, a.t_end, substeps=a.substeps)
    outside = int(np.sum(run["bound_ok"] == 0))
    print(f"{a.algorithm}: max |e1| = {np.max(np.abs(run['e1_1'])):.6f}, "
          f"{np.max(np.abs(run['e1_2'])):.6f} rad; {outside} samples outside the bounds")


if __name__ == "__main__":
    main()
