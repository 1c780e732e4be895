"""ClosedLoop.fmu (`make fmu`, scripts/closed_loop_fmu.py): the FMI 3.0 plant and controller in one
FMI 3.0 container FMU made by fmpy's container_fmu, run by fmpy's simulate_fmu against the native
runner (docs/interoperability.md §7).

Tolerances. A lag: a container that updated its connections in the SSD's order (forces first)
would drive the plant over [t_k, t_k+1] with the force of q(t_k-1); interop.lag_tolerance allows
two such lags per joint, TOL_i = 2 h max|q_dot_i|. Ours orders them by the declared output
dependencies (measurements first), which is the native runner's Gauss-Seidel order, so the only
difference left is the clock: the container steps from t_k = k h, the native runner sums
t += h, 5e-11 s apart at 60 s. That moved e1 by at most 2.3e-11 rad (PID; 5.1e-14 AFTC); we
allow CLOCK = 1e-9 rad, 1/50000 of the force lag the SSD's order produces (4.9e-5 rad), so the
test tells the two orders apart.

AFFTC cannot be compared sample by sample across clocks: from t = 0.244 s its loop amplifies the
clock's 1e-13 rad difference by 1e8 within 30 ms (the hand-written FMU3Slave loop of
test_fmi3.py shows the same 4.9e-3 rad with the clock k h, and 0 with t += h). Its run is
compared by what the paper reports instead: RMSE, samples outside the bounds, first exit."""

import json
import os
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from conftest import CRF, ROOT, enumeration_items
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.ssd import read_ssd
from fmpy.validation import validate_fmu
from interop import H, SAMPLES, T_END, Stopwatch, check_against_native, lag_tolerance, report

sys.path.insert(0, os.path.join(ROOT, "scripts"))
import closed_loop_fmu  # noqa: E402

CLOSED_LOOP = os.path.join(ROOT, "fmu", "ClosedLoop.fmu")
SSP = os.path.join(ROOT, "fmu", "ClosedLoop.ssp")
FMI3 = os.path.join(ROOT, "fmu", "fmi3")
CLOCK = 1e-9  # rad (module docstring)
# Two of the main gains, one per joint, and the scenario file that sets them natively.
GAINS = {"K2_1": 20.0, "K1_2": 2.5}
GAINS_TOML = "[controller.aftc]\nk1 = [5.0, 2.5]\nk2 = [20.0, 10.0]\n"


@pytest.fixture(scope="module")
def closed_loop():
    for path in (CLOSED_LOOP, SSP, CRF):
        if not os.path.exists(path):
            pytest.fail(f"{path} is missing: run `make fmu` first")
    return CLOSED_LOOP


@pytest.fixture(scope="module")
def native(tmp_path_factory):
    """Every signal of `crf simulate --out` for (algorithm, scenario TOML or None), cached."""
    cache = {}

    def run(algorithm, scenario=None):
        if (algorithm, scenario) not in cache:
            d = tmp_path_factory.mktemp("native")
            args = [CRF, "simulate", "--controller", algorithm, "--out", str(d / "run.csv")]
            if scenario is not None:
                (d / "scenario.toml").write_text(scenario)
                args += ["--scenario", str(d / "scenario.toml")]
            subprocess.run(args, check=True, capture_output=True)
            with open(d / "run.csv") as f:
                names = f.readline().strip().split(",")
            data = np.loadtxt(d / "run.csv", delimiter=",", skiprows=1)  # 3x genfromtxt's speed
            cache[algorithm, scenario] = {n: data[:, i] for i, n in enumerate(names)}
        return cache[algorithm, scenario]

    return run


def simulate(path, **start_values):
    """The paper scenario (60 s, h = 1 ms) in fmpy's simulate_fmu, and its wall time."""
    with Stopwatch() as clock:
        r = simulate_fmu(path, stop_time=T_END, output_interval=H, start_values=start_values)
    assert len(r) == SAMPLES and r["time"][-1] == T_END
    return {n: r[n] for n in r.dtype.names}, clock.seconds


def max_diff(run, ref):
    return {j: float(np.max(np.abs(run["e1_" + j] - ref["e1_" + j]))) for j in "12"}


def test_fmpy_validates_closed_loop_fmu(closed_loop):
    assert validate_fmu(closed_loop) == []


def test_the_container_carries_the_ssp_connections_measurements_first(closed_loop):
    with zipfile.ZipFile(closed_loop) as z:
        config = json.loads(z.read("resources/container.json"))
    names = [c["name"] for c in config["components"]]
    vrs = {}  # (component, value reference) -> variable name, from the components' own XML
    for i, c in enumerate(config["components"]):
        md = read_model_description(os.path.join(FMI3, c["path"] + ".fmu"))
        vrs.update({(i, v.valueReference): v.name for v in md.modelVariables})
    wired = [(names[c["srcComponent"]], vrs[c["srcComponent"], c["srcValueReferences"][0]],
              names[c["dstComponent"]], vrs[c["dstComponent"], c["dstValueReferences"][0]])
             for c in config["connections"]]
    ssd = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
           for c in read_ssd(SSP).system.connections]
    assert sorted(wired) == sorted(ssd) and len(wired) == 6
    # Gauss-Seidel: every measurement reaches the controller before its force is read.
    first_force = min(i for i, w in enumerate(wired) if w[0] == "controller")
    assert all(w[0] == "robot" for w in wired[:first_force]) and first_force == 4


def test_closed_loop_fmu_runs_the_paper_scenario_like_the_native_runner(closed_loop, native):
    ref = native("aftc")
    run, seconds = simulate(closed_loop)
    stats = check_against_native("ClosedLoop.fmu (simulate_fmu)", run, ref, lag_tolerance(ref))
    report("ClosedLoop.fmu (fmpy simulate_fmu)", stats, seconds)
    assert all(d <= CLOCK for d in max_diff(run, ref).values()), max_diff(run, ref)
    for name in ("theta", "phi", "theta_d", "phi_d", "u_F1", "u_F2"):
        assert np.allclose(run[name], ref[name], rtol=0, atol=1e-8), name


def summary(run):
    """What the paper's Table 2 and our results table report, per joint."""
    outside = run["bound_ok"] == 0
    return {"rmse": [float(np.sqrt(np.mean(np.square(run["e1_" + j])))) for j in "12"],
            "outside": int(outside.sum()), "first_exit": int(np.argmax(outside))}


@pytest.mark.parametrize("algorithm", ["pid", "afftc"])
def test_the_algorithm_parameter_reaches_the_controller(closed_loop, native, algorithm):
    ref, aftc = native(algorithm), native("aftc")
    run, seconds = simulate(closed_loop,
                            algorithm=enumeration_items(closed_loop, "Algorithm")[algorithm])
    diff, got, want = max_diff(run, ref), summary(run), summary(ref)
    print(f"[interop] ClosedLoop.fmu {algorithm}: max|diff| e1_1 {diff['1']:.2e}, "
          f"e1_2 {diff['2']:.2e}; {got} (native {want}); {seconds:.1f} s")
    # Both baselines leave the funnel in the paper scenario (docs/results.md), AFTC does not.
    assert want["outside"] > 0 and summary(aftc)["outside"] == 0
    assert got["first_exit"] == want["first_exit"]
    assert abs(got["outside"] - want["outside"]) <= 1e-3 * want["outside"]
    assert np.allclose(got["rmse"], want["rmse"], rtol=1e-3, atol=0)
    if algorithm != "afftc":  # (module docstring)
        assert all(d <= CLOCK for d in diff.values()), diff


def test_the_main_gains_reach_the_controller(closed_loop, native):
    ref, default = native("aftc", GAINS_TOML), native("aftc")
    run, _ = simulate(closed_loop, **GAINS)
    diff = max_diff(run, ref)
    assert all(d <= CLOCK for d in diff.values()), diff
    assert all(d > 100 * CLOCK for d in max_diff(ref, default).values())  # the gains matter


@pytest.mark.parametrize("name, value, why", [
    ("K1_1", float("nan"), "not a finite number"), ("algorithm", 7, "not an item of Algorithm")])
def test_a_bad_parameter_is_an_error_with_the_controllers_reason(closed_loop, capfd, name, value,
                                                                 why):
    with pytest.raises(Exception, match="failed with status 3"):
        simulate_fmu(closed_loop, stop_time=0.01, output_interval=H, start_values={name: value})
    out = capfd.readouterr().out  # fmpy's logger prints what the controller logged
    assert f"({name})" in out and why in out, out

def build_variant(path, components, wires):
    closed_loop_fmu.build(closed_loop_fmu.configuration(components, wires), path)
    return str(path)


def test_the_ssp_order_lags_by_one_step_and_a_lost_connection_fails(closed_loop, native,
                                                                     tmp_path):
    ref = native("aftc")
    tol = lag_tolerance(ref)
    components, wires = closed_loop_fmu.read_system(SSP, FMI3)
    # The SSD's order, forces first: a one-step lag, inside TOL but far outside CLOCK.
    run, _ = simulate(build_variant(tmp_path / "ssd_order.fmu", components, wires))
    stats = check_against_native("ClosedLoop.fmu in the SSD's order", run, ref, tol)
    report("ClosedLoop.fmu, SSD order (force lag)", stats, None)
    assert all(s["max_diff"] > 1000 * CLOCK for s in stats.values())
    # Without phi_dot (the least visible of the six, 4 TOL on theta when dropped) it must fail.
    lost = [w for w in closed_loop_fmu.gauss_seidel(wires) if w.input.name != "phi_dot"]
    run, _ = simulate(build_variant(tmp_path / "lost.fmu", components, lost))
    with pytest.raises(AssertionError):
        check_against_native("ClosedLoop.fmu without phi_dot", run, ref, tol)
