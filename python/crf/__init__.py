"""crf: the continuum-robot closed loop of Xu 2024 (AFTC, PID, AFFTC) from Python, through the
bundled libcrf (docs/python.md).

- `crf.simulate` runs a scenario and returns every signal at every sample as NumPy arrays;
- `crf.Plant` and `crf.Controller` step the plant and a controller for a loop of your own;
- `crf.scenario` draws a fault scenario of the robustness campaign, `crf.run_scenario` runs one
  to its summary, and `crf.campaign` runs the campaign locally or as Dask tasks
  (docs/campaign.md §6).
"""

from __future__ import annotations

import tomllib
from typing import Any

from . import _lib
from ._lib import CrfError, campaign_row, campaign_scenario, identity
from .loop import Controller, Plant
from .trajectory import columns, simulate

__all__ = ["CrfError", "Controller", "Plant", "columns", "simulate", "run_scenario", "scenario",
           "campaign_row", "campaign_scenario", "identity", "__version__"]

__version__: str = _lib.version()


def scenario(seed: int, index: int, controller: str = "aftc", duration: float = 60.0) -> str:
    """Scenario `index` of the campaign with `seed` as TOML text (`crf campaign --only`)."""
    return campaign_scenario(seed, index, duration, controller)


def run_scenario(scenario_toml: str | None = None, controller: str | None = None, *,
                 seed: int | None = None, index: int | None = None,
                 duration: float = 60.0) -> dict[str, Any]:
    """Runs one scenario to its end and returns its summary (what `crf simulate` prints) as a
    dict: either a TOML text (`crf scenario` prints the paper's), or scenario `index` of the
    campaign with `seed`. `controller` ('aftc', 'pid', 'afftc') overrides the scenario's."""
    if scenario_toml is None:
        if seed is None or index is None:
            raise ValueError("run_scenario needs a TOML text or both seed and index")
        scenario_toml = campaign_scenario(seed, index, duration, controller or "aftc")
    return tomllib.loads(_lib.run_scenario(scenario_toml, controller))
