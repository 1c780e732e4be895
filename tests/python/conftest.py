"""Shared fixtures: the built FMUs (make fmu), the native runner's results, fmpy helpers."""

import os
import subprocess
import sys
import tomllib

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))

ROBOT = os.path.join(ROOT, "fmu", "ContinuumRobot.fmu")
CONTROLLER = os.path.join(ROOT, "fmu", "AftcController.fmu")
CRF = os.path.join(ROOT, "target", "release", "crf")


def enumeration_items(path, type_name):
    """{lower-cased item name: value} of the Enumeration type `type_name` in the model
    description of the FMU at `path`."""
    from fmpy import read_model_description

    t = next(t for t in read_model_description(path).typeDefinitions if t.name == type_name)
    return {item.name.lower(): int(item.value) for item in t.items}


def crate_package():
    """Cargo.toml's [package] table, with the fields it takes from [workspace.package]."""
    with open(os.path.join(ROOT, "Cargo.toml"), "rb") as f:
        manifest = tomllib.load(f)
    inherited = manifest.get("workspace", {}).get("package", {})
    return {key: inherited[key] if isinstance(value, dict) and value.get("workspace") else value
            for key, value in manifest["package"].items()}


@pytest.fixture(scope="session")
def fmus():
    for path in (ROBOT, CONTROLLER, CRF):
        if not os.path.exists(path):
            pytest.fail(f"{path} is missing: run `make fmu` first (make py-test does)")
    return ROBOT, CONTROLLER


@pytest.fixture(scope="session")
def native():
    """Summary of the native Rust runner for one algorithm, as `crf simulate` prints it."""
    cache = {}

    def run(algorithm):
        if algorithm not in cache:
            out = subprocess.run([CRF, "simulate", "--controller", algorithm],
                                 check=True, capture_output=True, text=True).stdout
            cache[algorithm] = tomllib.loads(out)["results"]
        return cache[algorithm]

    return run


@pytest.fixture(scope="session")
def loops(fmus):
    """The paper scenario (60 s, 1 ms) through fmpy for each algorithm, run once per session."""
    from crf_master import closed_loop

    cache = {}

    def run(algorithm):
        if algorithm not in cache:
            cache[algorithm] = closed_loop(*fmus, algorithm=algorithm, t_end=60.0)
        return cache[algorithm]

    return run


@pytest.fixture(scope="session")
def native_trajectory(fmus, tmp_path_factory):
    """Every signal of the native runner's paper scenario under AFTC (`crf simulate --out`)."""
    import numpy as np

    csv = tmp_path_factory.mktemp("native") / "aftc.csv"
    subprocess.run([CRF, "simulate", "--controller", "aftc", "--out", str(csv)],
                   check=True, capture_output=True)
    data = np.genfromtxt(csv, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}
