"""The results tables of README.md and docs/results.md state what `crf simulate` gives for the
paper scenario: each RMSE to the digits shown, the samples outside the bounds and the first
exit. The tables are prose around measured numbers, so they are checked rather than generated."""

import os
import re

import pytest

from conftest import ROOT

ALGORITHMS = ("aftc", "pid", "afftc")


def rows(page):
    """{algorithm: [cells]} of the first table of `page` whose rows start with a controller."""
    out = {}
    with open(os.path.join(ROOT, page), encoding="utf-8") as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("| ") and cells[0].lower() in ALGORITHMS:
                out.setdefault(cells[0].lower(), cells)
    return out


def shown(text):
    """The number a cell shows, and how many significant digits it shows."""
    m = re.fullmatch(r"(\d+)\.(\d+)", text.strip())
    assert m, f"not a decimal: {text!r}"
    digits = len((m.group(1) + m.group(2)).lstrip("0"))
    return float(text), digits


def agrees(text, value):
    number, digits = shown(text)
    return f"{value:.{digits}g}" == f"{number:.{digits}g}"


def count(text):
    return int(text.replace(" ", "").replace("\u202f", ""))


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_readme_results_table_is_what_the_native_runner_gives(native, algorithm):
    r = native(algorithm)
    cells = rows("README.md")[algorithm]
    assert agrees(cells[1], r["rmse_theta"]), (cells[1], r["rmse_theta"])
    assert agrees(cells[2], r["rmse_phi"]), (cells[2], r["rmse_phi"])
    outside, of = re.fullmatch(r"([\d ]+) of ([\d ]+)", cells[3]).groups()
    assert count(outside) == r["samples_outside_bounds"] and count(of) == r["samples"], cells[3]
    exit_time = r.get("first_exit_time")
    if exit_time is None:
        assert cells[4] == "never", cells[4]
    else:
        assert agrees(cells[4], exit_time), (cells[4], exit_time)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_results_page_table_is_what_the_native_runner_gives(native, algorithm):
    r = native(algorithm)
    cells = rows("docs/results.md")[algorithm]
    assert agrees(cells[1], r["rmse_theta"]), (cells[1], r["rmse_theta"])
    assert agrees(cells[2], r["rmse_phi"]), (cells[2], r["rmse_phi"])
    exit_time = r.get("first_exit_time")
    if exit_time is None:
        assert "always inside" in cells[3], cells[3]
    else:
        at = re.search(r"leaves at (\d+\.\d+) s", cells[3]).group(1)
        assert agrees(at, exit_time), (at, exit_time)
        outside = re.search(r"outside in ([\d ]+?) (of|samples)", cells[3]).group(1)
        assert count(outside) == r["samples_outside_bounds"], cells[3]


def test_the_check_catches_a_changed_digit():
    assert agrees("0.000161", 0.00016149)
    assert not agrees("0.000162", 0.00016149)
    assert not agrees("0.105", 0.1061)
