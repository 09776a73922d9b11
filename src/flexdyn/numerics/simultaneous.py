"""Newton on groups of close roots all at once (the Ehrlich-Aberth correction).

:func:`flexdyn.numerics.roots.newton_deflated` finds a group's roots one after the other,
each with the ones already found divided out, so a group of ``k`` close roots costs ``k``
rounds of iterations. Here every root of every group moves in the same iteration, each
on ``g_i(z) = f(z) / prod_{j in its group, j != i} (z - z_j)`` with the others' current
iterates divided out: the step is ``N / (1 - N sum_j 1 / (z_i - z_j))``, ``N = f / f'``
(Ehrlich-Aberth), which keeps the group's roots apart as deflation does and converges
cubically to simple roots. One evaluation of ``f`` and ``f'`` per iteration serves every
root.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.exceptions import ConvergenceError

__all__ = ["newton_simultaneous"]

ComplexArray = NDArray[np.complex128]


def newton_simultaneous(
    fdf: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]],
    z0: ArrayLike,
    group: ArrayLike,
    *,
    tol: float = 1e-13,
    max_iter: int = 60,
    max_step: float | ArrayLike = np.inf,
) -> ComplexArray:
    """Every root from its start at once, each group's others divided out (Ehrlich-Aberth).

    Parameters
    ----------
    fdf : callable
        ``z -> (f(z), f'(z))``, vectorised.
    z0 : array_like of complex, shape (k,)
        Starting points.
    group : array_like of int, shape (k,)
        The group of each start (roots of one group repel one another; a group of one is
        plain Newton).
    tol : float
        A root is converged when its step is below ``tol * max(1, |z|)`` (then it stays, and
        still repels its group).
    max_iter : int
        Iterations at most.
    max_step : float or array_like
        Largest step of each root per iteration (the step is scaled down to it).

    Returns
    -------
    ndarray of complex, shape (k,)

    Raises
    ------
    ConvergenceError
        If some root did not converge (or its function stopped being finite).

    Examples
    --------
    Both roots of ``z^2 - 1`` from two nearby starts in one group:

    >>> fdf = lambda z: (z**2 - 1, 2 * z)
    >>> newton_simultaneous(fdf, [0.9 + 0.1j, 0.8 - 0.1j], [0, 0]).round(12).tolist()
    [(1+0j), (-1+0j)]
    """
    z = np.array(z0, dtype=complex, ndmin=1)
    lab = np.asarray(group, dtype=np.int64).reshape(z.shape)
    cap = np.broadcast_to(np.asarray(max_step, dtype=float), z.shape)
    same = (lab[:, None] == lab[None, :]) & ~np.eye(z.size, dtype=bool)
    done = np.zeros(z.shape, dtype=bool)
    lost = np.zeros(z.shape, dtype=bool)

    def repel(w: ComplexArray, rows: NDArray[np.intp]) -> tuple[ComplexArray, ComplexArray]:
        """``sum_j 1 / (w - z_j)`` and ``prod_j (w - z_j)`` over each row's group."""
        d = np.where(same[rows], w[:, None] - z[None, :], 1.0)
        return np.where(same[rows], 1.0 / d, 0.0).sum(axis=1), d.prod(axis=1)

    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        act = np.arange(z.size)
        fz, dz = (np.array(a, dtype=complex, ndmin=1) for a in fdf(z))
        for _ in range(max_iter):
            done |= fz == 0  # on a root exactly
            lost |= ~done & ~(np.isfinite(fz) & np.isfinite(dz))
            act = np.flatnonzero(~done & ~lost)
            if act.size == 0:
                break
            za, fa, da = z[act], fz[act], dz[act]
            shift, prod = repel(za, act)
            newton_step = fa / da
            step = -newton_step / (1.0 - newton_step * shift)
            step = np.where(np.isfinite(step), step, 0.0)
            mag = np.abs(step)
            shrink = np.ones(mag.shape)
            np.divide(cap[act], mag, out=shrink, where=mag > cap[act])
            step = step * shrink
            g_old = np.abs(fa / prod)
            znew = za + step
            fnew, dnew = (np.array(a, dtype=complex, ndmin=1) for a in fdf(znew))
            # a step below sqrt(tol) is in Newton's quadratic range: |g| there is round-off,
            # whose growth is no reason to halve
            near = np.abs(step) <= np.sqrt(tol) * np.maximum(1.0, np.abs(za))
            for _ in range(20):  # damping: halve a step while |g_i| grows by much
                g_new = np.abs(fnew / repel(znew, act)[1])
                worse = ~np.isfinite(g_new) | ((g_new > 2 * g_old + 1e-300) & ~near)
                if not np.any(worse):
                    break
                step = np.where(worse, 0.5 * step, step)
                znew = za + step
                w = np.flatnonzero(worse)
                fw, dw = (np.array(a, dtype=complex, ndmin=1) for a in fdf(znew[w]))
                fnew[w], dnew[w] = fw, dw
            z[act], fz[act], dz[act] = znew, fnew, dnew
            done[act[np.abs(step) <= tol * np.maximum(1.0, np.abs(znew))]] = True
    if not np.all(done):  # not settled, or its function stopped being finite
        bad = z[~done]
        raise ConvergenceError(
            f"simultaneous Newton did not converge from {bad.size} of {z.size} starts "
            f"(last iterates near {bad[:3].round(6).tolist()}); give better starts or a smaller step"
        )
    return z
