"""`fmutool -input X.fmu -check` (fmu-manipulation-toolbox 2.0): schema conformity and the FMI 2.0
semantic checks report no error on either FMU, and do report one on a copy whose
ModelStructure lost an output (so a clean result means something)."""

import os
import subprocess
import sys
import zipfile

import pytest

from conftest import CONTROLLER, ROBOT

# The console script next to the venv's python (sys.executable is .venv/bin/python).
FMUTOOL = os.path.join(os.path.dirname(sys.executable), "fmutool")


def check(path):
    p = subprocess.run([FMUTOOL, "-input", str(path), "-check"], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


@pytest.mark.parametrize("path", [ROBOT, CONTROLLER], ids=["ContinuumRobot", "AftcController"])
def test_fmutool_check_reports_no_error(fmus, path):
    code, out = check(path)
    assert code == 0, out
    assert "compliant with FMI-2.0" in out and "No semantic error" in out, out
    assert "ERROR" not in out, out


def test_fmutool_check_finds_an_output_missing_from_model_structure(fmus, tmp_path):
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(ROBOT) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                xml = data.decode()
                start = xml.index("<Unknown", xml.index("<Outputs>"))
                data = (xml[:start] + xml[xml.index("/>", start) + 2:]).encode()
            dst.writestr(item, data)
    code, out = check(broken)
    assert code != 0 and "is not listed in <Outputs>" in out, out
