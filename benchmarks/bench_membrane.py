"""Exact membrane-array responses and modes against python-control and cxroots, side by side.

1. ``I_e(j omega)`` at 10^6 frequencies: the exact closed form (vectorised) versus
   python-control evaluating a 20-mode truncated model (``StateSpace``, modal form)
   at the same points.
2. The first 1,000 constrained and 1,000 unconstrained modes (bracketed, refined,
   certified by argument-principle counts, gains by contour integrals) versus
   cxroots finding the first 20 constrained modes in a rectangle: time per root.

    python benchmarks/bench_membrane.py
"""

from __future__ import annotations

import math
import time

import numpy as np

from flexdyn.app.vehicle import embedded_path, load_vehicle


def main() -> None:
    sc = load_vehicle(embedded_path("hermes")).require_arrays().spacecraft("A")
    c20 = sc.modes("constrained", n=20)
    model = sc.truncated_inertance(c20, 20)
    w = np.linspace(1e-3, 50.0, 1_000_000)
    sc.inertance(1j * w[:10])
    t0 = time.perf_counter()
    exact = sc.inertance(1j * w)
    t_exact = time.perf_counter() - t0
    t0 = time.perf_counter()
    approx = model(1j * w)
    t_pc = time.perf_counter() - t0
    print(f"frequency response at {w.size:,} points:")
    print(f"  flexdyn exact closed form:           {t_exact:8.3f} s")
    print(f"  python-control, 20-mode StateSpace:  {t_pc:8.3f} s")
    print(f"  ratio python-control / flexdyn:      {t_pc / t_exact:8.1f} x")
    rel = np.abs(np.ravel(approx) - exact) / np.abs(exact)
    print(f"  (the truncated model's median relative error over 0-50 rad/s: {np.median(rel):.1e})")

    t0 = time.perf_counter()
    c = sc.modes("constrained", n=1000)
    u = sc.modes("unconstrained", n=1000)
    t_ours = time.perf_counter() - t0
    print(
        f"first 1,000 C-modes and 1,000 U-modes with gains, certified "
        f"({c.certified and u.certified}): {t_ours:.2f} s = {t_ours / 2000 * 1e3:.2f} ms per root"
    )
    try:
        import cxroots
    except ImportError:
        print("cxroots not installed (pip install cxroots): comparison skipped")
        return
    spacing = math.pi / sc.transit_time_s
    top = c.omega_rad_s[19] + 0.5 * spacing
    # asymmetric in Re s: every root lies on Re s = 0, and cxroots fails when one of its
    # subdivision lines passes through a root
    # and inside |Re a l s| < 1, where the mode function is evaluated unscaled (analytic)
    for re_lo, re_hi in ((-0.27, 0.21), (-0.19, 0.23)):
        rect = cxroots.Rectangle([re_lo * spacing, re_hi * spacing], [0.5 * c.omega_rad_s[0], top])
        t0 = time.perf_counter()
        try:
            found = rect.roots(lambda s: sc.pole_function(np.asarray(s, dtype=complex)))
        except RuntimeError as exc:
            print(f"cxroots failed on {rect}: {str(exc).splitlines()[0]}")
            continue
        t_cx = time.perf_counter() - t0
        n_cx = len(found.roots)
        got = np.sort(np.abs(np.array(found.roots)))
        match = np.max(np.abs(got - c.omega_rad_s[:n_cx])) if n_cx else np.nan
        print(
            f"cxroots, first 20 C-modes in a rectangle: {n_cx} roots in {t_cx:.2f} s = "
            f"{t_cx / max(n_cx, 1):.3f} s per root (max difference to flexdyn {match:.1e} rad/s)"
        )
        print(f"time per root, cxroots / flexdyn: {(t_cx / max(n_cx, 1)) / (t_ours / 2000):.0f} x")
        break


if __name__ == "__main__":
    main()
