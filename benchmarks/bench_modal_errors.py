"""Monte Carlo of slope errors: one batched ``monte_carlo`` call against its peers.

10^6 random +-50 % slope-error sets, same samples, same outputs kept (the bound
``max_j |dphi_pj|`` per sample), median of 5 alternating runs for the batched peer:

- the fairest peer: batched ``numpy.linalg.inv`` of the ``(10^6, 3, 3)`` stack of assumed
  slope matrices, then the display errors by ``einsum`` (what a NumPy user writes);
- a per-sample Python loop of ``numpy.linalg.inv`` (information: the MATLAB-style script),
  timed on a tenth of the samples and scaled.

    python benchmarks/bench_modal_errors.py [--samples 1000000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import Row, alternate

from flexdyn import load_vehicle, monte_carlo


def main(argv: list[str] | None = None) -> list[Row]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    args = parser.parse_args(argv)
    v = load_vehicle("booster")
    psi = v.modes.slopes_at(np.asarray(v.stations_m))
    nose = v.modes.slopes_at(v.nose_station_m)
    errors = monte_carlo(
        psi, nose, n_samples=args.samples, spread=0.5, seed=1, keep_samples=True
    ).errors
    assert errors is not None

    def batched_numpy() -> np.ndarray:
        h = np.concatenate([np.ones((args.samples, 3, 1)), psi * (1 + errors)], axis=2)
        p_hat = np.linalg.inv(h)[:, 0, :]
        return np.max(np.abs(np.einsum("ki,ij->kj", p_hat, psi) / nose), axis=1)

    med, last = alternate(
        5,
        flexdyn=lambda: monte_carlo(psi, nose, n_samples=args.samples, spread=0.5, seed=1),
        numpy=batched_numpy,
    )
    n_loop = max(1, args.samples // 10)
    t0 = time.perf_counter()
    bound = np.empty(n_loop)
    ones = np.ones((3, 1))
    for k in range(n_loop):
        p_hat = np.linalg.inv(np.hstack([ones, psi * (1 + errors[k])]))[0]
        bound[k] = np.max(np.abs((p_hat @ psi) / nose))
    loop = (time.perf_counter() - t0) * args.samples / n_loop
    ours = last["flexdyn"].bound
    diff = float(np.nanmax(np.abs(last["numpy"] - ours) / np.maximum(ours, 1e-300)))
    rows = [
        Row(
            "Monte Carlo, 10^6 slope-error sets",
            "batched numpy.linalg.inv",
            med["flexdyn"],
            med["numpy"],
            None,
            f"bounds agree to {diff:.1e}",
        ),
        Row(
            "Monte Carlo, 10^6 slope-error sets",
            "per-sample numpy.linalg.inv loop (info)",
            med["flexdyn"],
            loop,
            None,
            f"loop timed on {n_loop:,} samples and scaled",
        ),
    ]
    for r in rows:
        print(r.line())
    return rows


if __name__ == "__main__":
    main()
