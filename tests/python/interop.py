"""What every master test checks: the paper scenario (AFTC, 60 s, h = 1 ms) run by a master we
did not write, against the native Rust runner (`crf simulate`, Gauss-Seidel: the control for
q(t_k) drives the plant over [t_k, t_k+1]).

Tolerance. A master that calls the FMUs in Jacobi order (libcosim, Ecos, fmpy's simulate_ssp)
couples them with a one-step lag: the force that drives the plant over [t_k, t_k+1] was computed
from q(t_k-1), and some masters also hand the controller q(t_k-1) when they read e1 at t_k. Each
lag shifts e1 by about one step of the measured motion, h * max|q_dot|. We allow two such shifts
per joint, TOL_i = 2 h max_t |q_dot_i(t)| of the native run (2.4e-4 rad on theta, 4.7e-4 rad on
phi), under 1/100 of the narrowest bound gap (k_c - k_b >= 0.08 rad). The lag itself measures
0.2-0.5 TOL; a master that lost a connection lands 15 to 10^6 TOL away (measured by dropping
each one in the libcosim loop; test_masters_libcosim.py keeps one such check). A Gauss-Seidel
master (our fmpy loop) has no lag and must agree to 1e-12 rad.
"""

import os
import time

import numpy as np

from conftest import ROOT

SSP = os.path.join(ROOT, "fmu", "ClosedLoop.ssp")
H = 1e-3
T_END = 60.0
SAMPLES = int(round(T_END / H)) + 1
JOINTS = {"1": "theta_dot", "2": "phi_dot"}
# What a master records from the controller: the errors, their bounds and the bound flag.
E1 = ["e1_1", "e1_2"]
BOUNDS = ["k_b1", "k_b2", "k_c1", "k_c2"]
REALS = E1 + BOUNDS


def lag_tolerance(native):
    """TOL_i = 2 h max|q_dot_i| of the native run (module docstring)."""
    return {j: 2 * H * float(np.max(np.abs(native[rate]))) for j, rate in JOINTS.items()}


def rmse(x):
    return float(np.sqrt(np.mean(np.square(x))))


def check_against_native(master, run, native, tolerance, first=0):
    """`run` maps e1_*, k_b*, k_c* (and optionally bound_ok) to arrays sampled at the native
    runner's t_first, t_first+1, ...; asserts e1 strictly inside (k_b, k_c) at every sample and
    |e1 - e1_native| <= tolerance[j]; returns the measured differences for the report."""
    n = len(run["e1_1"])
    assert first + n <= SAMPLES and n >= SAMPLES - 2, f"{master}: {n} samples from index {first}"
    stats = {}
    for j in JOINTS:
        e1 = np.asarray(run["e1_" + j])
        k_b, k_c = np.asarray(run["k_b" + j]), np.asarray(run["k_c" + j])
        inside = (k_b < e1) & (e1 < k_c)
        assert inside.all(), f"{master}: e1_{j} leaves the bounds at sample {np.argmin(inside)}"
        ref = native["e1_" + j][first:first + n]
        diff = np.abs(e1 - ref)
        tol = tolerance[j] if isinstance(tolerance, dict) else tolerance
        worst = int(np.argmax(diff))
        assert diff[worst] <= tol, (
            f"{master}: |e1_{j} - native| = {diff[worst]:.3g} rad at t = "
            f"{native['time'][first + worst]:.3f} s exceeds {tol:.3g}")
        stats["e1_" + j] = {"max_diff": float(diff[worst]), "tol": tol, "rmse": rmse(e1),
                            "rmse_native": rmse(ref)}
    if "bound_ok" in run:
        assert np.all(np.asarray(run["bound_ok"]) == 1), f"{master}: bound_ok was false"
    return stats


def report(master, stats, seconds):
    """One line per master for the interoperability matrix of docs/interoperability.md §2 (pytest -rP shows it)."""
    cells = ", ".join(
        f"{k}: max|diff| {v['max_diff']:.2e} (tol {v['tol']:.2e}), RMSE {v['rmse']:.6f} "
        f"(native {v['rmse_native']:.6f})" for k, v in stats.items())
    took = "" if seconds is None else f"; {seconds:.1f} s"
    print(f"[interop] {master}: {cells}{took}")


class Stopwatch:
    def __enter__(self):
        self.start = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self.start


def ssp_parameters():
    """The SSD's parameter bindings as {component: {variable: value}}, values typed."""
    from fmpy.ssp.ssd import read_ssd

    typed = {"Real": float, "Integer": int, "Boolean": lambda s: s == "true"}
    out = {}
    for c in read_ssd(SSP).system.elements:
        values = out.setdefault(c.name, {})
        for binding in c.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    values[p.name] = typed[p.type](p.value)
    return out
