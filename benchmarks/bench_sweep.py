"""Sweep throughput: 2 local workers against 1, on the embedded study and on a larger one.

The peer of 2 workers is 1 worker (same study, same chunks, same process start-up,
alternating runs, median of 3); the rows print cases per second per worker. A plain
per-case Python loop over the same evaluator and a 2-worker Dask LocalCluster are
information.

    python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import replace

from _common import Row, alternate

from flexdyn import load_study, run_sweep


def _timed_sweep(study, **kw) -> None:
    with tempfile.TemporaryDirectory() as d:
        run_sweep(study, d, **kw)


def main() -> list[Row]:
    base, _ = load_study()
    rows = []
    for label, study in (
        ("embedded study", base),
        ("300,000 cases", replace(base, n_samples=100_000, chunk_size=25_000)),
    ):
        med, _ = alternate(
            3,
            two=lambda study=study: _timed_sweep(study, workers=2),
            one=lambda study=study: _timed_sweep(study, workers=1),
        )
        per_worker = study.n_cases / med["two"] / 2
        rows.append(
            Row(
                f"sweep, 2 workers vs 1, {label}",
                "1 worker",
                med["two"],
                med["one"],
                1.7,
                f"{study.n_cases:,} cases in {study.n_chunks} chunks; "
                f"{study.n_cases / med['one']:,.0f} cases/s on 1 worker, "
                f"{per_worker:,.0f} cases/s per worker on 2",
            )
        )
        print(rows[-1].line())
    study = replace(base, n_samples=100_000, chunk_size=25_000)
    cols = study.draw(0)
    n_loop = 2000
    t0 = time.perf_counter()
    for i in range(n_loop):  # one case at a time
        study.evaluator({k: v[i : i + 1] for k, v in cols.items()})
    loop_rate = n_loop / (time.perf_counter() - t0)
    print(f"  (info) per-case Python loop over the same evaluator: {loop_rate:,.0f} cases/s")
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        print("  dask.distributed not installed: pip install 'flexdyn[distributed]'")
        return rows
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        _timed_sweep(replace(study, n_samples=1000), scheduler=client)  # warm the workers
        t0 = time.perf_counter()
        _timed_sweep(study, scheduler=client)
        rate = study.n_cases / (time.perf_counter() - t0)
    print(f"  (info) 2-worker Dask LocalCluster, 300,000 cases: {rate:,.0f} cases/s")
    return rows


if __name__ == "__main__":
    main()
