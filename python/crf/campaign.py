"""The robustness campaign of `crf campaign`, run locally or as Dask tasks (docs/campaign.md §6).

    python -m crf.campaign --n N --seed S --out DIR [--scheduler ADDRESS | --workers K]
        [--tls-ca-file CA --tls-cert CERT --tls-key KEY]

writes the same DIR/campaign.csv, summary.csv, summary.md and failures/ as
`crf campaign --n N --seed S --out DIR`, byte for byte: every row comes from the library
(crf_campaign_row) and the summaries from its report (crf_campaign_report), built once, in
Rust. Scenarios run in chunks; each finished chunk is written by the driver to
DIR/chunks/START-STOP.csv through a temporary file and a rename, so a chunk is on disk whole
or not at all, and once: a chunk whose worker died is re-run by Dask and written when its
result arrives. Run the same command again after an interruption and the chunks on disk are
skipped.
"""

import argparse
import json
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from . import _lib

CONTROLLERS = ("aftc", "pid", "afftc")
DURATION = 60.0
# Scenarios per task: 8 scenarios x 3 controllers of 60 s, long enough that Dask's per-task
# cost is small against it (docs/campaign.md §7).
CHUNK = 8


class CrfVersionError(RuntimeError):
    """A worker's libcrf is not the driver's: its rows could differ, so it is refused."""


def _describe(ident):
    return f"libcrf {ident['version']} (C API {ident['api']}, sha256 {ident['sha256'][:16]})"


def check_identity(ident, expected, where):
    keys = ("version", "api", "sha256")
    if {k: ident[k] for k in keys} != {k: expected[k] for k in keys}:
        raise CrfVersionError(
            f"{where} has {_describe(ident)} at {ident['path']}, the driver "
            f"{_describe(expected)}: install the driver's crf wheel on every worker"
        )


def run_chunk(seed, duration, controllers, start, stop, expected):
    """One task: the campaign.csv rows of scenarios start … stop-1, every controller. Refuses
    to run on a library other than the driver's."""
    check_identity(_lib.identity(), expected, "this worker")
    return "".join(
        _lib.campaign_row(seed, k, duration, a) for k in range(start, stop) for a in controllers
    )


def _identity_of_worker():
    return _lib.identity()


def chunks(n, chunk):
    return [(s, min(s + chunk, n)) for s in range(0, n, chunk)]


def _write_atomic(path, text):
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _chunk_path(folder, start, stop):
    return folder / f"{start:09d}-{stop:09d}.csv"


def _manifest(folder, config):
    """The campaign the chunks in `folder` belong to; a resume with other settings (or another
    library) would mix two campaigns, so it is refused."""
    path = folder / "campaign.json"
    if path.exists():
        held = json.loads(path.read_text())
        if held != config:
            raise ValueError(
                f"{folder} holds chunks of another campaign ({held}), not of {config}: "
                "use another --out or remove that folder"
            )
    else:
        _write_atomic(path, json.dumps(config, indent=1, sort_keys=True) + "\n")


class _Progress:
    """A progress line with an ETA on stderr, only when stderr is a terminal."""

    def __init__(self, total, done):
        self.total, self.done, self.first = total, done, done
        self.start = time.monotonic()
        self.on = sys.stderr.isatty()
        self.show()

    def step(self):
        self.done += 1
        self.show()

    def show(self):
        if not self.on:
            return
        share = self.done / max(self.total, 1)
        t = time.monotonic() - self.start
        ran = self.done - self.first
        eta = "?" if ran == 0 else _clock(t / ran * (self.total - self.done))
        bar = "#" * int(share * 30)
        sys.stderr.write(
            f"\r[{bar:.<30}] {self.done}/{self.total} chunks {100 * share:5.1f} %  "
            f"elapsed {_clock(t)}  ETA {eta}"
        )
        if self.done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _clock(s):
    s = round(max(s, 0))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


def run(n, seed, controllers=CONTROLLERS, out="campaign", client=None, chunk=CHUNK,
        duration=DURATION, threads=None):
    """Runs the campaign into `out` and returns {'table', 'run', 'skipped'} (chunk starts).

    client=None runs the chunks on `threads` local threads (default: all cores; the library
    call releases the GIL); a dask.distributed.Client runs each chunk as a task."""
    if n < 1 or chunk < 1:
        raise ValueError(f"n = {n}, chunk = {chunk}: both must be at least 1")
    if not (duration > 0 and duration != float("inf")):
        raise ValueError(f"duration = {duration}: must be a positive number of seconds")
    controllers = [c.lower() for c in controllers]
    for c in controllers:
        _lib.algorithm(c)
    out = Path(out)
    folder = out / "chunks"
    folder.mkdir(parents=True, exist_ok=True)
    expected = _lib.identity()
    _manifest(folder, {
        "n": n, "seed": seed, "duration": duration, "controllers": controllers, "chunk": chunk,
        "library": {k: expected[k] for k in ("version", "api", "sha256")},
    })
    # A driver killed mid-write leaves its temporary file; it never became a chunk.
    for stale in folder.glob(".*.tmp"):
        stale.unlink()
    todo, skipped = [], []
    for start, stop in chunks(n, chunk):
        (skipped if _chunk_path(folder, start, stop).exists() else todo).append((start, stop))
    progress = _Progress(len(todo) + len(skipped), len(skipped))
    args = (seed, float(duration), controllers)

    def finished(start, stop, rows):
        _write_atomic(_chunk_path(folder, start, stop), rows)
        progress.step()

    if client is None:
        with ThreadPoolExecutor(threads or os.cpu_count() or 1) as pool:
            futures = {pool.submit(run_chunk, *args, s, e, expected): (s, e) for s, e in todo}
            for f in as_completed(futures):
                finished(*futures[f], f.result())
    else:
        _run_dask(client, args, todo, expected, finished)

    header = _lib.campaign_header()
    body = "".join(_chunk_path(folder, s, e).read_text() for s, e in chunks(n, chunk))
    _write_atomic(out / "campaign.csv", header + body)
    _lib.campaign_report(out / "campaign.csv", seed, duration)
    return {
        "table": (out / "summary.md").read_text(),
        "run": [s for s, _ in todo],
        "skipped": [s for s, _ in skipped],
    }


def _run_dask(client, args, todo, expected, finished):
    from dask.base import tokenize
    from dask.distributed import as_completed as dask_completed

    for address, ident in client.run(_identity_of_worker).items():
        check_identity(ident, expected, f"worker {address}")
    # The key names the chunk of this campaign and library, so two campaigns on one cluster
    # (other duration, controllers or build) never share a key and so a result.
    token = tokenize(args, expected)
    futures = [
        client.submit(run_chunk, *args, s, e, expected, key=f"crf-chunk-{s}-{e}-{token}",
                      pure=False)
        for s, e in todo
    ]
    where = {f.key: se for f, se in zip(futures, todo)}
    try:
        for f in dask_completed(futures):
            finished(*where[f.key], f.result())
    finally:
        client.cancel(futures)


TLS_OPTIONS = ("--tls-ca-file", "--tls-cert", "--tls-key")


def tls_security(address, ca_file=None, cert=None, key=None):
    """The dask.distributed Security of a driver connecting to `address`: mutual TLS with the
    CA file, certificate and key for a tls:// address, None for any other address.

    A tls:// address without all three is refused: the scheduler would refuse the driver
    anyway, and Dask's own error names no option. The files with any other address are
    refused too, since they would be ignored and the tasks sent in the clear. The certificate and key are loaded here, so a wrong file is named
    before anything connects. Raises ValueError."""
    # Dask tells a PEM text from a file name by a newline in a str, so a Path goes in as str.
    ca_file, cert, key = (None if f is None else os.fspath(f) for f in (ca_file, cert, key))
    files = dict(zip(TLS_OPTIONS, (ca_file, cert, key)))
    scheme = address.split("://", 1)[0].lower() if "://" in address else "tcp"
    if scheme != "tls":
        given = [o for o, f in files.items() if f]
        if given:
            raise ValueError(
                f"{', '.join(given)} with --scheduler {address}: certificates are for a "
                "tls://HOST:PORT scheduler; over "
                f"{scheme}:// they would be ignored and the tasks sent unencrypted"
            )
        return None
    missing = [o for o, f in files.items() if not f]
    if missing:
        raise ValueError(
            f"--scheduler {address} needs {', '.join(missing)}: the CA that signed the "
            "scheduler's certificate, and this driver's certificate and key, signed by that "
            "CA (docs/campaign.md §6)"
        )
    for option, f in files.items():
        if not Path(f).is_file():
            raise ValueError(f"{option} {f}: no such file")
    import ssl

    from distributed import Security

    security = Security(tls_ca_file=ca_file, tls_client_cert=cert, tls_client_key=key,
                        require_encryption=True)
    try:
        security.get_connection_args("client")
    except (ssl.SSLError, ValueError) as e:
        raise ValueError(f"--tls-ca-file {ca_file}, --tls-cert {cert}, --tls-key {key}: "
                         f"not a PEM CA, certificate and its key: {e}") from None
    return security


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="python -m crf.campaign",
        description="The crf robustness campaign, locally or on a Dask cluster; the files "
        "are byte for byte those of `crf campaign` with the same flags.",
    )
    p.add_argument("--n", type=int, required=True, help="number of random scenarios")
    p.add_argument("--seed", type=int, required=True, help="seed of the scenario draws")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running Dask scheduler (tls://HOST:PORT with the three --tls "
                       "options; tcp://HOST:PORT runs unauthenticated, for one machine only)")
    where.add_argument("--workers", type=int, metavar="K",
                       help="start a local Dask cluster of K worker processes")
    p.add_argument("--duration", type=float, default=DURATION, metavar="SECONDS",
                   help=f"length of each scenario [default: {DURATION}]")
    p.add_argument("--controllers", default=",".join(CONTROLLERS), metavar="LIST",
                   help="controllers, comma-separated [default: all three]")
    p.add_argument("--chunk", type=int, default=CHUNK,
                   help=f"scenarios per task [default: {CHUNK}]")
    tls = p.add_argument_group("TLS", "the driver's side of a tls:// scheduler (all three; "
                               "docs/campaign.md §6)")
    tls.add_argument("--tls-ca-file", metavar="FILE",
                     help="the CA certificate (PEM) that signed the scheduler's and this "
                     "driver's certificates")
    tls.add_argument("--tls-cert", metavar="FILE", help="this driver's certificate (PEM)")
    tls.add_argument("--tls-key", metavar="FILE", help="its private key (PEM)")
    a = p.parse_args(argv)
    tls_files = (a.tls_ca_file, a.tls_cert, a.tls_key)
    security = None
    if a.scheduler:
        try:
            security = tls_security(a.scheduler, *tls_files)
        except ValueError as e:
            p.error(str(e))
    elif any(tls_files):
        p.error("--tls-ca-file, --tls-cert and --tls-key are for --scheduler tls://HOST:PORT")
    if a.workers is not None and a.workers < 1:
        p.error(f"--workers {a.workers}: need at least one worker")
    if not (a.duration > 0 and a.duration != float("inf")):
        p.error(f"--duration {a.duration}: must be a positive number of seconds")
    controllers = a.controllers.split(",")
    for c in controllers:
        if c.lower() not in _lib.ALGORITHMS:
            p.error(f"--controllers: {c!r} is not one of {', '.join(_lib.ALGORITHMS)}")

    start = time.monotonic()
    client = cluster = None
    try:
        if a.scheduler or a.workers:
            from dask.distributed import Client, LocalCluster

            if a.scheduler:
                try:
                    client = Client(a.scheduler, security=security)
                except OSError as e:
                    hint = (" (is --tls-cert signed by the CA the scheduler trusts, and the "
                            "scheduler's by --tls-ca-file?)" if security else "")
                    print(f"crf.campaign: no connection to the scheduler at {a.scheduler}: "
                          f"{e}{hint}", file=sys.stderr)
                    return 1
            else:
                cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1,
                                       host="127.0.0.1", dashboard_address="127.0.0.1:0")
                client = Client(cluster)
        result = run(a.n, a.seed, controllers, a.out, client=client, chunk=a.chunk,
                     duration=a.duration)
    except (CrfVersionError, ValueError, _lib.CrfError) as e:
        print(f"crf.campaign: {e}", file=sys.stderr)
        return 1
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    sys.stdout.write(result["table"])
    total = len(result["run"]) + len(result["skipped"])
    print(
        f"crf.campaign: {a.n} scenarios in {total} chunks: {len(result['skipped'])} on disk, "
        f"{len(result['run'])} run, in {time.monotonic() - start:.1f} s; results in {a.out}",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
