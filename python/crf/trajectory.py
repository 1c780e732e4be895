"""`crf.simulate`: a whole closed-loop run as NumPy arrays, every signal of `crf simulate --out`
at every sample, filled by the library in one call (crf_simulate)."""

from __future__ import annotations

import json
import math
import re
import tomllib
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _lib

if TYPE_CHECKING:
    import pandas

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _toml_value(v: Any) -> str:
    """One value of a parsed scenario as TOML, nested tables inline, so that the text reads back
    as the same values (floats by repr, which round-trips)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string takes JSON's escapes
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_toml_key(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"a scenario value of type {type(v).__name__}: {v!r}")


def _toml_key(k: str) -> str:
    return k if _BARE_KEY.fullmatch(k) else json.dumps(k)


def scenario_text(scenario: str | None, **overrides: Any) -> str:
    """The TOML text of `scenario` (None: the paper scenario) with the top-level keys in
    `overrides` (None values left out) replaced. Without overrides the text is passed as it is,
    so the library reports its own parse errors against the caller's lines."""
    text = "" if scenario is None else scenario
    given = {k: v for k, v in overrides.items() if v is not None}
    if not given:
        return text
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"scenario is not TOML: {e}") from None
    table.update(given)
    return "".join(f"{_toml_key(k)} = {_toml_value(v)}\n" for k, v in table.items())


def _code(controller: str | None) -> int:
    return 0 if controller is None else _lib.algorithm(controller)


def columns() -> tuple[str, ...]:
    """The names of the signals `simulate` returns, in the order of `crf simulate --out`'s CSV
    columns (`time`, `theta`, `phi`, …, `e1_1`, …; docs/reference/campaign-csv.md)."""
    return _lib.simulate_columns()


def simulate(scenario: str | None = None, controller: str | None = None,
             t_end: float | None = None, *, as_frame: bool = False
             ) -> dict[str, npt.NDArray[np.float64]] | pandas.DataFrame:
    """Runs the closed loop of a scenario to its end and returns every signal at every sample.

    `scenario` is a TOML text as `crf scenario` prints or `crf.scenario(seed, index, ...)`
    returns (keys it leaves out keep the paper scenario's values); None is the paper scenario.
    `controller` ('aftc', 'pid', 'afftc') and `t_end` (s) override the scenario's, as
    `crf simulate --controller --t-end` do; None keeps them.

    Returns {column name: 1-D float64 array, one value per sample}, the very values
    `crf simulate --out` writes to its CSV (`bound_ok` as 0.0 or 1.0). The arrays are columns
    of one (samples, columns) block the library filled in a single call, so they share its
    memory and are strided views. A run whose state turns non-finite stops at that sample, as
    `crf simulate` does, and returns fewer samples. With `as_frame=True` the result is a
    pandas DataFrame of those columns instead (pandas must be installed).

    Raises CrfError (the library's message, naming the field) for a scenario that does not
    parse or validate, ValueError for an unknown controller name.
    """
    end = None if t_end is None else float(t_end)
    block = _lib.simulate(scenario_text(scenario, t_end=end), _code(controller))
    if as_frame:
        try:
            import pandas
        except ImportError:
            raise ImportError("simulate(as_frame=True) needs pandas: pip install pandas") from None
        return pandas.DataFrame(block, columns=list(columns()), copy=False)
    return {name: block[:, i] for i, name in enumerate(columns())}
