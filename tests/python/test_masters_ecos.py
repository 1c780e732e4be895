"""Ecos through ecospy 0.7.2 as the master: once from fmu/ClosedLoop.ssp with its parameter set,
once with the two FMUs connected in code, each FMU then running in its own `proxyfmu` process.
`make sysdeps` installs the Debian package libtbb12 that its library needs and sets the run bit
on the wheel's `ecos` and `proxyfmu` programs (pip drops it)."""

import os

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import CONTROLLER, ROBOT
from interop import (H, REALS, SSP, T_END, Stopwatch, check_against_native, lag_tolerance,
                     report, ssp_parameters)

try:
    import ecospy
    from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure
except OSError as e:  # libecosc.so could not be loaded
    pytest.skip(f"Ecos cannot load ({e}): it needs the Debian package libtbb12, which "
                "`make sysdeps` installs when run as root", allow_module_level=True)

BINARIES = os.path.join(os.path.dirname(ecospy.__file__), "binaries")
EcosLib.set_log_level("err")  # the Enumeration parameters are not seen; their start (AFTC) holds


def run_to_end(sim, parameter_set=None):
    """Initialises, then steps to 60 s; records the controller's e1, bounds and bound_ok at
    t_0 (after initialisation) and after every step."""
    assert sim.init(parameter_set=parameter_set), EcosLib.get_last_error()
    names = ["controller::" + n for n in REALS]
    n = int(round(T_END / H))
    rows = np.empty((n + 1, len(REALS)))
    ok = np.empty(n + 1)
    for k in range(n + 1):
        if k:
            sim.step()
        rows[k] = [sim.get_real(x) for x in names]
        ok[k] = sim.get_bool("controller::bound_ok")
    assert abs(sim.get_time() - T_END) < 1e-9
    sim.terminate()
    return {**{name: rows[:, i] for i, name in enumerate(REALS)}, "bound_ok": ok}


def test_ecos_from_the_ssp_file_with_its_parameter_set(fmus, native_trajectory):
    with Stopwatch() as clock:
        with EcosSimulation(step_size=H, ssp_path=SSP) as sim:
            run = run_to_end(sim, parameter_set="paper")
    stats = check_against_native("Ecos from ClosedLoop.ssp", run, native_trajectory,
                                 lag_tolerance(native_trajectory))
    report("Ecos from ClosedLoop.ssp", stats, clock.seconds)


def test_ecos_with_the_fmus_connected_in_code_each_in_a_proxyfmu_process(
        fmus, native_trajectory, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # each proxyfmu process writes logs/<instance>.txt here
    for program in ("ecos", "proxyfmu"):
        assert os.access(os.path.join(BINARIES, program), os.X_OK), (
            f"{program} in the ecospy wheel is not executable: run `make sysdeps`")
    # Ecos sees no FMI 2 Enumeration variables: their start values (AFTC) hold.
    enumerations = {v.name for path in (ROBOT, CONTROLLER)
                    for v in read_model_description(path).modelVariables
                    if v.type == "Enumeration"}
    params = ssp_parameters()
    with Stopwatch() as clock:
        with EcosSimulationStructure() as ss:
            for name, path in (("robot", ROBOT), ("controller", CONTROLLER)):
                ss.add_model(name, f"proxyfmu://localhost?file={path}")
            for q in ("theta", "phi", "theta_dot", "phi_dot"):
                ss.make_real_connection(f"robot::{q}", f"controller::{q}")
            for u in ("u_F1", "u_F2"):
                ss.make_real_connection(f"controller::{u}", f"robot::{u}")
            ss.add_parameter_set("paper", {
                f"{component}::{name}": value
                for component, values in params.items() for name, value in values.items()
                if name not in enumerations})
            with EcosSimulation(step_size=H, structure=ss) as sim:
                run = run_to_end(sim, parameter_set="paper")
    for name in ("robot", "controller"):  # the FMUs really ran in their own processes
        assert "freeInstance" in (tmp_path / "logs" / f"{name}.txt").read_text()
    stats = check_against_native("Ecos in code, proxyfmu", run, native_trajectory,
                                 lag_tolerance(native_trajectory))
    report("Ecos in code, proxyfmu", stats, clock.seconds)
