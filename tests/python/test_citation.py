"""CITATION.cff is valid CFF 1.2.0 by cffconvert, and its version is the crate's.

cffconvert lives in .venv-cff (`make cff-venv`, part of `make py-test`), pinned by
tests/python/requirements-cff.txt.
"""

import os
import re
import subprocess

import pytest
import yaml

from conftest import ROOT, crate_package

CFF = os.path.join(ROOT, "CITATION.cff")
CFFCONVERT = os.path.join(ROOT, ".venv-cff", "bin", "cffconvert")


def validate(path):
    if not os.path.exists(CFFCONVERT):
        pytest.fail(f"{CFFCONVERT} is missing: run `make cff-venv` (make py-test does)")
    return subprocess.run([CFFCONVERT, "--validate", "-i", str(path)],
                          capture_output=True, text=True)


def load():
    with open(CFF) as f:
        return yaml.safe_load(f)


def test_citation_cff_validates():
    r = validate(CFF)
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:]
    assert "valid according to schema version 1.2.0" in r.stdout + r.stderr


def test_cffconvert_rejects_an_invalid_file(tmp_path):
    # The same file with the license written as Cargo.toml spells it, which is no SPDX identifier
    # in CFF's list: the validator must say no, or the test above proves nothing.
    bad = tmp_path / "CITATION.cff"
    cff = load()
    cff["license"] = "MIT OR Apache-2.0"
    bad.write_text(yaml.safe_dump(cff))
    r = validate(bad)
    assert r.returncode != 0
    out = r.stdout + r.stderr
    assert "ValidationError" in out and "'MIT OR Apache-2.0'" in out, out[-2000:]


def test_version_and_license_are_the_crates():
    package = crate_package()
    cff = load()
    assert cff["cff-version"] == "1.2.0"
    assert str(cff["version"]) == package["version"]
    # Cargo's SPDX expression "A OR B" is CFF's list of licenses to choose from.
    assert cff["license"] == package["license"].split(" OR ")


def test_preferred_citation_is_the_readme_paper():
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    doi = re.search(r"doi\.org/(10\.\d+/[\w.]+)", readme).group(1)
    paper = load()["preferred-citation"]
    assert paper["doi"] == doi
    assert paper["title"] in readme.replace("\n", " ")
