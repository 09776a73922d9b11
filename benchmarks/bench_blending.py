"""Processing functions for 10^6 random 3-gyro layouts: one batched call vs a per-layout loop.

Both sides produce the weights (first row of the inverse of [1 | slopes]) for
the same layouts in the same process. The batched side also screens every
layout for singularity and computes the noise gain (the loop does neither);
the exact 2-norm condition numbers, computed on demand, are timed separately.

    python benchmarks/bench_blending.py [--n 1000000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from flexdyn import slope_matrix
from flexdyn.sensing.processing import gyro_processing


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="number of layouts")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(2026)
    psi = rng.uniform(-0.2, 0.2, size=(args.n, 3, 2))
    h = slope_matrix(psi)  # the loop gets its matrices for free

    runs = []
    for _ in range(3):  # the first run also pays the first touch of fresh memory
        t0 = time.perf_counter()
        pf = gyro_processing(psi, on_singular="nan")
        runs.append(time.perf_counter() - t0)
    cold, batched = runs[0], min(runs)

    t0 = time.perf_counter()
    loop_w = np.empty((args.n, 3))
    for i in range(args.n):
        loop_w[i] = np.linalg.inv(h[i])[0]
    loop = time.perf_counter() - t0

    t0 = time.perf_counter()
    cond = pf.condition_number
    t_cond = time.perf_counter() - t0
    ok = ~np.isnan(pf.weights[:, 0])
    err = float(np.max(np.abs(pf.weights[ok] - loop_w[ok]) / np.maximum(1, np.abs(loop_w[ok]))))
    print(f"layouts: {args.n:,} (rejected as singular: {int((~ok).sum())})")
    print(f"batched gyro_processing, best of 3:         {batched:8.3f} s (first run {cold:.3f} s)")
    print(f"python loop of numpy.linalg.inv:            {loop:8.3f} s")
    print(f"ratio loop/batched:                         {loop / batched:8.1f} x")
    print(f"exact 2-norm condition numbers (lazy):      {t_cond:8.3f} s")
    print(f"median condition number:                    {np.median(cond):8.3g}")
    print(f"max relative difference of the weights:     {err:.2e}")
    print(f"ratio loop/first batched run:               {loop / cold:8.1f} x")
    return {"batched_s": batched, "loop_s": loop, "ratio": loop / batched}


if __name__ == "__main__":
    main()
