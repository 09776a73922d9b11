"""Roots followed along a parameter: certified continuation through branch points.

:func:`continue_roots` predicts, corrects by Newton and checks each step; where two
roots meet (flutter onset, critical damping, divergence through ``s = 0``) it
re-seeds them from the roots of a small certified disc and keeps their labels.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.exceptions import ConvergenceError
from flexdyn.numerics.contour import roots_in_disc
from flexdyn.numerics.roots import newton

__all__ = ["ContinuationResult", "continue_roots"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.intp]
ComplexFunction = Callable[[ComplexArray], ComplexArray]


def _at(
    f: Callable[[ComplexArray, float], ComplexArray], p: float, z: ComplexArray
) -> ComplexArray:
    return f(z, p)


FunctionAndDerivative = Callable[[ComplexArray, float], tuple[ComplexArray, ComplexArray]]


def _with_derivative(
    fdf: FunctionAndDerivative, p: float, z: ComplexArray
) -> tuple[ComplexArray, ComplexArray]:
    return fdf(z, p)


def _fdf_at(
    fdf: FunctionAndDerivative | None, p: float
) -> Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None:
    return None if fdf is None else functools.partial(_with_derivative, fdf, p)


@dataclass(frozen=True, eq=False)
class ContinuationResult:
    """Roots followed along a parameter.

    Attributes
    ----------
    params : ndarray, shape (n_params,)
    roots : ndarray of complex, shape (n_params, n_roots)
        Column ``k`` continues root ``k``.
    substeps : int
        Parameter steps actually taken (halvings included).
    branch_points : tuple of float
        Parameters of the steps across which two roots met (a double root) and
        were re-seeded from the roots of a small disc.
    mates : ndarray of complex, shape (n_params, n_roots)
        With ``conjugate=True``: where root ``k`` met its own conjugate and both
        became real, the other (smaller) real root, followed from then on; nan
        elsewhere. The pair is an over-critical mode (or a divergent one).
    """

    params: FloatArray
    roots: ComplexArray
    substeps: int
    branch_points: tuple[float, ...]
    mates: ComplexArray | None = None


def _separation(z: ComplexArray, scale: float, conjugate: bool) -> tuple[FloatArray, IntArray]:
    """Distance of each root to its nearest partner, and that partner (``-1``: its own conjugate).

    Exact (all pairs) for up to 64 roots; beyond, among the 4 neighbours on each side in
    order of ``Im z`` (linear memory: many roots are modes ordered by frequency). The
    distance only bounds steps and flags close pairs; a step that jumps branches is
    caught by the backward check of :func:`continue_roots`.
    """
    n = z.size
    if n <= 64:
        d = np.abs(z[:, None] - z[None, :]) + np.diag(np.full(n, np.inf))
        cand = np.broadcast_to(np.arange(n), (n, n))
    else:
        order = np.argsort(z.imag, kind="stable")
        rank = np.empty(n, dtype=np.intp)
        rank[order] = np.arange(n)
        offs = np.array([-4, -3, -2, -1, 1, 2, 3, 4])
        pos = np.clip(rank[:, None] + offs[None, :], 0, n - 1)
        cand = order[pos]
        d = np.abs(z[:, None] - z[cand])
        d = np.where(cand == np.arange(n)[:, None], np.inf, d)
    if conjugate:
        own = np.where(np.abs(z.imag) > 1e-12 * scale, 2 * np.abs(z.imag), np.inf)
        d = np.concatenate([d, own[:, None]], axis=1)
    if d.shape[1] == 0:
        return np.full(n, min(np.inf, scale)), np.zeros(n, dtype=np.intp)
    k = np.argmin(d, axis=1)
    sep = d[np.arange(n), k]
    cols = cand.shape[1]
    partner = np.where(k == cols, -1, cand[np.arange(n), np.minimum(k, cols - 1)])
    return np.minimum(sep, scale), np.asarray(partner, dtype=np.intp)


def _reseed_pair(
    g: ComplexFunction,
    pred: ComplexArray,
    i: int,
    j: int,
    *,
    scale: float,
    h: float,
    conjugate: bool,
    tol: float,
) -> tuple[ComplexArray, complex | None] | None:
    """Both roots of a close pair at the new parameter from a certified disc, or ``None``.

    Returns the new roots and, when a root met its own conjugate and both are now
    real, the other real root (its *mate*).
    """
    zi = pred[i]
    zj = np.conj(zi) if j < 0 else pred[j]
    centre = 0.5 * (zi + zj)
    if j < 0:
        centre = complex(centre.real, 0.0)
    others = np.delete(pred, [i] if j < 0 else [i, j])
    if conjugate:
        others = np.concatenate([others, np.conj(others)])
    dist = float(np.min(np.abs(others - centre), initial=2 * scale))
    radius = min(0.45 * dist, 0.5 * scale)
    if radius <= 2 * abs(zi - centre):
        return None
    try:
        found = roots_in_disc(g, centre, radius)
    except ConvergenceError:
        return None
    if found.size != 2:
        return None
    real_pair = False
    if j < 0:  # a root meets its own conjugate on the real axis
        upper = found[found.imag > 1e-9 * scale]
        real_pair = upper.size == 0
        # two real roots: follow the larger (divergence when it is positive)
        larger = np.array([complex(float(np.max(found.real)), 0.0)])
        new = larger if real_pair else upper[:1]
        mate = complex(float(np.min(found.real)), 0.0) if real_pair else None
        idx = [i]
    else:
        a, b = found
        same = abs(a - zi) + abs(b - zj) <= abs(a - zj) + abs(b - zi)
        new = np.array([a, b] if same else [b, a])
        mate = None
        idx = [i, j]
    gap = float(np.min(np.abs(found[:, None] - found[None, :]) + np.diag([np.inf, np.inf])))
    try:  # polish: quadratic convergence once the pair is resolved
        if gap > 1e-6 * scale:
            new = newton(g, new, tol=tol, max_step=gap / 3, h=h)
            if mate is not None:
                mate = complex(newton(g, np.array([mate]), tol=tol, max_step=gap / 3, h=h)[0])
    except ConvergenceError:
        pass
    if real_pair:  # real roots of a real function stay real
        new = new.real + 0j
        mate = None if mate is None else complex(mate.real, 0.0)
    out = pred.copy()
    out[idx] = new
    return out, mate


def continue_roots(
    f: Callable[[ComplexArray, float], ComplexArray],
    z0: ArrayLike,
    params: ArrayLike,
    *,
    scale: float,
    tol: float = 1e-12,
    max_halvings: int = 40,
    check_back: bool = True,
    conjugate: bool = False,
    fdf: FunctionAndDerivative | None = None,
) -> ContinuationResult:
    """Follow roots of ``f(z, p)`` as ``p`` runs through ``params`` (starting at the roots ``z0``).

    Each step predicts by the secant of the last two steps, corrects by damped
    Newton (a step never longer than a third of the distance to the nearest
    other root), and is accepted only if (i) every root converged, (ii) the
    correction stayed within a third of that distance, and (iii) Newton run
    back from the new roots at the old parameter returns the old roots (no
    jump between branches). Where two roots are close (a branch point: a
    double root, where ``dz/dp`` is infinite), both are re-seeded at the new
    parameter from :func:`roots_in_disc` on a disc that holds that pair and no
    other root (certified by its count of two), and keep their labels by
    nearness to the prediction. Otherwise the step is halved.

    Parameters
    ----------
    f : callable
        ``f(z, p)``, vectorised over ``z``.
    z0 : array_like of complex, shape (n_roots,)
        Roots at ``params[0]``.
    params : array_like, shape (n_params,)
        Monotonic parameter values.
    scale : float
        Typical root spacing (sets Newton's stencil and the branch-point test).
    tol, max_halvings, check_back
        Newton tolerance, step halvings allowed per output step, backward check.
    conjugate : bool
        ``f`` is real on the real axis and the roots are the upper-half-plane
        representatives of conjugate pairs: a root that meets its own conjugate on
        the real axis (critical damping, divergence) is followed onto the real axis,
        taking the larger of the two real roots (the one that destabilises).
    fdf : callable, optional
        ``fdf(z, p) -> (f(z, p), df/dz)``, an exact derivative sharing ``f``'s work: the
        Newton corrections, their backward checks and the mates then take one evaluation
        per iterate instead of five (the same iteration and acceptance rules; a re-seeded
        pair's disc still uses ``f``).

    Returns
    -------
    ContinuationResult

    Raises
    ------
    ConvergenceError
        If a step cannot be completed within ``max_halvings`` halvings.
    """
    p_out = np.asarray(params, dtype=float)
    z = np.array(z0, dtype=complex, ndmin=1)
    out = np.empty((p_out.size, z.size), dtype=complex)
    out[0] = z
    h = 1e-6 * scale
    prev_z, prev_p = None, None
    p = float(p_out[0])
    substeps = 0
    branches: list[float] = []
    mates = np.full(z.size, np.nan + 0j)
    mates_out = np.full((p_out.size, z.size), np.nan + 0j)

    for k in range(1, p_out.size):
        target = float(p_out[k])
        while p != target:
            step = target - p
            sep, partner = _separation(z, scale, conjugate)  # z is fixed while the step halves
            for _ in range(max_halvings):
                p_new = p + step
                if prev_z is not None and prev_p is not None and prev_p != p:
                    pred = z + (z - prev_z) * (step / (p - prev_p))
                else:
                    pred = z.copy()
                g = functools.partial(_at, f, p_new)
                gd = _fdf_at(fdf, p_new)
                try:
                    z_new = newton(g, pred, tol=tol, max_step=sep / 3, h=h, fdf=gd)
                    ok = bool(np.all(np.abs(z_new - pred) <= sep / 3 + 1e-12 * scale))
                    if ok and check_back:
                        back = newton(
                            functools.partial(_at, f, p),
                            z_new,
                            tol=tol,
                            max_step=sep / 3,
                            h=h,
                            fdf=_fdf_at(fdf, p),
                        )
                        ok = bool(np.all(np.abs(back - z) <= 1e-6 * sep + 1e-9 * scale))
                except ConvergenceError:
                    ok = False
                if ok:
                    new_mates = _follow_mates(g, mates, z_new, tol=tol, h=h, fdf=gd)
                    if new_mates is not None:
                        break
                i = int(np.argmin(sep))
                if sep[i] < 0.3 * scale:  # a close pair: re-seed it from a certified disc
                    reseed = _reseed_pair(
                        g,
                        pred,
                        i,
                        int(partner[i]),
                        scale=scale,
                        h=h,
                        conjugate=conjugate,
                        tol=tol,
                    )
                    if reseed is not None:
                        seeded, mate = reseed
                        rest = np.ones(z.size, dtype=bool)
                        rest[[i] if partner[i] < 0 else [i, int(partner[i])]] = False
                        try:
                            if np.any(rest):
                                seeded[rest] = newton(
                                    g, pred[rest], tol=tol, max_step=sep[rest] / 3, h=h, fdf=gd
                                )
                            z_new = seeded
                            new_mates = _follow_mates(g, mates, z_new, tol=tol, h=h, fdf=gd)
                            if new_mates is not None:
                                if mate is not None:
                                    new_mates[i] = mate
                                branches.append(p_new)
                                break
                        except ConvergenceError:
                            pass
                step *= 0.5
            else:
                raise ConvergenceError(
                    f"root continuation stalled at parameter {p:.6g} (target {target:.6g}): "
                    f"roots near {z.round(6).tolist()[:4]}"
                )
            prev_z, prev_p = z, p
            z, p, mates = z_new, p_new, new_mates
            substeps += 1
        out[k] = z
        mates_out[k] = mates
    return ContinuationResult(
        params=p_out,
        roots=out,
        substeps=substeps,
        branch_points=tuple(sorted(set(branches))),
        mates=mates_out,
    )


def _follow_mates(
    g: ComplexFunction,
    mates: ComplexArray,
    z: ComplexArray,
    *,
    tol: float,
    h: float,
    fdf: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None = None,
) -> ComplexArray | None:
    """The mates (second real roots) polished at the new parameter; ``None`` if one is lost."""
    have = np.isfinite(mates)
    out = mates.copy()
    if not np.any(have):
        return out
    cap = np.abs(mates[have] - z[have]) / 3
    try:
        new = newton(g, mates[have], tol=tol, max_step=cap, h=h, fdf=fdf)
    except ConvergenceError:
        return None
    if np.any(np.abs(new - mates[have]) > cap + 1e-12):
        return None
    out[have] = new.real + 0j
    return out
