"""Time to the certified robust margin against a brute-force eigenvalue grid and Monte Carlo,
all three run in full, side by side in one process (nothing extrapolated).

The jobs (issue 28, item 7): the robust stability margin of the embedded ``booster_flight``
at 80 s over two uncertain parameters: ``flight.attitude_gain`` +-30 % with
``flight.normal_force`` +-10 %, and with the first bending frequency ``flight.frequencies[1]``
+-5 % (a 0.7 %-damped mode's frequency in the box: the certificate between frequency points
is the convex hull of ``control/robust/cover.py``).

- flexdyn: :func:`flexdyn.control.robust.robust_margin` -- the D-G bound with the frequency
  guarantee (certified lower bound), the destabilising point verified by eigenvalues (upper);
- brute force, the same resolution: the normalised box ``[-K, K]^2`` (``K`` 5 % past the
  verified upper bound) on a square grid whose spacing is the mu bracket's own width
  (``gap x margin``, at least 1 %), every point's closed-loop eigenvalues of the directly built
  loop, shell by shell outward until the first shell with an unstable point: its margin is
  known to one spacing, and it proves nothing between its points;
- Monte Carlo, stated confidence: ``N = ceil(ln 0.05 / ln(1 - p))`` uniform samples of the box
  scaled by the certified lower bound, ``p = 0.2 %``: none unstable means 95 % confidence that
  the unstable fraction of that box is below ``p`` (the certificate says it is 0).

Wall and CPU (``time.process_time``) times are printed; the row's ratio is of CPU times (the
machine is shared). Goal: the certificate costs less than either peer (ratio >= 1).

    python benchmarks/bench_robust.py
"""

from __future__ import annotations

import os
import time

import numpy as np
from _common import Row

from flexdyn import load_vehicle
from flexdyn.app.vehicle.load import embedded_path
from flexdyn.control.launch.schedule import frozen_points
from flexdyn.control.robust import UncertainSpec, robust_margin
from flexdyn.control.robust.lft import direct_loop

P_MC = 0.002  # the Monte Carlo's unstable fraction, at 95 % confidence


def _timed(fn):  # type: ignore[no-untyped-def]
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


JOBS = {
    "gain and normal force": ("flight.normal_force", 10.0),
    "gain and bending-1 frequency": ("flight.frequencies[1]", 5.0),
}


def main(argv: list[str] | None = None) -> list[Row]:
    rows: list[Row] = []
    for name, (key, pct) in JOBS.items():
        print(f"  {name}:")
        rows += _job(name, [UncertainSpec("flight.attitude_gain", 30), UncertainSpec(key, pct)])
    return rows


def _job(name: str, specs: list[UncertainSpec]) -> list[Row]:
    v = load_vehicle(embedded_path("booster_flight")).launch
    pt = frozen_points(v.schedule, [80.0])[0]
    w = v.weights(pt)
    load = os.getloadavg()[0]

    m, wall_mu, cpu_mu = _timed(lambda: robust_margin(v, pt, specs, worst_case=False))
    print(
        f"  mu: margin in [{m.lower:.4g}, {m.upper:.4g}] (gap {100 * m.gap:.2f} %), verified "
        f"{m.verified}, lower certified between frequencies {m.search.guaranteed}: "
        f"{wall_mu:.2f} s wall, {cpu_mu:.2f} s CPU (load {load:.1f})"
    )
    params = m.params

    def stable(d: tuple[float, float]) -> bool:
        vals = {p.key: p.value(float(x)) for p, x in zip(params, d, strict=True)}
        return direct_loop(v, pt, vals, w).is_stable()

    spacing = max(m.gap, 0.01) * m.lower
    k_top = 1.05 * m.upper

    def grid() -> tuple[float, int]:
        n_half = int(np.ceil(k_top / spacing))
        count = 0
        for r in range(1, n_half + 1):  # shell r: max(|i|, |j|) = r, |d|_inf = r spacing
            shell = [
                (i, j)
                for i in range(-r, r + 1)
                for j in range(-r, r + 1)
                if max(abs(i), abs(j)) == r
            ]
            for i, j in shell:
                count += 1
                if not stable((i * spacing, j * spacing)):
                    return r * spacing, count
        return float("inf"), count

    (k_grid, n_grid), wall_grid, cpu_grid = _timed(grid)
    print(
        f"  brute force: spacing {spacing:.3g} (the bracket's width), {n_grid} loops to the "
        f"first unstable shell at |d| = {k_grid:.4g} (in the bracket: "
        f"{m.lower - spacing <= k_grid <= m.upper + spacing}): {wall_grid:.2f} s wall, "
        f"{cpu_grid:.2f} s CPU"
    )
    n_mc = int(np.ceil(np.log(0.05) / np.log(1 - P_MC)))
    rng = np.random.default_rng(0)
    pts = rng.uniform(-m.lower, m.lower, (n_mc, 2))

    def monte_carlo() -> int:
        return sum(not stable((float(a), float(b))) for a, b in pts)

    bad, wall_mc, cpu_mc = _timed(monte_carlo)
    print(
        f"  Monte Carlo: {n_mc} samples in the certified box (95 % confidence that the unstable "
        f"fraction is < {100 * P_MC:g} %), {bad} unstable: {wall_mc:.2f} s wall, {cpu_mc:.2f} s CPU"
    )
    job = f"robust margin, {name} (CPU)"
    return [
        Row(
            job,
            "brute-force grid, same resolution",
            cpu_mu,
            cpu_grid,
            1.0,
            f"{n_grid} eigenvalue loops; proves nothing between points",
        ),
        Row(
            job,
            f"Monte Carlo, 95 % < {100 * P_MC:g} %",
            cpu_mu,
            cpu_mc,
            1.0,
            f"{n_mc} samples, {bad} unstable",
        ),
    ]


if __name__ == "__main__":
    for r in main():
        print(r.line())
