"""crf.gym: the faulty continuum robot as a Gymnasium environment (docs/gym.md).

`import crf.gym` registers ``crf/ContinuumRobot-v0``; ``gymnasium.make("crf/ContinuumRobot-v0",
sample_period=..., episode_length=..., fault_classes=...)`` builds a `ContinuumRobotEnv`.

Each episode is one scenario of the robustness campaign (`crf.scenario`, `crf campaign`): an
actuator fault of class persistent, recovering or stuck, a scaled disturbance and a mass
mismatch on the paper's plant. The agent is the controller: it chooses the force u_F held over
each sample period, and the environment keeps the closed loop's step order (sample at t_k,
plant step over [t_k, t_k + h), next sample at t_k + h), so a policy that is one of the crf
controllers reproduces `crf simulate` of the same scenario bit for bit.
"""

import math
import re
import tomllib

import gymnasium
import numpy as np
from gymnasium import spaces

from . import Controller, Plant
from . import scenario as campaign_scenario

ENV_ID = "crf/ContinuumRobot-v0"

# The campaign's fault classes (src/sim/campaign/draw.rs), in its order.
FAULT_CLASSES = ("persistent", "recovering", "stuck")

# The draw picks the class with probability 1/2, 1/4, 1/4: a run of this many indices without
# the wanted class has probability below 0.75**10000, so hitting the cap means a broken draw.
_MAX_REDRAWS = 10_000

# Observation layout: name and width of each block, in order.
OBSERVATION = (("q", 2), ("q_dot", 2), ("q_d", 2), ("q_d_dot", 2), ("k_b", 2), ("k_c", 2))


def fault_class(scenario):
    """The fault class of a campaign scenario, from its TOML text or its parsed dict."""
    if isinstance(scenario, str):
        # The table's two flags read from the text: tomllib would parse the whole scenario,
        # which costs more than the rest of a reset (docs/gym.md §5).
        _, found, rest = scenario.partition("\n[plant.faults]\n")
        if not found:
            raise ValueError("scenario text has no [plant.faults] table")
        table = rest.split("\n[", 1)[0]
        faults = {key: re.search(rf"^{key} = (true|false)$", table, re.MULTILINE)
                  for key in ("stuck", "recovers")}
        if not all(faults.values()):
            raise ValueError("[plant.faults] of the scenario text has no stuck or recovers flag")
        faults = {key: m.group(1) == "true" for key, m in faults.items()}
    else:
        faults = scenario["plant"]["faults"]
    if faults["stuck"]:
        return "stuck"
    if faults["recovers"]:
        return "recovering"
    return "persistent"


def _set_top_level(toml, key, value):
    """`toml` with the top-level `key = ...` line set to `value` (a float, written so that it
    reads back bit for bit), so the episode's scenario text is the one `crf simulate` runs."""
    pattern = re.compile(rf"^{key} = .*$", re.MULTILINE)
    head, sep, rest = toml.partition("\n[")
    if not pattern.search(head):
        raise ValueError(f"scenario text has no top-level {key}")
    return pattern.sub(f"{key} = {float(value)!r}", head, count=1) + sep + rest


class ContinuumRobotEnv(gymnasium.Env):
    r"""The continuum robot of Xu 2024 under a random actuator fault, controlled by the agent.

    Action: u_F = [u_F1, u_F2] in N, a Box within the plant's actuator limits (the plant also
    saturates there; the campaign keeps the paper's +-50 N).

    Observation (float64, shape (12,)): ``[q, q_dot, q_d, q_d_dot, k_b, k_c]``, two entries each
    (theta, phi): the joint angles and rates, the reference and its rate, and the lower and upper
    performance bounds k_b(t) < 0 < k_c(t) of (13), (14) at the observation's time.

    Reward of the step that ends at t_{k+1} (e1 = q - q_d there):

        r = -(mu_1^2 + mu_2^2) - bound_penalty * [e1 not strictly inside (k_b, k_c)]

    with mu_i = e1_i / k_c_i if e1_i > 0 else e1_i / k_b_i (the normalised error (18), >= 0; it
    reaches 1 on the bound) and [.] = 1 if either joint is on or outside its bound, else 0.
    Inside the bounds -2 < r <= 0; leaving them costs ``bound_penalty`` more per step.

    Episodes: ``reset(seed=s)`` starts campaign ``s`` at scenario 0 and each later ``reset()``
    takes its next scenario, so an episode is ``crf.scenario(s, index, duration=episode_length)``
    with the sample period set; ``info`` names ``campaign_seed``, ``index``, ``fault_class`` and
    holds the ``scenario`` text (``crf simulate --scenario`` runs the same closed loop). Without
    any seed the campaign seed is drawn from the environment's generator. ``options={"index":
    k}`` starts the search at scenario k. The campaign's draw cannot be restricted to a class
    (the class is its first random number), so with ``fault_classes`` the environment skips
    scenarios, index by index, until one of those classes comes up: deterministic in the seed.

    An episode ends by truncation at ``episode_length`` (the last step is shorter when the
    sample period does not divide it, as in the native runner); it never terminates. A plant
    whose state turns non-finite raises `crf.CrfError` from `step`.
    """

    metadata = {"render_modes": []}

    def __init__(self, sample_period=1e-3, episode_length=10.0, fault_classes=FAULT_CLASSES,
                 bound_penalty=10.0, render_mode=None):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        if not (math.isfinite(sample_period) and sample_period > 0):
            raise ValueError(f"sample_period {sample_period!r}: must be finite and > 0 s")
        if not (math.isfinite(episode_length) and episode_length > 0):
            raise ValueError(f"episode_length {episode_length!r}: must be finite and > 0 s")
        if not (math.isfinite(bound_penalty) and bound_penalty >= 0):
            raise ValueError(f"bound_penalty {bound_penalty!r}: must be finite and >= 0")
        if isinstance(fault_classes, str):
            fault_classes = (fault_classes,)
        classes = tuple(fault_classes)
        unknown = [c for c in classes if c not in FAULT_CLASSES]
        if unknown or not classes:
            raise ValueError(f"fault_classes {fault_classes!r}: a non-empty subset of "
                             f"{', '.join(FAULT_CLASSES)}")
        self.render_mode = None
        self.sample_period = float(sample_period)
        self.episode_length = float(episode_length)
        self.fault_classes = classes
        self.bound_penalty = float(bound_penalty)

        # The actuator limits and the controller part are the same in every campaign scenario
        # (the draw changes the plant's faults, disturbance and masses only): read them from
        # scenario 0 of campaign 0.
        first = self._scenario_text(0, 0)
        plant = tomllib.loads(first)["plant"]
        limit = (np.asarray(plant["actuator_limit"], dtype=np.float64)
                 if plant["actuator_limit_enabled"] else np.full(2, np.inf))
        self.action_space = spaces.Box(-limit, limit, dtype=np.float64)
        inf = np.full(2, np.inf)
        zero = np.zeros(2)
        low = np.concatenate([-inf, -inf, -inf, -inf, -inf, zero])
        high = np.concatenate([inf, inf, inf, inf, zero, inf])
        self.observation_space = spaces.Box(low, high, dtype=np.float64)

        # q_d, q_d_dot, k_b, k_c (and e1, mu) come from a controller's sample, so they are the
        # core's numbers; PID's law is the cheapest and the reference and bounds do not depend
        # on the law. Its sample is never committed: it only reads.
        self._reference_part = None
        self._reference = None
        self._plant = None
        self._campaign_seed = None
        self._next_index = 0
        self._t = 0.0
        self._k = 0
        self._full = 0
        self._scenario = None

    def _scenario_text(self, seed, index):
        text = campaign_scenario(seed, index, "aftc", self.episode_length)
        return _set_top_level(text, "sample_period", self.sample_period)

    def _draw(self, start):
        """The first scenario at or after index `start` whose class is wanted."""
        for index in range(start, start + _MAX_REDRAWS):
            text = self._scenario_text(self._campaign_seed, index)
            cls = fault_class(text)
            if cls in self.fault_classes:
                return index, cls, text
        raise RuntimeError(f"campaign seed {self._campaign_seed}: no scenario of class "
                           f"{self.fault_classes} in {_MAX_REDRAWS} indices from {start}")

    def _step_length(self):
        """The runner's step from t_k (src/sim/scenario.rs `steps`): the period, then the
        remainder up to the end unless it is rounding, then none."""
        if self._k < self._full:
            return self.sample_period
        rest = self.episode_length - self._t
        return rest if rest > 1e-6 * self.sample_period else None

    def _observe(self):
        q, q_dot = self._plant.q, self._plant.q_dot
        _, d = self._reference.sample(self._t, q, q_dot)
        obs = np.concatenate([q, q_dot, d["q_d"], d["q_d_dot"], d["k_b"], d["k_c"]])
        return obs.astype(np.float64, copy=False), d

    def _info(self, d):
        return {
            "t": self._t,
            "e1": np.array(d["e1"], dtype=np.float64),
            "mu": np.array(d["mu"], dtype=np.float64),
            "bound_ok": bool(d["bound_ok"]),
            "campaign_seed": self._campaign_seed,
            "index": self._index,
            "fault_class": self._class,
        }

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is not None:
            self._campaign_seed = int(seed)
            self._next_index = 0
        elif self._campaign_seed is None:
            self._campaign_seed = int(self.np_random.integers(2**63))
            self._next_index = 0
        start = self._next_index
        if options and "index" in options:
            start = int(options["index"])
            if start < 0:
                raise ValueError(f"options['index'] {start}: must be >= 0")
        self._index, self._class, self._scenario = self._draw(start)
        self._next_index = self._index + 1

        # A plant handle resets only to its own parameters, and each scenario has its own
        # faults, disturbance and masses: a new plant per episode (docs/gym.md §5 measures it).
        self._close_plant()
        self._plant = Plant(scenario=self._scenario)
        part = self._scenario[self._scenario.index("\n[controller]"):]
        if part != self._reference_part:
            self._reference = Controller(scenario=self._scenario, controller="pid")
            self._reference_part = part
        else:
            self._reference.reset()
        self._t = 0.0
        self._k = 0
        self._full = math.floor((self.episode_length / self.sample_period) * (1.0 + 1e-12))
        obs, d = self._observe()
        info = self._info(d)
        info["scenario"] = self._scenario
        return obs, info

    def step(self, action):
        if self._plant is None:
            raise RuntimeError("step before reset")
        h = self._step_length()
        if h is None:
            raise RuntimeError(f"the episode ended at t = {self._t} s: call reset")
        u = np.asarray(action, dtype=np.float64)
        if u.shape != (2,):
            raise ValueError(f"action of shape {u.shape}: expected (2,) (u_F1, u_F2 in N)")
        self._plant.step(self._t, h, u)
        self._t += h
        self._k += 1
        obs, d = self._observe()
        mu = np.asarray(d["mu"], dtype=np.float64)
        reward = -float(mu @ mu) - (0.0 if d["bound_ok"] else self.bound_penalty)
        truncated = self._step_length() is None
        info = self._info(d)
        info["h"] = h
        return obs, reward, False, truncated, info

    def _close_plant(self):
        # The handle is freed now rather than when the garbage collector gets to it.
        if self._plant is not None:
            self._plant.close()
        self._plant = None

    def close(self):
        self._close_plant()
        if self._reference is not None:
            self._reference.close()
        self._reference = None
        self._reference_part = None
        super().close()


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point=f"{__name__}:ContinuumRobotEnv")
