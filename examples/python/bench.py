"""Times the Python package against the native CLI, in the same go.

    python examples/python/bench.py [--native target/fast/sosmc] [--rounds 3] [--runs 30]
                                    [--batch 1000] [--dask 1000]

Per round: ``sosmc.run`` of the paper's scenario (median and min over --runs
after 3 warm-ups, as ``sosmc bench`` does, the same scenario built once), then
``sosmc bench --runs N`` of the native binary when --native is given. Rounds
alternate so that a load change on a shared machine hits both. Then, once:
``sosmc.batch`` of --batch copies of the paper's scenario on all cores, and a
Monte Carlo of --dask runs on a 2-worker ``LocalCluster`` (dask.distributed),
start-up included (0 skips either).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import re
import statistics
import subprocess
import sys
import time

import sosmc


def py_run(runs: int) -> tuple[float, float]:
    sc = sosmc.paper()
    for _ in range(3):
        sosmc.run(sc)
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter()
        sosmc.run(sc)
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts), min(ts)


def native_run(exe: str, runs: int) -> tuple[float, float]:
    out = subprocess.run([exe, "bench", "--runs", str(runs)], check=True, capture_output=True, text=True).stdout
    m = re.search(r"median ([0-9.]+) ms, min ([0-9.]+) ms", out)
    if not m:
        raise SystemExit(f"cannot read `{exe} bench`'s output:\n{out}")
    return float(m.group(1)), float(m.group(2))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--native", help="the sosmc binary to compare with (build: cargo build --profile fast -p sosmc-cli)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--dask", type=int, default=1000)
    a = ap.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    rows = []
    for k in range(a.rounds):
        p = py_run(a.runs)
        n = native_run(a.native, a.runs) if a.native else None
        rows.append((p, n))
        line = f"round {k + 1}: python median {p[0]:.2f} ms (min {p[1]:.2f})"
        if n:
            line += f", native median {n[0]:.2f} ms (min {n[1]:.2f}), ratio of medians {p[0] / n[0]:.3f}, of mins {p[1] / n[1]:.3f}"
        print(line, flush=True)
    if a.batch:
        sc = sosmc.paper()
        scs = [sc] * a.batch
        t0 = time.perf_counter()
        st = sosmc.batch(scs)
        dt = time.perf_counter() - t0
        print(f"sosmc.batch of {len(st)} runs: {dt:.2f} s on {sosmc._sosmc.default_threads()} threads", flush=True)
    if a.dask:
        t0 = time.perf_counter()
        from dask.distributed import Client, LocalCluster

        sosmc_dask = importlib.import_module("sosmc.dask")

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(
            cluster
        ) as client:
            t1 = time.perf_counter()
            st = sosmc_dask.montecarlo(client, runs=a.dask, spread=10, seed=1)
            t2 = time.perf_counter()
        t3 = time.perf_counter()
        print(
            f"sosmc.dask.montecarlo of {len(st)} runs on a 2-worker LocalCluster: {t3 - t0:.2f} s in all "
            f"(start-up {t1 - t0:.2f} s, study {t2 - t1:.2f} s, shut-down {t3 - t2:.2f} s)"
        )
    print(json.dumps({"rounds": rows, "load_end": os.getloadavg()[0]}))


if __name__ == "__main__":
    sys.exit(main())
