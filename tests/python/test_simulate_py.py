"""crf.simulate, crf.Plant and crf.Controller of the installed package (`make py-crf`): the
arrays are `crf simulate --out`'s CSV bit for bit, a Python loop over Plant and Controller in
crf.sim::run's order reproduces them bit for bit, and bad input raises with the library's
message."""

import subprocess
import tomllib

import numpy as np
import pytest

import crf

from campaign_support import CRF

PAPER = subprocess.run([str(CRF), "scenario"], check=True, capture_output=True,
                       text=True).stdout


def cli_csv(tmp_path, *args):
    """{column: float64 array} of `crf simulate ARGS --out`, each field read with float()."""
    out = tmp_path / "run.csv"
    subprocess.run([str(CRF), "simulate", *args, "--out", str(out)], check=True,
                   capture_output=True, timeout=120)
    header, *lines = out.read_text().splitlines()
    values = np.array([[float(x) for x in line.split(",")] for line in lines])
    return {name: values[:, i] for i, name in enumerate(header.split(","))}


def assert_bits_equal(got, want):
    assert list(got) == list(want)
    for name in want:
        a, b = np.ascontiguousarray(got[name]), want[name]
        assert a.dtype == np.float64 and a.shape == b.shape, name
        differ = np.count_nonzero(a.view(np.uint64) != b.view(np.uint64))
        assert differ == 0, f"{name}: {differ} of {len(b)} samples differ from the CSV"


@pytest.mark.parametrize("controller", ["aftc", "pid", "afftc"])
def test_a_short_run_is_the_csv_bit_for_bit(tmp_path, controller):
    got = crf.simulate(controller=controller, t_end=2.5)
    assert len(got["time"]) == 2501
    assert_bits_equal(got, cli_csv(tmp_path, "--controller", controller, "--t-end", "2.5"))


def test_the_60_s_paper_scenario_is_the_csv_bit_for_bit(tmp_path):
    got = crf.simulate()
    assert got["time"][-1] == pytest.approx(60.0) and len(got["time"]) == 60001
    assert_bits_equal(got, cli_csv(tmp_path))
    # The paper text, given or not, is the same run.
    assert_bits_equal(crf.simulate(PAPER, t_end=1.0), crf.simulate(t_end=1.0))


def test_a_campaign_scenario_with_overrides_is_the_cli_run(tmp_path):
    """A drawn fault scenario as text, as it is and with the controller and end time replaced
    (the text is then written anew from its parsed tables)."""
    text = crf.scenario(11, 4, "afftc", 3.0)
    path = tmp_path / "s.toml"
    path.write_text(text)
    assert_bits_equal(crf.simulate(text), cli_csv(tmp_path, "--scenario", str(path)))
    assert_bits_equal(crf.simulate(text, controller="pid", t_end=1.25),
                      cli_csv(tmp_path, "--scenario", str(path), "--controller", "pid",
                              "--t-end", "1.25"))


def test_columns_are_the_csv_header(tmp_path):
    assert list(crf.columns()) == list(cli_csv(tmp_path, "--t-end", "0.01"))
    assert list(crf.simulate(t_end=0.01)) == list(crf.columns())


def test_as_frame_is_a_dataframe_or_says_pandas_is_missing():
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            crf.simulate(t_end=0.01, as_frame=True)
        return
    frame = crf.simulate(t_end=0.01, as_frame=True)
    assert list(frame.columns) == list(crf.columns())
    assert np.array_equal(frame["e1_1"].to_numpy(), crf.simulate(t_end=0.01)["e1_1"])


def own_loop(text, controller=None, use_step=False):
    """Plant and Controller in crf.sim::run's order: sample at t_k, step the plant over T with
    the force held, advance the controller; t accumulates as t + T."""
    rows = {"time": [], "theta": [], "phi": [], "e1_1": [], "e1_2": [], "u_F1": [], "u_F2": [],
            "mu1": [], "delta_hat1": []}
    with crf.Plant(text) as plant, crf.Controller(text, controller) as c:
        T, n = c.sample_period, round(c.t_end / c.sample_period)
        t = 0.0
        for k in range(n + 1):
            assert plant.t == t
            q, q_dot = plant.q, plant.q_dot
            if use_step and k < n:
                u, d = c.step(t, q, q_dot, T)
            else:
                u, d = c.sample(t, q, q_dot)
            for name, v in (("time", t), ("theta", q[0]), ("phi", q[1]), ("e1_1", d["e1"][0]),
                            ("e1_2", d["e1"][1]), ("u_F1", u[0]), ("u_F2", u[1]),
                            ("mu1", d["mu"][0]), ("delta_hat1", d["delta_hat"][0])):
                rows[name].append(v)
            if k < n:
                plant.step(t, T, u)
                if not use_step:
                    c.advance(T)
                t += T
    return {k: np.array(v) for k, v in rows.items()}


@pytest.mark.parametrize("controller,use_step", [("aftc", False), ("pid", False),
                                                 ("afftc", False), ("aftc", True)])
def test_a_python_loop_over_plant_and_controller_is_simulate_bit_for_bit(controller, use_step):
    text = PAPER.replace("t_end = 60.0", "t_end = 3.0")
    mine = own_loop(text, controller, use_step)
    ref = crf.simulate(text, controller=controller)
    assert_bits_equal(mine, {k: ref[k] for k in mine})


def test_a_loop_over_a_campaign_fault_scenario_is_simulate_bit_for_bit():
    """The way the Gymnasium env builds them: from `crf.scenario`'s text, the scenario's own
    controller."""
    text = crf.scenario(5, 9, "pid", 2.0)
    with crf.Controller(text) as c:
        assert c.algorithm == "pid"
        s = tomllib.loads(text)
        assert (c.t_end, c.sample_period) == (s["t_end"], s["sample_period"])
    mine = own_loop(text)
    ref = crf.simulate(text)
    assert_bits_equal(mine, {k: ref[k] for k in mine})


def test_reset_starts_over_and_the_getters_copy():
    with crf.Plant() as p, crf.Controller(controller="pid") as c:
        first = None
        for _ in range(2):
            p.reset()
            c.reset()
            u, _ = c.sample(0.0, p.q, p.q_dot)
            p.step(0.0, 0.001, u)
            c.advance(0.001)
            u, d = c.sample(p.t, p.q, p.q_dot)
            now = (p.t, p.q.tobytes(), u.tobytes(), d["e1"].tobytes())
            assert first is None or now == first
            first = now
        assert c.counters["samples"] == 1
        q = p.q
        q[0] = 99.0
        assert p.q[0] != 99.0
        assert set(p.outputs()) == {"u", "d", "xi", "friction", "q_ddot", "rho", "bias"}
        assert isinstance(d["bound_ok"], bool) and d["bound_ok"]
        assert d["t"] == p.t


def test_errors_raise_with_the_librarys_message():
    with pytest.raises(crf.CrfError, match="CRF_ERR_INVALID_PARAMETER: .*mass_factor"):
        crf.Plant("[plant]\nmass_factor = -1.0\n")
    with pytest.raises(crf.CrfError, match="CRF_ERR_INVALID_PARAMETER: .*unknown field"):
        crf.Controller("[controller]\ngain = 1.0\n")
    with pytest.raises(crf.CrfError, match="CRF_ERR_INVALID_PARAMETER: .*t_end"):
        crf.simulate("t_end = -1.0\n")
    with pytest.raises(ValueError, match="controller 'lqr'"):
        crf.Controller(controller="lqr")
    with crf.Controller() as c:
        with pytest.raises(crf.CrfError, match="CRF_ERR_NOT_SAMPLED"):
            c.advance(0.001)
        with pytest.raises(crf.CrfError, match="CRF_ERR_NON_FINITE"):
            c.sample(0.0, [float("nan"), 0.0], [0.0, 0.0])
        with pytest.raises(ValueError, match="q needs 2 values"):
            c.sample(0.0, [0.0], [0.0, 0.0])
    with crf.Plant() as p:
        with pytest.raises(crf.CrfError, match="CRF_ERR_INVALID_ARGUMENT: .*h"):
            p.step(0.0, -0.001, [0.0, 0.0])
    assert c.closed and p.closed
    with pytest.raises(ValueError, match="Controller is closed"):
        c.sample(0.0, [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="Plant is closed"):
        p.q
    p.close()  # twice is fine
