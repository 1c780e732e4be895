"""The ctypes binding to libcrf: the campaign entry points of include/crf.h (docs/c-api.md §8).

The library is the one bundled in this package, or the file named by CRF_LIBRARY (a worker
pointed at another build). Every call checks its status and raises CrfError with the
library's own message (crf_last_error, per thread, so concurrent calls do not mix).
"""

import ctypes
import functools
import hashlib
import os
import sys
from pathlib import Path

_NAMES = {"linux": "libcrf.so", "darwin": "libcrf.dylib", "win32": "crf.dll"}


class CrfError(RuntimeError):
    """A crf_* call returned an error status; the message is the library's."""

    def __init__(self, function, status, message):
        super().__init__(f"{function}: {status}: {message}")
        self.status = status


def path():
    """The library this process loads."""
    env = os.environ.get("CRF_LIBRARY")
    if env:
        return Path(env)
    return Path(__file__).with_name(_NAMES.get(sys.platform, "libcrf.so"))


def _load():
    p = path()
    if not p.exists():
        raise FileNotFoundError(
            f"{p}: no libcrf (install the crf wheel built by `make wheel`, or set CRF_LIBRARY)"
        )
    lib = ctypes.CDLL(str(p))
    c = ctypes
    text_out = [c.c_char_p, c.c_size_t, c.POINTER(c.c_size_t)]
    for name, args in {
        "crf_version": [],
        "crf_api_version": [],
        "crf_last_error": [],
        "crf_status_name": [c.c_int32],
        "crf_campaign_scenario": [c.c_uint64, c.c_uint64, c.c_double, c.c_int32] + text_out,
        "crf_run_scenario": [c.c_char_p, c.c_int32] + text_out,
        "crf_campaign_row": [c.c_uint64, c.c_uint64, c.c_double, c.c_int32] + text_out,
        "crf_campaign_header": text_out,
        "crf_campaign_report": [c.c_char_p, c.c_uint64, c.c_double],
        "crf_enumeration_name": [c.c_uint32],
        "crf_enumeration_item": [c.c_uint32, c.c_uint32, c.POINTER(c.c_char_p),
                                 c.POINTER(c.c_char_p), c.POINTER(c.c_int32)],
    }.items():
        f = getattr(lib, name)
        f.argtypes = args
        f.restype = c.c_int32
    for name in ("crf_version", "crf_last_error", "crf_status_name", "crf_enumeration_name"):
        getattr(lib, name).restype = c.c_char_p
    lib.crf_api_version.restype = c.c_uint32
    return lib, p


_lib, _path = _load()


def _enumerations():
    """{C type: {C constant: (name, value)}} of every enum of include/crf.h, as the library
    lists them (crf_enumeration_name, crf_enumeration_item)."""
    out = {}
    e = 0
    while (ty := _lib.crf_enumeration_name(e)) is not None:
        items, i = {}, 0
        while True:
            c_name, name, value = ctypes.c_char_p(), ctypes.c_char_p(), ctypes.c_int32()
            if _lib.crf_enumeration_item(e, i, ctypes.byref(c_name), ctypes.byref(name),
                                         ctypes.byref(value)) != 0:
                break  # past the last item
            items[c_name.value.decode()] = (name.value.decode(), value.value)
            i += 1
        out[ty.decode()] = items
        e += 1
    return out


ENUMERATIONS = _enumerations()

# The controllers by their scenario spelling ("aftc"), numbered as CrfAlgorithm.
ALGORITHMS = {name.lower(): value for name, value in ENUMERATIONS["CrfAlgorithm"].values()}

# CrfStatus by C name.
STATUS = {c_name: value for c_name, (_, value) in ENUMERATIONS["CrfStatus"].items()}

_BUFFER_TOO_SMALL = STATUS["CRF_ERR_BUFFER_TOO_SMALL"]


def _check(function, status):
    if status != 0:
        name = _lib.crf_status_name(status).decode()
        raise CrfError(function, name, _lib.crf_last_error().decode(errors="replace"))


def _text(function, *args, capacity=4096):
    """Calls a text-returning entry point, once more with the size it asked for if needed."""
    f = getattr(_lib, function)
    written = ctypes.c_size_t(0)
    buf = ctypes.create_string_buffer(capacity)
    status = f(*args, buf, capacity, ctypes.byref(written))
    if status == _BUFFER_TOO_SMALL:
        capacity = written.value
        buf = ctypes.create_string_buffer(capacity)
        status = f(*args, buf, capacity, ctypes.byref(written))
    _check(function, status)
    return buf.value.decode()


def algorithm(name):
    try:
        return ALGORITHMS[name.lower()]
    except KeyError:
        raise ValueError(f"controller {name!r}: one of {', '.join(ALGORITHMS)}") from None


def version():
    return _lib.crf_version().decode()


@functools.cache
def identity():
    """What a worker must share with the driver: library version, C API version and the
    SHA-256 of the library file (two builds of one version can differ in their numbers)."""
    return {  # the caller may not change it: cached
        "version": version(),
        "api": int(_lib.crf_api_version()),
        "sha256": hashlib.sha256(_path.read_bytes()).hexdigest(),
        "path": str(_path),
    }


def campaign_scenario(seed, index, duration, controller):
    return _text("crf_campaign_scenario", seed, index, float(duration), algorithm(controller),
                 capacity=1 << 16)


def campaign_row(seed, index, duration, controller):
    return _text("crf_campaign_row", seed, index, float(duration), algorithm(controller))


def campaign_header():
    return _text("crf_campaign_header")


def run_scenario(scenario, controller=None):
    code = 0 if controller is None else algorithm(controller)
    return _text("crf_run_scenario", scenario.encode(), code, capacity=1 << 16)


def campaign_report(csv_path, seed, duration):
    _check("crf_campaign_report",
           _lib.crf_campaign_report(os.fsencode(csv_path), seed, float(duration)))
