"""`crf.Plant` and `crf.Controller`: the C API's plant and controller handles for a loop written
in Python (the plant and controller functions of docs/reference/c-api.md), built from a
scenario's TOML text.

In crf.sim::run's order, one sample period T at t_k:

    u, d = controller.sample(t_k, plant.q, plant.q_dot)
    plant.step(t_k, T, u)
    controller.advance(T)

which gives `crf.simulate`'s numbers bit for bit.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import numpy.typing as npt

from . import _lib
from ._lib import _check, ffi
from .trajectory import _code

lib = _lib._lib

# Everything crosses the boundary as double[2] pairs, written in place: no allocation per call.
_Pair = Sequence[float] | npt.NDArray[np.float64]


def _fields(ctype: str) -> list[tuple[str, bool]]:
    """The fields of a struct of include/crf.h, each with whether it is an array (a pair)."""
    return [(name, f.type.kind == "array") for name, f in ffi.typeof(ctype).fields]


_DIAGNOSTICS = _fields("CrfDiagnostics")
_OUTPUTS = _fields("CrfPlantOutputs")
_COUNTERS = _fields("CrfCounters")


def _as_dict(s: Any, fields: list[tuple[str, bool]]) -> dict[str, Any]:
    """A struct's fields: pairs as float64 arrays of shape (2,), scalars as Python numbers."""
    return {name: np.array([getattr(s, name)[0], getattr(s, name)[1]]) if pair
            else getattr(s, name) for name, pair in fields}


def _diagnostics(d: Any) -> dict[str, Any]:
    out = _as_dict(d, _DIAGNOSTICS)
    out["bound_ok"] = bool(out["bound_ok"])
    return out


def _put(dst: Any, v: _Pair, name: str) -> None:
    if len(v) != 2:
        raise ValueError(f"{name} needs 2 values, got {len(v)}")
    dst[0] = v[0]
    dst[1] = v[1]


class _Handle:
    """A library handle freed on close(), on leaving a `with` block or when collected."""

    _h: Any = ffi.NULL
    _free: Any = None

    def _handle(self) -> Any:
        if self._h == ffi.NULL:
            raise ValueError(f"{type(self).__name__} is closed")
        return self._h

    def close(self) -> None:
        """Frees the library's handle; further calls raise ValueError. Closing twice is fine."""
        if self._h != ffi.NULL:
            h, self._h = self._h, ffi.NULL
            self._free(h)

    @property
    def closed(self) -> bool:
        """True after close()."""
        return self._h == ffi.NULL

    def __enter__(self):
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()


class Plant(_Handle):
    """The simulated continuum robot of a scenario (the C API's CrfPlant): its "true" dynamics,
    friction, disturbance and actuator faults, stepped over an interval with the force held.

    `scenario` is a TOML text (as `crf scenario` prints or `crf.scenario(seed, index, ...)`
    returns; None is the paper scenario); the plant takes its `[plant]` part. It starts at
    t = 0 in the scenario's initial state. Raises CrfError with the library's message for a
    scenario that does not parse or validate.
    """

    _free = lib.crf_plant_free

    def __init__(self, scenario: str | None = None) -> None:
        params, _, _, _ = _lib.scenario_params("" if scenario is None else scenario, 0)
        out = ffi.new("CrfPlant **")
        _check("crf_plant_create", lib.crf_plant_create(params, out))
        self._h = out[0]
        self._u = ffi.new("double[2]")
        self._state = ffi.new("CrfPlantState *")
        self._outputs = ffi.new("CrfPlantOutputs *")

    def reset(self) -> None:
        """Back to t = 0 and the initial state, with zero held force (crf_plant_reset)."""
        _check("crf_plant_reset", lib.crf_plant_reset(self._handle()))

    def step(self, t: float, h: float, u_f: _Pair) -> None:
        """Advances the plant from time `t` over `h` seconds with the commanded force `u_f`
        (N, 2 values) held, landing exactly on t + h (crf_plant_step). Raises CrfError for a
        non-finite argument, h <= 0, or a state that turned non-finite (CRF_ERR_DIVERGED)."""
        _put(self._u, u_f, "u_f")
        _check("crf_plant_step", lib.crf_plant_step(self._handle(), t, h, self._u, ffi.NULL))

    def _read(self) -> Any:
        _check("crf_plant_state", lib.crf_plant_state(self._handle(), self._state))
        return self._state

    @property
    def t(self) -> float:
        """Time of the state, s."""
        return self._read().t

    @property
    def q(self) -> npt.NDArray[np.float64]:
        """[theta, phi], rad: a new array of shape (2,)."""
        s = self._read()
        return np.array([s.q[0], s.q[1]])

    @property
    def q_dot(self) -> npt.NDArray[np.float64]:
        """[dtheta/dt, dphi/dt], rad/s: a new array of shape (2,)."""
        s = self._read()
        return np.array([s.q_dot[0], s.q_dot[1]])

    def outputs(self) -> dict[str, npt.NDArray[np.float64]]:
        """The plant's diagnostics at its time and state (crf_plant_outputs), by the
        CrfPlantOutputs field names: applied force `u`, disturbance `d`, lumped term `xi`,
        `friction`, acceleration `q_ddot`, fault gain `rho` and `bias`, each of shape (2,)."""
        _check("crf_plant_outputs", lib.crf_plant_outputs(self._handle(), self._outputs))
        return _as_dict(self._outputs, _OUTPUTS)


class Controller(_Handle):
    """One control law of a scenario with its adaptive state (the C API's CrfController).

    `scenario` is a TOML text (None: the paper scenario); the controller takes its
    `[controller]` part, and `controller` ('aftc', 'pid', 'afftc') overrides its algorithm.
    A sample computes the force from a measurement without changing the state; advance(h)
    commits it; step() does both. Raises CrfError with the library's message for a scenario
    that does not parse or validate, ValueError for an unknown controller name.
    """

    _free = lib.crf_controller_free

    def __init__(self, scenario: str | None = None, controller: str | None = None) -> None:
        text = "" if scenario is None else scenario
        _, params, t_end, period = _lib.scenario_params(text, _code(controller))
        out = ffi.new("CrfController **")
        _check("crf_controller_create", lib.crf_controller_create(params, out))
        self._h = out[0]
        self._algorithm = next(name for name, code in _lib.ALGORITHMS.items()
                               if code == params.algorithm)
        self._t_end = t_end
        self._period = period
        self._q = ffi.new("double[2]")
        self._q_dot = ffi.new("double[2]")
        self._u = ffi.new("double[2]")
        self._diag = ffi.new("CrfDiagnostics *")
        self._counters = ffi.new("CrfCounters *")

    @property
    def algorithm(self) -> str:
        """The control law: 'aftc', 'pid' or 'afftc'."""
        return self._algorithm

    @property
    def sample_period(self) -> float:
        """The scenario's sampling period T, s."""
        return self._period

    @property
    def t_end(self) -> float:
        """The scenario's end time, s."""
        return self._t_end

    def reset(self) -> None:
        """Back to the state right after creation: adaptive states zero, counters zero, no
        pending sample (crf_controller_reset)."""
        _check("crf_controller_reset", lib.crf_controller_reset(self._handle()))

    def _result(self) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
        return np.array([self._u[0], self._u[1]]), _diagnostics(self._diag)

    def sample(self, t: float, q: _Pair, q_dot: _Pair
               ) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
        """The force u_F (N, shape (2,)) at sample time `t` (s) from the measured `q` (rad) and
        `q_dot` (rad/s), and the sample's diagnostics: a dict of the CrfDiagnostics fields
        (`e1`, `k_b`, `k_c`, `mu`, `eta1`, `e2`, `fat`, `delta_hat`, `u_f_raw`, …: arrays of
        shape (2,); `t` a float; `bound_ok` a bool). The state is unchanged until advance()
        (crf_controller_sample). Raises CrfError for non-finite input or a diverged force."""
        _put(self._q, q, "q")
        _put(self._q_dot, q_dot, "q_dot")
        _check("crf_controller_sample", lib.crf_controller_sample(
            self._handle(), t, self._q, self._q_dot, self._u, self._diag))
        return self._result()

    def advance(self, h: float) -> None:
        """Commits the pending sample: integrates the adaptive states over `h` seconds, normally
        the sample period (crf_controller_advance). Raises CrfError without a pending sample
        (CRF_ERR_NOT_SAMPLED) or for h <= 0."""
        _check("crf_controller_advance", lib.crf_controller_advance(self._handle(), h))

    def step(self, t: float, q: _Pair, q_dot: _Pair, h: float
             ) -> tuple[npt.NDArray[np.float64], dict[str, Any]]:
        """sample(t, q, q_dot) then advance(h) in one call, with the same numbers
        (crf_controller_step)."""
        _put(self._q, q, "q")
        _put(self._q_dot, q_dot, "q_dot")
        _check("crf_controller_step", lib.crf_controller_step(
            self._handle(), t, self._q, self._q_dot, h, self._u, self._diag))
        return self._result()

    @property
    def counters(self) -> dict[str, int]:
        """Counts over committed samples since creation or reset (crf_controller_counters):
        `samples`, `outside_bounds`, `barrier_clamps`, `observer_unstable`, `output_limited`."""
        _check("crf_controller_counters",
               lib.crf_controller_counters(self._handle(), self._counters))
        return _as_dict(self._counters, _COUNTERS)
