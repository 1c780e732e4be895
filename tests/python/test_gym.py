"""crf.gym (python/crf/gym.py, docs/gym.md): registration, Gymnasium's env checker, seeded
episodes from the campaign's draw, the fault-class filter, the reward formula, the runner's
step schedule, and AFTC as a policy against `crf simulate` bit for bit. Short episodes: quick."""

import csv
import os
import re
import subprocess
import sys
import tomllib

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import crf
import crf.gym
from conftest import CRF

NAME_CLASS = re.compile(r'^name = "campaign seed \d+ scenario \d+ \((\w+)\)"$', re.MULTILINE)


def drawn_class(seed, index, duration):
    """The class the campaign's draw names in the scenario's title (Rust's FaultClass::name),
    not the fault fields crf.gym reads."""
    return NAME_CLASS.search(crf.scenario(seed, index, "aftc", duration)).group(1)


def make(**kwargs):
    kwargs.setdefault("episode_length", 0.5)
    return gymnasium.make(crf.gym.ENV_ID, **kwargs)


def test_make_and_check_env():
    env = make()
    assert isinstance(env.unwrapped, crf.gym.ContinuumRobotEnv)
    assert env.observation_space.shape == (12,) and env.observation_space.dtype == np.float64
    assert env.action_space.shape == (2,)
    # The campaign keeps the paper's actuator limits.
    limit = tomllib.loads(crf.scenario(0, 0))["plant"]["actuator_limit"]
    np.testing.assert_array_equal(env.action_space.high, limit)
    np.testing.assert_array_equal(env.action_space.low, -np.asarray(limit))
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    # Advice only, and true of this space: u_F is in N, q and q_dot are unbounded. Any other
    # warning of the checker (determinism, dtypes, the reset's seeding) fails here.
    advice = ("symmetric and normalized space", "minimum value is -infinity",
              "maximum value is infinity")
    others = [str(w.message) for w in caught if not any(a in str(w.message) for a in advice)]
    assert not others, others


def test_seeded_episodes_follow_the_campaign():
    env = make()
    obs, info = env.reset(seed=11)
    assert (info["campaign_seed"], info["index"]) == (11, 0)
    text = crf.scenario(11, 0, "aftc", 0.5)
    assert info["scenario"] == text  # the default sample period is the campaign's
    seen = [info["index"]]
    for _ in range(3):
        seen.append(env.reset()[1]["index"])
    assert seen == [0, 1, 2, 3]
    again, info2 = env.reset(seed=11)
    np.testing.assert_array_equal(again, obs)
    assert info2["scenario"] == text
    assert env.reset(seed=12)[1]["scenario"] != text
    assert env.reset(seed=12, options={"index": 5})[1]["index"] == 5


@pytest.mark.parametrize("cls", crf.gym.FAULT_CLASSES)
def test_fault_classes_redraw_by_index(cls):
    env = make(fault_classes=[cls])
    want = [i for i in range(60) if drawn_class(3, i, 0.5) == cls][:4]
    got = [env.reset(seed=3)[1]]
    got += [env.reset()[1] for _ in range(len(want) - 1)]
    assert [g["index"] for g in got] == want
    assert {g["fault_class"] for g in got} == {cls}
    assert {crf.gym.fault_class(g["scenario"]) for g in got} == {cls}


def test_fault_class_of_text_and_dict():
    for i in range(40):
        text = crf.scenario(9, i, "aftc", 5.0)
        assert crf.gym.fault_class(text) == crf.gym.fault_class(tomllib.loads(text)) \
            == drawn_class(9, i, 5.0)
    with pytest.raises(ValueError, match="plant.faults"):
        crf.gym.fault_class('name = "x"\n')


def test_bad_options():
    for kwargs in ({"fault_classes": ["abrupt"]}, {"fault_classes": []},
                   {"sample_period": 0.0}, {"episode_length": float("nan")},
                   {"bound_penalty": -1.0}, {"render_mode": "human"}):
        with pytest.raises(ValueError):
            crf.gym.ContinuumRobotEnv(**kwargs)
    env = crf.gym.ContinuumRobotEnv(episode_length=0.5)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))


def test_reward_and_step_schedule():
    """The reward recomputed from the observation alone; 0.5 s at 3 ms is 166 steps and a
    2 ms remainder, truncated at its end; a step after that is refused."""
    penalty = 7.5
    env = make(sample_period=3e-3, bound_penalty=penalty)
    env.action_space.seed(1)
    obs, info = env.reset(seed=5)
    steps, truncated, outside = 0, False, 0
    t = 0.0
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
        assert not terminated
        q, q_d, k_b, k_c = obs[0:2], obs[4:6], obs[8:10], obs[10:12]
        e1 = q - q_d
        np.testing.assert_array_equal(e1, info["e1"])
        mu = np.where(e1 > 0, e1 / k_c, e1 / k_b)
        inside = bool(np.all((k_b < e1) & (e1 < k_c)))
        assert inside == info["bound_ok"]
        outside += not inside
        assert reward == -(mu[0] ** 2 + mu[1] ** 2) - (0.0 if inside else penalty)
        t += info["h"]
        assert info["t"] == t
    assert steps == 167 and info["h"] == pytest.approx(2e-3)
    assert info["t"] == pytest.approx(0.5, abs=1e-12)
    # A random force at up to 50 N leaves the bounds; the penalty is then in the reward.
    assert outside > 0
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(2))


def test_reset_reuses_the_reference_controller():
    """The controller part is the same in every campaign scenario: one handle, reset."""
    env = make().unwrapped
    env.reset(seed=1)
    first = env._reference
    env.reset()
    env.reset(seed=2)
    assert env._reference is first


def native_e1(scenario_text, tmp_path):
    if not os.path.exists(CRF):
        pytest.fail(f"{CRF} is missing: run `make build` first (make py-test does)")
    path = tmp_path / "scenario.toml"
    path.write_text(scenario_text)
    out = tmp_path / "run.csv"
    subprocess.run([CRF, "simulate", "--scenario", str(path), "--out", str(out)], check=True,
                   capture_output=True)
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    e1 = np.array([[float(r["e1_1"]), float(r["e1_2"])] for r in rows])
    return t, e1


@pytest.mark.parametrize("sample_period, episode_length, cls", [
    (1e-3, 2.0, "persistent"),
    (1e-3, 2.0, "stuck"),
    (3e-3, 2.0, "recovering"),  # 666 full periods and a 2 ms remainder
])
def test_aftc_policy_is_the_native_run(sample_period, episode_length, cls, tmp_path):
    """AFTC through the environment (examples/python/gym_aftc.py) and `crf simulate --out`, and
    `crf.simulate`, of the episode's scenario: the same e1 at every sample, bit for bit, and
    the same summary."""
    from gym_aftc import run, same_e1, summary

    ep = run(seed=42, episode_length=episode_length, sample_period=sample_period,
             fault_classes=[cls])
    assert ep["fault_class"] == cls
    t, e1 = native_e1(ep["scenario"], tmp_path)
    assert ep["e1"].shape == e1.shape
    np.testing.assert_array_equal(ep["t"], t)
    assert np.array_equal(ep["e1"].view(np.uint64), e1.view(np.uint64))
    assert same_e1(ep)  # crf.simulate, in this process
    native = crf.run_scenario(ep["scenario"])["results"]
    for key, value in summary(ep).items():
        assert native[key] == value, key


def test_random_example_reports_exits():
    """The script's count of samples outside the bounds is the one of the same seeded episode
    in this process, and a random policy does leave the bounds."""
    import gym_random

    env = make(episode_length=1.0)
    env.action_space.seed(7)
    t, _, outside, _, _ = gym_random.episode(env, seed=7)
    left = int(outside.any(axis=1).sum())
    assert left > 0
    out = subprocess.run([sys.executable, gym_random.__file__, "--seed", "7", "--episodes", "1",
                          "--episode-length", "1"], capture_output=True, text=True,
                         check=True).stdout
    assert f"total: {left} of {len(t)} samples outside the bounds" in out
    assert "first exit at t =" in out
