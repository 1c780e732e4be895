"""crf: the continuum-robot closed loop of Xu 2024 (AFTC, PID, AFFTC) from Python, through the
bundled libcrf; `crf.campaign` runs the robustness campaign locally or as Dask tasks
(docs/campaign.md §6)."""

import tomllib

from . import _lib
from ._lib import CrfError, campaign_row, campaign_scenario, identity

__all__ = ["CrfError", "run_scenario", "scenario", "campaign_row", "campaign_scenario",
           "identity", "__version__"]

__version__ = _lib.version()


def scenario(seed, index, controller="aftc", duration=60.0):
    """Scenario `index` of the campaign with `seed` as TOML text (`crf campaign --only`)."""
    return campaign_scenario(seed, index, duration, controller)


def run_scenario(scenario_toml=None, controller=None, *, seed=None, index=None, duration=60.0):
    """Runs one scenario to its end and returns its summary (what `crf simulate` prints) as a
    dict: either a TOML text (`crf scenario` prints the paper's), or scenario `index` of the
    campaign with `seed`. `controller` ('aftc', 'pid', 'afftc') overrides the scenario's."""
    if scenario_toml is None:
        if seed is None or index is None:
            raise ValueError("run_scenario needs a TOML text or both seed and index")
        scenario_toml = campaign_scenario(seed, index, duration, controller or "aftc")
    return tomllib.loads(_lib.run_scenario(scenario_toml, controller))
