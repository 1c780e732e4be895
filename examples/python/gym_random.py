"""A random policy in crf.gym's ContinuumRobot-v0: uniform u_F within the actuator limits at
every sample, and where the tracking error e1 leaves the performance bounds (k_b, k_c).

    python examples/python/gym_random.py --seed 7 --episodes 2 --episode-length 5

prints, per episode, the scenario, the return, how many samples lie on or outside the bounds,
the first exit and each stretch of time spent outside (joint by joint), then a total line.
"""

import argparse

import gymnasium
import numpy as np

import crf.gym


def stretches(t, outside):
    """[(first, last)] sample times of each run of consecutive True in `outside`."""
    out, start = [], None
    for k, o in enumerate(outside):
        if o and start is None:
            start = k
        if not o and start is not None:
            out.append((t[start], t[k - 1]))
            start = None
    if start is not None:
        out.append((t[start], t[-1]))
    return out


def episode(env, seed=None):
    """One random-policy episode: times, e1, the per-joint outside flags, return, info."""
    obs, info = env.reset(seed=seed)
    first = info
    t, e1, outside = [info["t"]], [info["e1"]], [info["mu"] >= 1.0]
    total, truncated = 0.0, False
    while not truncated:
        obs, reward, _, truncated, info = env.step(env.action_space.sample())
        total += reward
        t.append(info["t"])
        e1.append(info["e1"])
        outside.append(info["mu"] >= 1.0)
    return np.array(t), np.array(e1), np.array(outside), total, first


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--episodes", type=int, default=2)
    ap.add_argument("--episode-length", type=float, default=5.0)
    ap.add_argument("--sample-period", type=float, default=1e-3)
    args = ap.parse_args()
    env = gymnasium.make(crf.gym.ENV_ID, episode_length=args.episode_length,
                         sample_period=args.sample_period)
    env.action_space.seed(args.seed)
    samples = left = 0
    for n in range(args.episodes):
        t, e1, outside, total, info = episode(env, seed=args.seed if n == 0 else None)
        any_joint = outside.any(axis=1)
        samples += len(t)
        left += int(any_joint.sum())
        print(f"episode {n}: campaign seed {info['campaign_seed']} scenario {info['index']} "
              f"({info['fault_class']}), return {total:.6g}")
        print(f"  outside the bounds: {int(any_joint.sum())} of {len(t)} samples "
              f"({100.0 * any_joint.mean():.1f} %), largest |e1| "
              f"[{np.abs(e1[:, 0]).max():.4g}, {np.abs(e1[:, 1]).max():.4g}] rad")
        if any_joint.any():
            print(f"  first exit at t = {t[np.argmax(any_joint)]:.3f} s")
        for j, name in enumerate(("theta", "phi")):
            runs = stretches(t, outside[:, j])
            shown = ", ".join(f"{a:.3f}-{b:.3f}" for a, b in runs[:5])
            more = f" and {len(runs) - 5} more" if len(runs) > 5 else ""
            print(f"  {name}: {int(outside[:, j].sum())} samples outside, {len(runs)} "
                  f"stretch(es) (s): {shown or 'none'}{more}")
    env.close()
    print(f"total: {left} of {samples} samples outside the bounds")


if __name__ == "__main__":
    main()
