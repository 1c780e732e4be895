"""Shared by test_campaign_py.py and test_dask.py: the native campaign to compare against,
the byte-for-byte comparison, a libcrf of another version, and Dask processes on loopback."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CRF = ROOT / "target" / "release" / "crf"
# The files crf campaign writes; DIR/chunks/ is the Python runner's own.
OUTPUTS = ("campaign.csv", "summary.csv", "summary.md")


def native_campaign(out, n, seed, duration):
    subprocess.run([str(CRF), "campaign", "--n", str(n), "--seed", str(seed), "--duration",
                    str(duration), "--out", str(out)], check=True, capture_output=True,
                   timeout=300)
    return Path(out)


def files(d):
    """Every file crf campaign writes, relative path -> bytes."""
    d = Path(d)
    got = {f: (d / f).read_bytes() for f in OUTPUTS}
    for p in sorted((d / "failures").glob("*")):
        got[f"failures/{p.name}"] = p.read_bytes()
    return got


def assert_same_files(native, other):
    a, b = files(native), files(other)
    assert sorted(a) == sorted(b), f"{sorted(set(a) ^ set(b))}"
    for name in a:
        assert a[name] == b[name], f"{name} differs"
    assert any(k.startswith("failures/") for k in a), "the comparison should cover failures/"


def other_version_library(tmp):
    """A copy of the installed libcrf whose crf_version() says 9.9.9: a worker's wrong build."""
    import crf._lib

    data = crf._lib.path().read_bytes()
    version = crf.__version__.encode() + b"\0"
    assert data.count(version) == 1, "the version string is not where the patch expects it"
    other = b"9.9.9\0"
    assert len(other) == len(version)
    lib = Path(tmp) / "libcrf.so"
    lib.write_bytes(data.replace(version, other))
    return lib


class Cluster:
    """A `dask scheduler` and `dask worker` processes, as separate machines would run them,
    on 127.0.0.1 only, each worker one process with one thread and no nanny (so SIGKILL ends
    it for good). Workers die by themselves if the scheduler goes (--death-timeout)."""

    def __init__(self, tmp, workers=2, worker_env=None, timeout=60, tls=None):
        self.tmp = Path(tmp)
        self.file = self.tmp / "scheduler.json"
        self.procs = []
        # tls: {"ca": CA file, role: (certificate, key)} for the roles scheduler, worker and
        # client: each process gets the documented --tls-* options, and this object's own
        # clients the client's pair.
        self.tls = tls
        self.security = None
        if tls:
            from dask.distributed import Security

            self.security = Security(tls_ca_file=str(tls["ca"]),
                                     tls_client_cert=str(tls["client"][0]),
                                     tls_client_key=str(tls["client"][1]),
                                     require_encryption=True)
        self.scheduler = self._start("distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                     "--port", "0", "--no-dashboard", "--scheduler-file",
                                     str(self.file), *self._tls_args("scheduler"))
        deadline = time.monotonic() + timeout
        while not self.file.exists():
            assert time.monotonic() < deadline, "the scheduler did not start"
            time.sleep(0.1)
        self.address = json.loads(self.file.read_text())["address"]
        self.workers = [self.add_worker(worker_env) for _ in range(workers)]
        self.wait_for(workers, timeout)

    def _tls_args(self, role):
        if not self.tls:
            return ()
        cert, key = self.tls[role]
        return ("--tls-ca-file", str(self.tls["ca"]), "--tls-cert", str(cert), "--tls-key",
                str(key))

    def _start(self, module, *args, env=None):
        log = open(self.tmp / f"{module.rsplit('.', 1)[-1]}-{len(self.procs)}.log", "w")
        p = subprocess.Popen([sys.executable, "-m", module, *args], stdout=log,
                             stderr=subprocess.STDOUT, env={**os.environ, **(env or {})},
                             start_new_session=True)
        self.procs.append(p)
        return p

    def add_worker(self, env=None):
        return self._start("distributed.cli.dask_worker", self.address, "--host", "127.0.0.1",
                           "--nthreads", "1", "--no-nanny", "--no-dashboard",
                           "--death-timeout", "30", *self._tls_args("worker"), env=env)

    def wait_for(self, count, timeout=60):
        from dask.distributed import Client

        with Client(self.address, timeout=timeout, security=self.security) as c:
            c.wait_for_workers(count, timeout=timeout)

    def close(self):
        """Shuts the cluster down through the scheduler (workers first), then ends any
        process still there."""
        from dask.distributed import Client

        if self.scheduler.poll() is None:
            try:
                with Client(self.address, timeout=10, security=self.security) as c:
                    c.shutdown()
            except OSError:
                pass
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def scheduler_log(self):
        return (self.tmp / "dask_scheduler-0.log").read_text()

    def log(self):
        return "\n".join((p.read_text()[-2000:]) for p in sorted(self.tmp.glob("*.log")))


def campaign_cli(out, n, seed, duration, *extra, timeout=300, env=None):
    """python -m crf.campaign as a user runs it (a separate driver process); env: variables
    set on top of this process's."""
    return subprocess.Popen(
        [sys.executable, "-m", "crf.campaign", "--n", str(n), "--seed", str(seed),
         "--duration", str(duration), "--out", str(out), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT,
        env={**os.environ, **(env or {})})


def chunk_files(out):
    return sorted((Path(out) / "chunks").glob("[0-9]*.csv"))


def wait_for_chunks(out, count, proc, timeout=120):
    deadline = time.monotonic() + timeout
    while len(chunk_files(out)) < count:
        assert proc.poll() is None, f"the driver ended early: {proc.communicate()}"
        assert time.monotonic() < deadline, "no chunks in time"
        time.sleep(0.02)
