"""Builds the crf wheel: python/crf/*.py and the given libcrf, written with zipfile so the
build needs nothing but the standard library (no build backend to pin). Reproducible: fixed
timestamps, sorted entries. Usage (make wheel):

    python python/build_wheel.py --lib target/release/libcrf.so --out target/wheels
"""

import argparse
import base64
import hashlib
import re
import sys
import sysconfig
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = Path(__file__).resolve().parent / "crf"
LIBRARY_NAMES = {"linux": "libcrf.so", "darwin": "libcrf.dylib", "win32": "crf.dll"}


def cargo_version():
    text = (ROOT / "Cargo.toml").read_text()
    return re.search(r'^version = "([^"]+)"', text, re.M).group(1)


def platform_tag():
    return re.sub(r"[-.]", "_", sysconfig.get_platform())


def record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}\n"


def build(lib, out):
    version = cargo_version()
    tag = f"py3-none-{platform_tag()}"
    dist_info = f"crf-{version}.dist-info"
    files = {f"crf/{p.name}": p.read_bytes() for p in sorted(PACKAGE.glob("*.py"))}
    files[f"crf/{LIBRARY_NAMES.get(sys.platform, 'libcrf.so')}"] = Path(lib).read_bytes()
    files[f"{dist_info}/METADATA"] = (
        "Metadata-Version: 2.1\n"
        "Name: crf\n"
        f"Version: {version}\n"
        "Summary: Fault-tolerant prescribed-performance control of a continuum robot "
        "(Xu 2024): the bundled libcrf and its campaign on Dask\n"
        "License: MIT OR Apache-2.0\n"
        "Requires-Python: >=3.11\n"
        "Provides-Extra: dask\n"
        'Requires-Dist: distributed; extra == "dask"\n'
    ).encode()
    files[f"{dist_info}/WHEEL"] = (
        "Wheel-Version: 1.0\n"
        "Generator: crf build_wheel.py\n"
        "Root-Is-Purelib: false\n"
        f"Tag: {tag}\n"
    ).encode()
    record = "".join(record_line(n, d) for n, d in files.items()) + f"{dist_info}/RECORD,,\n"
    files[f"{dist_info}/RECORD"] = record.encode()

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("crf-*.whl"):
        old.unlink()
    wheel = out / f"crf-{version}-{tag}.whl"
    with zipfile.ZipFile(wheel, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
    return wheel


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--lib", required=True, help="the libcrf to bundle")
    p.add_argument("--out", required=True, help="directory for the wheel")
    a = p.parse_args()
    print(build(a.lib, a.out))


if __name__ == "__main__":
    main()
