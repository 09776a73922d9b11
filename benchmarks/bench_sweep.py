"""Sweep throughput: cases per second in batched chunks (1 and 2 local workers, a 2-worker Dask
LocalCluster) against a plain per-case Python loop over the same evaluator.

    python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import replace

from flexdyn.app.study_file import load_study
from flexdyn.sweep.run import run_sweep


def main() -> None:
    base, _ = load_study()
    study = replace(base, n_samples=100_000, chunk_size=25_000)  # 300,000 cases, 12 chunks
    rates = {}
    for label, kw in (("1 local worker", {"workers": 1}), ("2 local workers", {"workers": 2})):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            run_sweep(study, d, **kw)
            rates[label] = study.n_cases / (time.perf_counter() - t0)
    try:
        from dask.distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
                Client(cluster) as client, tempfile.TemporaryDirectory() as d:
            run_sweep(replace(study, n_samples=1000), tempfile.mkdtemp(), scheduler=client)  # warm the workers
            t0 = time.perf_counter()
            run_sweep(study, d, scheduler=client)
            rates["2-worker Dask LocalCluster"] = study.n_cases / (time.perf_counter() - t0)
    except ImportError:
        print("dask.distributed not installed: pip install 'flexdyn[distributed]'")
    cols = study.draw(0)
    n_loop = 2000
    t0 = time.perf_counter()
    for i in range(n_loop):  # the peer: one case at a time
        study.evaluator({k: v[i : i + 1] for k, v in cols.items()})
    loop_rate = n_loop / (time.perf_counter() - t0)
    print(f"study: {study.n_cases:,} cases in {study.n_chunks} chunks of {study.chunk_size:,}")
    print(f"  per-case Python loop:           {loop_rate:12,.0f} cases/s")
    for label, r in rates.items():
        print(f"  {label:<31} {r:12,.0f} cases/s  ({r / loop_rate:6.0f} x the loop)")


if __name__ == "__main__":
    main()
