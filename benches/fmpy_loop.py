"""The closed loop ContinuumRobot.fmu <-> AftcController.fmu driven from fmpy, µs per 1 ms step.

Two masters, the same Gauss-Seidel exchange as benches/c/fmi_overhead.c: `plain` uses fmpy's
FMU2Slave methods (getReal/setReal/doStep with Python lists), `raw` calls the fmi2* ctypes
functions of each library directly, with preallocated arrays. Each run is
`--seconds` of the paper scenario from t = 0; reported are the median and the worst of
`--runs` runs. Every status is checked (fmpy raises on anything but fmi2OK).

    .venv/bin/python benches/fmpy_loop.py [--seconds 10] [--runs 5]
"""

import argparse
import os
import shutil
import statistics
import sys
import time
from ctypes import c_double, c_uint

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FMUS = {name: os.path.join(ROOT, "fmu", f"{name}.fmu") for name in ("ContinuumRobot", "AftcController")}
STATE = ["theta", "phi", "theta_dot", "phi_dot"]
FORCE = ["u_F1", "u_F2"]
H = 1e-3


class Pair:
    """Both FMUs extracted and instantiated once; `start` re-initialises them at t = 0."""

    def __init__(self):
        self.slaves, self.dirs, self.vrs = [], [], []
        for name, path in FMUS.items():
            md = read_model_description(path)
            d = extract(path)
            s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=name, instanceName=name)
            s.instantiate()
            self.slaves.append(s)
            self.dirs.append(d)
            self.vrs.append({v.name: v.valueReference for v in md.modelVariables})

    def start(self):
        for s in self.slaves:
            s.reset()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.exitInitializationMode()

    def close(self):
        for s, d in zip(self.slaves, self.dirs):
            s.terminate()
            s.freeInstance()
            shutil.rmtree(d, ignore_errors=True)


def plain(pair, n):
    robot, ctrl = pair.slaves
    rv, cv = pair.vrs
    r_state, c_state = [rv[x] for x in STATE], [cv[x] for x in STATE]
    r_force, c_force = [rv[x] for x in FORCE], [cv[x] for x in FORCE]
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        ctrl.setReal(c_state, robot.getReal(r_state))
        robot.setReal(r_force, ctrl.getReal(c_force))
        robot.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        ctrl.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        t += H
    return time.perf_counter() - t0


def raw(pair, n):
    robot, ctrl = pair.slaves
    rv, cv = pair.vrs
    arrays = lambda vrs, names: ((c_uint * len(names))(*[vrs[x] for x in names]), (c_double * len(names))())
    (r_state, x), (c_state, _) = arrays(rv, STATE), arrays(cv, STATE)
    (c_force, u), (r_force, _) = arrays(cv, FORCE), arrays(rv, FORCE)
    rc, cc = robot.component, ctrl.component
    # The ctypes functions of each FMU's own library (fmpy set their argtypes), without fmpy's
    # status-checking wrapper; the statuses are checked here instead.
    r_get, r_set, r_step = (getattr(robot.dll, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
    c_get, c_set, c_step = (getattr(ctrl.dll, f) for f in ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep"))
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        if (r_get(rc, r_state, 4, x) | c_set(cc, c_state, 4, x) | c_get(cc, c_force, 2, u)
                | r_set(rc, r_force, 2, u) | r_step(rc, t, H, 1) | c_step(cc, t, H, 1)):
            raise RuntimeError(f"a call at t = {t} did not return fmi2OK")
        t += H
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per run")
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    for path in FMUS.values():
        if not os.path.exists(path):
            sys.exit(f"{path} is missing: run `make fmu` first")
    n = int(round(a.seconds / H))
    pair = Pair()
    try:
        for name, master in (("plain FMU2Slave", plain), ("raw ctypes", raw)):
            per_step = []
            for _ in range(a.runs + 1):  # the first run warms up
                pair.start()
                per_step.append(master(pair, n) / n * 1e6)
            per_step = per_step[1:]
            print(f"fmpy {name:<16} median {statistics.median(per_step):8.2f} us/step   "
                  f"worst {max(per_step):8.2f} us/step   ({a.runs} runs of {n} steps)")
    finally:
        pair.close()


if __name__ == "__main__":
    main()
