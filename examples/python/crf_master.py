"""A hand-written fmpy master for the closed loop ContinuumRobot.fmu <-> AftcController.fmu.

Per communication point t_k (Gauss-Seidel, the order of the native runner `crf simulate`):
read the robot's state, set it as the controller's inputs, read the control u_F (direct
feedthrough: the control for this very state), set it as the robot's input, then step both FMUs
from t_k over h. Every output of both FMUs is recorded at every t_k.

    from crf_master import closed_loop
    run = closed_loop("fmu/ContinuumRobot.fmu", "fmu/AftcController.fmu", algorithm="aftc")
    run["e1_1"], run["k_b1"], run["u_F1"], ...   # numpy arrays over run["time"]
"""

import shutil
from ctypes import byref, c_int, c_double, c_uint

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave



def enumeration(md, type_name):
    """{lower-cased item name: value} of the Enumeration type `type_name` of a model
    description: the numbers come from the FMU, as the FMU defines them."""
    t = next(t for t in md.typeDefinitions if t.name == type_name)
    return {item.name.lower(): int(item.value) for item in t.items}


class Slave:
    """One FMU instance with name -> value-reference maps and preallocated ctypes arrays."""

    def __init__(self, path, instance_name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu.instantiate()

    def vr(self, name):
        return self.vars[name].valueReference

    def set_parameters(self, values):
        for name, value in values.items():
            v = self.vars[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                raise ValueError(f"{name}: unsupported type {v.type}")

    def reals(self, names):
        """A reusable (vr array, value array, n) triple for fast get/set of these names."""
        n = len(names)
        vrs = (c_uint * n)(*[self.vr(x) for x in names])
        return vrs, (c_double * n)(), n

    def get(self, arrays):
        vrs, values, n = arrays
        self.fmu.fmi2GetReal(self.fmu.component, vrs, n, values)
        return values

    def set(self, arrays, source):
        vrs, values, n = arrays
        for i in range(n):
            values[i] = source[i]
        self.fmu.fmi2SetReal(self.fmu.component, vrs, n, values)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)  # fmpy.extract never removes its folder


def outputs(slave, kind):
    return [v.name for v in slave.md.modelVariables if v.causality == "output" and v.type == kind]


def closed_loop(robot_path, controller_path, algorithm="aftc", t_end=60.0, h=1e-3,
                robot_parameters=None, controller_parameters=None):
    """Runs the loop from 0 to t_end with step h; returns {name: np.array} of all outputs.
    `algorithm`: an item of the controller's Algorithm type by name ("pid") or number."""
    robot = Slave(robot_path, "robot")
    ctrl = Slave(controller_path, "controller")
    try:
        robot.set_parameters(robot_parameters or {})
        algorithms = enumeration(ctrl.md, "Algorithm")
        ctrl.set_parameters({"algorithm": algorithms.get(str(algorithm).lower(), algorithm),
                             **(controller_parameters or {})})
        for s in (robot, ctrl):
            s.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()

        state = ["theta", "phi", "theta_dot", "phi_dot"]
        robot_state = robot.reals(state)
        ctrl_state = ctrl.reals(state)
        force = ctrl.reals(["u_F1", "u_F2"])
        robot_force = robot.reals(["u_F1", "u_F2"])
        robot_names = outputs(robot, "Real")
        ctrl_names = outputs(ctrl, "Real")
        robot_out = robot.reals(robot_names)
        ctrl_out = ctrl.reals(ctrl_names)
        bound_ok_vr = (c_uint * 1)(ctrl.vr("bound_ok"))
        bound_ok = (c_int * 1)()
        count_names = outputs(ctrl, "Integer")
        count_vrs = (c_uint * len(count_names))(*[ctrl.vr(x) for x in count_names])
        counts = (c_int * len(count_names))()

        n = int(round(t_end / h))
        width = 1 + len(robot_names) + len(ctrl_names)
        rec = np.empty((n + 1, width + 1 + len(count_names)))
        t = 0.0
        for k in range(n + 1):
            ctrl.set(ctrl_state, robot.get(robot_state))
            u = ctrl.get(force)
            rec[k, 0] = t
            rec[k, 1:1 + len(robot_names)] = robot.get(robot_out)
            rec[k, 1 + len(robot_names):width] = ctrl.get(ctrl_out)
            ctrl.fmu.fmi2GetBoolean(ctrl.fmu.component, bound_ok_vr, 1, bound_ok)
            rec[k, width] = bound_ok[0]
            ctrl.fmu.fmi2GetInteger(ctrl.fmu.component, count_vrs, len(count_names), counts)
            rec[k, width + 1:] = counts
            if k < n:
                robot.set(robot_force, u)
                robot.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t += h  # the native runner's clock, so both see the very same times
        names = (["time"] + robot_names
                 + ["ctrl_" + x if x in robot_names else x for x in ctrl_names]
                 + ["bound_ok"] + count_names)
        return {name: rec[:, i] for i, name in enumerate(names)}
    finally:
        robot.close()
        ctrl.close()


def rmse(x):
    return float(np.sqrt(np.mean(np.square(x))))
