"""What a reset of crf.gym's ContinuumRobot-v0 costs beside a step (docs/gym.md §5).

    .venv/bin/python benches/gym_reset.py [--repeat 200]

Prints the median time of: env.reset() and env.step() (random u_F), and the pieces of a reset:
the campaign's scenario text (crf.scenario), a plant created from it (crf.Plant) against a
reset of an existing plant (crf_plant_reset, which keeps its own parameters, so it cannot serve
a new scenario), and the reference controller's create against its reset.
"""

import argparse
import statistics
import time

import gymnasium

import crf
import crf.gym


def median_us(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    n = args.repeat
    env = gymnasium.make(crf.gym.ENV_ID, episode_length=60.0)
    env.action_space.seed(0)
    env.reset(seed=0)
    step = median_us(lambda: env.step(env.action_space.sample()), n)
    reset = median_us(env.reset, n)
    text = crf.scenario(0, 0, "aftc", 60.0)
    plant = crf.Plant(scenario=text)
    ctrl = crf.Controller(scenario=text, controller="pid")
    rows = [
        ("env.step (random u_F)", step),
        ("env.reset", reset),
        ("  crf.scenario (draw + TOML text)",
         median_us(lambda: crf.scenario(0, 1, "aftc", 60.0), n)),
        ("  crf.Plant(scenario) (create)", median_us(lambda: crf.Plant(scenario=text), n)),
        ("  plant.reset() (same parameters only)", median_us(plant.reset, n)),
        ("  crf.Controller(scenario) (create)",
         median_us(lambda: crf.Controller(scenario=text, controller="pid"), n)),
        ("  controller.reset()", median_us(ctrl.reset, n)),
    ]
    for name, us in rows:
        print(f"{name:40} {us:10.1f} us  ({us / step:6.1f} steps)")


if __name__ == "__main__":
    main()
