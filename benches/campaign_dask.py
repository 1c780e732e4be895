"""Throughput of the campaign: `crf campaign --jobs K` against `crf.campaign.run` on a Dask
LocalCluster of K worker processes, K = 1 and 2, interleaved (A B A B) so that load from
other work on the machine falls on both alike (docs/campaign.md §7; `make bench-campaign`).

Each Dask run is timed from submitting the first chunk to summary.md on disk, on a cluster
started beforehand (a real cluster outlives one campaign); each output is checked byte for
byte against the native one. Prints per mode the median wall time, scenarios/s and the ratio
to the native run on the same cores, and the CPU seconds each used (native: the process;
Dask: the workers, plus the driver process, which holds LocalCluster's scheduler): on a
machine shared with other work the wall-clock ratio is noisy, the CPU ratio much less so.
"""

import argparse
import resource
import filecmp
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from dask.distributed import Client, LocalCluster

from crf import campaign

ROOT = Path(__file__).resolve().parent.parent
CRF = ROOT / "target" / "release" / "crf"


def _worker_cpu():
    import psutil

    t = psutil.Process().cpu_times()
    return t.user + t.system


def cpu_of(client):
    """CPU seconds so far of the workers, and of this process (driver and scheduler)."""
    return sum(client.run(_worker_cpu).values()), time.process_time()


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def same(a, b):
    for f in ("campaign.csv", "summary.csv", "summary.md"):
        if not filecmp.cmp(a / f, b / f, shallow=False):
            raise SystemExit(f"{f} differs between {a} and {b}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=48)
    p.add_argument("--seed", type=int, default=42)
    p.add_argument("--chunk", type=int, default=campaign.CHUNK)
    p.add_argument("--duration", type=float, default=campaign.DURATION)
    p.add_argument("--repeat", type=int, default=2)
    a = p.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="crf-bench-campaign-"))
    clusters = {k: LocalCluster(n_workers=k, threads_per_worker=1, host="127.0.0.1",
                                dashboard_address="127.0.0.1:0") for k in (1, 2)}
    clients = {k: Client(c) for k, c in clusters.items()}
    times, cpus = {}, {}
    reference = None
    try:
        for rep in range(a.repeat):
            for k in (1, 2):
                for mode in ("native", "dask"):
                    out = tmp / f"{mode}-{k}-{rep}"
                    t = time.perf_counter()
                    c = (children_cpu(), 0.0) if mode == "native" else cpu_of(clients[k])
                    if mode == "native":
                        subprocess.run([str(CRF), "campaign", "--n", str(a.n), "--seed",
                                        str(a.seed), "--duration", str(a.duration), "--jobs",
                                        str(k), "--out", str(out)], check=True,
                                       capture_output=True)
                    else:
                        campaign.run(a.n, a.seed, out=out, client=clients[k], chunk=a.chunk,
                                     duration=a.duration)
                    dt = time.perf_counter() - t
                    c1 = (children_cpu(), 0.0) if mode == "native" else cpu_of(clients[k])
                    work, driver = c1[0] - c[0], c1[1] - c[1]
                    dc = work + driver
                    times.setdefault((mode, k), []).append(dt)
                    cpus.setdefault((mode, k), []).append(dc)
                    cpus.setdefault((mode, k, "work"), []).append(work)
                    reference = reference or out
                    same(reference, out)
                    print(f"round {rep + 1}: {mode} K={k}: {dt:.2f} s wall, {dc:.2f} s CPU "
                          f"({work:.2f} s in the runner or its workers)", flush=True)
    finally:
        for c in clients.values():
            c.close()
        for c in clusters.values():
            c.close()
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"\nN = {a.n} scenarios x 3 controllers x {a.duration} s, chunk {a.chunk} "
          f"scenarios, median of {a.repeat}:")
    print("| workers | crf campaign (scen/s) | Dask (scen/s) | Dask / native wall "
          "| native CPU (s) | Dask CPU (s) | Dask / native CPU | Dask workers' CPU / native |")
    print("|---|---|---|---|---|---|---|---|")
    for k in (1, 2):
        nat, dsk = (statistics.median(times[(m, k)]) for m in ("native", "dask"))
        cn, cd = (statistics.median(cpus[(m, k)]) for m in ("native", "dask"))
        cw = statistics.median(cpus[("dask", k, "work")])
        print(f"| {k} | {a.n / nat:.3f} | {a.n / dsk:.3f} | {dsk / nat:.3f} | {cn:.1f} "
              f"| {cd:.1f} | {cd / cn:.3f} | {cw / cn:.3f} |")
    # CPU per scenario: what a dedicated core spends, whatever else shares the host.
    per = statistics.median(cpus[("native", 1)]) / a.n
    hours = per * 1e6 / 3600
    print(f"\none scenario (3 controllers) on one core: {per:.3f} CPU s; N = 1e6: {hours:.0f} "
          f"core-hours, so {hours:.0f} workers for one hour, {hours / 0.9:.0f} with 10 % "
          "overhead")


if __name__ == "__main__":
    main()
