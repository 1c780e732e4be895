"""The FMI 3.0 FMUs in Ecos (ecospy 0.7.2, which loads FMI 3.0 through fmi4c): the plant and
the controller of fmu/fmi3/ connected in code, and fmu/ClosedLoop.fmu alone, each in the paper
scenario against the native runner (tolerances: interop.py; docs/fmi3.md §4).

Ecos steps its models in Jacobi order, so the pair lags one step like its FMI 2.0 run; the
container is Gauss-Seidel inside (docs/interoperability.md §7) and agrees to CLOCK. Ecos skips
Enumeration variables in FMI 3.0 as in FMI 2.0 ("unsupported type"): `algorithm` keeps its
start value, AFTC, which is the scenario."""

import os

from conftest import ROOT
from interop import H, Stopwatch, check_against_native, lag_tolerance, report
from test_closed_loop_fmu import CLOCK
from test_masters_ecos import run_to_end  # skips this module too where Ecos cannot load

from ecospy import EcosSimulation, EcosSimulationStructure

ROBOT3 = os.path.join(ROOT, "fmu", "fmi3", "ContinuumRobot.fmu")
CONTROLLER3 = os.path.join(ROOT, "fmu", "fmi3", "AftcController.fmu")
CLOSED_LOOP = os.path.join(ROOT, "fmu", "ClosedLoop.fmu")


def test_ecos_runs_the_fmi3_pair_connected_in_code(native_trajectory):
    with Stopwatch() as clock:
        with EcosSimulationStructure() as ss:
            for name, path in (("robot", ROBOT3), ("controller", CONTROLLER3)):
                ss.add_model(name, path)
            for q in ("theta", "phi", "theta_dot", "phi_dot"):
                ss.make_real_connection(f"robot::{q}", f"controller::{q}")
            for u in ("u_F1", "u_F2"):
                ss.make_real_connection(f"controller::{u}", f"robot::{u}")
            with EcosSimulation(step_size=H, structure=ss) as sim:
                run = run_to_end(sim)
    stats = check_against_native("Ecos, FMI 3.0 pair", run, native_trajectory,
                                 lag_tolerance(native_trajectory))
    report("Ecos, FMI 3.0 pair in code", stats, clock.seconds)


def test_ecos_runs_closed_loop_fmu(native_trajectory):
    with Stopwatch() as clock:
        with EcosSimulationStructure() as ss:
            # Named "controller" so that run_to_end reads its e1, bounds and bound_ok.
            ss.add_model("controller", CLOSED_LOOP)
            with EcosSimulation(step_size=H, structure=ss) as sim:
                run = run_to_end(sim)
    stats = check_against_native("Ecos, ClosedLoop.fmu", run, native_trajectory,
                                 lag_tolerance(native_trajectory))
    report("Ecos, ClosedLoop.fmu", stats, clock.seconds)
    assert all(s["max_diff"] <= CLOCK for s in stats.values())
