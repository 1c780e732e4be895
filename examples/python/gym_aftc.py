"""AFTC as the policy of crf.gym's ContinuumRobot-v0: the paper's controller drives the faulty
robot through the Gymnasium interface, and its tracking error e1 is the native runner's.

The policy is a `crf.Controller` of the episode's own scenario: at each step it samples at the
observation's time t_k (info["t"]) with the observed q, q_dot, the environment holds that u_F
over the step, and the policy commits the sample with the step's length (info["h"]). That is
the order of the native closed loop (src/sim/runner.rs), so e1 at every sample equals
`crf.simulate` (the trajectory of `crf simulate --out`) of the same scenario text bit for bit,
and so do the summary's RMSE, max mu and samples outside the bounds built from it
(`crf.run_scenario`, what `crf simulate` prints).

    from gym_aftc import run
    ep = run(seed=42, episode_length=10.0)
    ep["t"], ep["e1"], ep["mu"], ep["bound_ok"], ep["scenario"], ep["return"]

Run as a script it prints the episode's summary beside the native one, and whether e1 is the
native trajectory's at every sample; it exits 1 if anything differs.
"""

import argparse
import math
import sys

import gymnasium
import numpy as np

import crf
import crf.gym


def run(seed=42, index=None, episode_length=10.0, sample_period=1e-3, fault_classes=None,
        controller="aftc"):
    """One episode of campaign `seed` under `controller` as the policy; the samples at t_0 (the
    reset) to t_end, one row each."""
    kwargs = dict(episode_length=episode_length, sample_period=sample_period)
    if fault_classes is not None:
        kwargs["fault_classes"] = fault_classes
    env = gymnasium.make(crf.gym.ENV_ID, **kwargs)
    obs, info = env.reset(seed=seed, options=None if index is None else {"index": index})
    scenario = info["scenario"]
    policy = crf.Controller(scenario=scenario, controller=controller)
    t, e1, mu, ok = [info["t"]], [info["e1"]], [info["mu"]], [info["bound_ok"]]
    total = 0.0
    q, q_dot = obs[0:2], obs[2:4]
    truncated = False
    while not truncated:
        u, _ = policy.sample(info["t"], q, q_dot)
        obs, reward, terminated, truncated, info = env.step(u)
        policy.advance(info["h"])
        assert not terminated  # the environment only truncates
        total += reward
        q, q_dot = obs[0:2], obs[2:4]
        t.append(info["t"])
        e1.append(info["e1"])
        mu.append(info["mu"])
        ok.append(info["bound_ok"])
    env.close()
    return {
        "t": np.array(t), "e1": np.array(e1), "mu": np.array(mu), "bound_ok": np.array(ok),
        "return": total, "scenario": scenario, "index": info["index"],
        "fault_class": info["fault_class"],
    }


def summary(ep):
    """The native summary's e1 figures (src/sim/summary.rs), summed in its order."""
    n = len(ep["t"])
    sq = [0.0, 0.0]
    max_mu = [0.0, 0.0]
    for e, m in zip(ep["e1"].tolist(), ep["mu"].tolist()):
        for i in range(2):
            sq[i] += e[i] * e[i]
            max_mu[i] = max(max_mu[i], m[i])
    outside = np.flatnonzero(~ep["bound_ok"])
    out = {
        "samples": n,
        "rmse_theta": math.sqrt(sq[0] / n),
        "rmse_phi": math.sqrt(sq[1] / n),
        "max_mu": max_mu,
        "samples_outside_bounds": len(outside),
    }
    if len(outside):
        out["first_exit_time"] = float(ep["t"][outside[0]])
    return out


def same_e1(ep):
    """Whether the episode's e1 is `crf.simulate`'s of its scenario, bit for bit."""
    native = crf.simulate(ep["scenario"])
    e1 = np.column_stack([native["e1_1"], native["e1_2"]])
    return (e1.shape == ep["e1"].shape and np.array_equal(native["time"], ep["t"])
            and np.array_equal(e1.view(np.uint64), ep["e1"].view(np.uint64)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=42)
    ap.add_argument("--index", type=int, default=None)
    ap.add_argument("--episode-length", type=float, default=10.0)
    ap.add_argument("--sample-period", type=float, default=1e-3)
    ap.add_argument("--fault-class", action="append", choices=crf.gym.FAULT_CLASSES)
    args = ap.parse_args()
    ep = run(args.seed, args.index, args.episode_length, args.sample_period, args.fault_class)
    gym = summary(ep)
    native = crf.run_scenario(ep["scenario"])["results"]
    print(f"campaign seed {args.seed} scenario {ep['index']} ({ep['fault_class']}), "
          f"{args.episode_length} s, return {ep['return']:.6g}")
    same = True
    for key, value in gym.items():
        ok = native.get(key) == value
        same &= ok
        print(f"  {key:24} gym {value!r:48} native {native.get(key)!r}"
              f"{'' if ok else '  DIFFERENT'}")
    trajectory = same_e1(ep)
    print(f"  e1 at all {len(ep['t'])} samples: "
          f"{'the same as crf.simulate' if trajectory else 'DIFFERENT from crf.simulate'}")
    same &= trajectory
    print("bit for bit: yes" if same else "bit for bit: NO")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
