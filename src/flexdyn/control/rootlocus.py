"""Root loci of SISO state-space loops that stay right for lightly damped, high-order systems.

The closed-loop roots at gain ``x`` are the eigenvalues of ``A - x B C`` (unity
negative feedback, no direct feed-through), never roots of a characteristic
polynomial. Gains are refined adaptively until every root moves by less than
a fraction of its distance to the nearest other root between consecutive
gains, so that branches are tracked by continuity (an optimal assignment
between consecutive root sets) and cannot swap.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.control.rootlocus_continuation import (
    CHUNK_ELEMENTS,
    branch_roots,
    continued_eigenvalues,
    polished_rows,
    separations,
)
from flexdyn.display import Displayable
from flexdyn.exceptions import ConvergenceError, InputError

__all__ = ["BranchCrossing", "RootLocus", "closed_loop_eigenvalues", "root_locus"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def closed_loop_eigenvalues(
    a: ArrayLike, b: ArrayLike, c: ArrayLike, gains: ArrayLike
) -> ComplexArray:
    """Eigenvalues of ``A - x B C`` for every gain ``x`` (one batched call).

    Parameters
    ----------
    a : array_like, shape (n, n)
    b : array_like, shape (n,)
    c : array_like, shape (n,)
    gains : array_like, shape (n_gains,)

    Returns
    -------
    ndarray of complex, shape (n_gains, n), unordered within a row.
    """
    am = np.asarray(a, dtype=float)
    bc = np.outer(np.asarray(b, float).ravel(), np.asarray(c, float).ravel())
    x = np.asarray(gains, dtype=float).reshape(-1)
    return np.linalg.eigvals(am[None] - x[:, None, None] * bc[None]).astype(complex)


@dataclass(frozen=True)
class BranchCrossing(Displayable):
    """Where a root-locus branch crosses the imaginary axis.

    Attributes
    ----------
    label : str
        The branch (named by the open-loop pole it starts from).
    gain : float
        Gain multiplier at the crossing.
    omega_rad_s : float
        Crossing frequency, rad/s.
    direction : {"unstable", "stable"}
        ``"unstable"`` when the branch enters the right half-plane.
    branch : int
        Column of ``RootLocus.roots`` that crosses (a conjugate pair shares a
        label but not a column).
    """

    label: str
    gain: float
    omega_rad_s: float
    direction: str
    branch: int = -1

    def to_dict(self) -> dict[str, object]:
        """JSON-ready crossing."""
        return {
            "label": self.label,
            "gain": self.gain,
            "omega_rad_s": self.omega_rad_s,
            "direction": self.direction,
            "branch": self.branch,
        }


@dataclass(frozen=True, eq=False, repr=False)
class RootLocus(Displayable):
    """Closed-loop roots tracked branch by branch over a range of gain multipliers.

    Attributes
    ----------
    gains : ndarray, shape (n_gains,)
        Gain multipliers, ascending, starting at 0.
    roots : ndarray of complex, shape (n_gains, n_branches)
        Column ``k`` is branch ``k``, continuous in gain.
    labels : tuple of str
        One name per branch (the open-loop pole it starts from).
    crossings : tuple of BranchCrossing
        Every imaginary-axis crossing, refined by bisection.
    """

    gains: FloatArray
    roots: ComplexArray
    labels: tuple[str, ...]
    crossings: tuple[BranchCrossing, ...]

    def branch(self, label: str) -> ComplexArray:
        """Roots of the branches whose label is ``label``, shape ``(n_gains, k)``.

        Parameters
        ----------
        label : str
            A branch label, as in ``labels`` (the block the branch starts from).
        """
        idx = [i for i, name in enumerate(self.labels) if name == label]
        if not idx:
            raise InputError(f"no branch {label!r}; branches: {sorted(set(self.labels))}")
        return self.roots[:, idx]

    def first_unstable_gain(self, label: str | None = None) -> float:
        """Lowest gain at which a branch (``label``, or any) enters the right half-plane.

        Parameters
        ----------
        label : str, optional
            A branch label; None: any branch.
        """
        gains = [
            c.gain
            for c in self.crossings
            if c.direction == "unstable" and (label is None or c.label == label)
        ]
        return min(gains) if gains else float("inf")

    def to_dict(self) -> dict[str, object]:
        """JSON-ready locus."""
        return {
            "gains": self.gains.tolist(),
            "labels": list(self.labels),
            "roots": [[[z.real, z.imag] for z in row] for row in self.roots.T],
            "crossings": [c.to_dict() for c in self.crossings],
        }

    def _summary(self) -> str:
        unstable = self.first_unstable_gain()
        onset = (
            "stable throughout"
            if not np.isfinite(unstable)
            else (f"first unstable at gain x{unstable:.4g}")
        )
        return (
            f"{len(self.labels)} branches over {self.gains.size} gains"
            f" x{self.gains[0]:g}..x{self.gains[-1]:g}; {onset}"
        )

    def _table(self) -> dict[str, object]:
        table: dict[str, object] = {"gain": self.gains}
        for k, label in enumerate(self.labels):  # labels repeat (a pair per mode): number them
            table[f"{k}: {label}"] = self.roots[:, k]
        return table


def root_locus(
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    *,
    gains: ArrayLike | None = None,
    x_max: float = 50.0,
    n_initial: int = 200,
    labels: Sequence[str] | None = None,
    label_poles: ArrayLike | None = None,
    move_fraction: float = 0.3,
    max_gains: int = 20000,
    loop: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None = None,
    engine: Literal["numpy", "numba"] = "numpy",
) -> RootLocus:
    """Closed-loop roots of ``A - x B C`` tracked by continuity in the gain ``x``.

    Parameters
    ----------
    a, b, c : array_like
        Open-loop state-space matrices, shapes ``(n, n)``, ``(n,)``, ``(n,)``.
    gains : array_like, optional
        Initial gains (0 is added, and the nominal gain 1 when it lies in the range,
        so the locus holds the closed-loop roots at the true gain, not a neighbour);
        refined adaptively. Default: 0 and ``n_initial`` logarithmic values from
        ``x_max * 1e-4`` to ``x_max``.
    x_max : float
        Largest gain multiplier of the default grid.
    n_initial : int
        Size of the default grid.
    labels : sequence of str, optional
        Names of ``label_poles``; each branch takes the name of the nearest one
        at gain 0.
    label_poles : array_like of complex, optional
        Open-loop poles matching ``labels`` (default: the eigenvalues of ``A``).
    move_fraction : float
        Between consecutive gains no root may move more than this fraction of
        its distance to the nearest other root; intervals are halved until so.
    max_gains : int
        Upper bound on the refined grid; exceeding it raises ConvergenceError.
    loop : callable, optional
        ``L(s) = C (sI - A)^-1 B`` and ``dL/ds`` in closed form: the roots at the initial
        gains are then continued by Newton's method (every gain's set checked, eigenvalues
        where a check fails) instead of one eigen-solve per gain.
    engine : {"numpy", "numba"}
        Without ``loop``: ``"numpy"`` solves batched eigenvalue problems (the reference);
        ``"numba"`` runs the compiled pass of ``flexdyn.control.rootlocus_fast`` (needs
        numba, ``pip install 'flexdyn[fast]'``; at most 40 states; it hands back to numpy
        whatever it cannot vouch for). About 3x faster per call, but a new process first
        pays numba's import and the kernels' load from its disk cache (about 0.5 s; the very
        first call compiles them, about 10 s), so it pays in a loop, not in a one-off call.

    Returns
    -------
    RootLocus
    """
    am = np.asarray(a, dtype=float)
    n = am.shape[0]
    bv, cv = np.asarray(b, float).ravel(), np.asarray(c, float).ravel()
    if gains is None:
        g = np.concatenate([[0.0], np.geomspace(x_max * 1e-4, x_max, n_initial)])
    else:
        g = np.unique(np.concatenate([[0.0], np.asarray(gains, dtype=float).ravel()]))
        if np.any(g < 0):
            raise InputError("root-locus gains must be >= 0")
    if g[-1] >= 1.0:
        g = np.unique(np.concatenate([g, [1.0]]))
    if engine not in ("numpy", "numba"):
        raise InputError(f"engine must be 'numpy' or 'numba', got {engine!r}")
    open_poles = np.linalg.eigvals(am).astype(complex)
    scale = max(1.0, float(np.max(np.abs(open_poles))))
    if loop is None and engine == "numba":
        from flexdyn.control.rootlocus_fast import available, fast_root_locus

        if not available():
            raise InputError("engine='numba' needs numba: pip install 'flexdyn[fast]'")
        row0 = open_poles[np.lexsort((open_poles.imag, open_poles.real))]
        fast = fast_root_locus(am, bv, cv, g, row0, move_fraction, scale, max_gains)
        if fast is not None:
            return _assembled(*fast, labels, label_poles, n)
    if loop is not None:
        eig, sep, _ = continued_eigenvalues(am, bv, cv, g, loop)
    else:
        eig = closed_loop_eigenvalues(am, bv, cv, g)
        sep = separations(eig)
    ratio = _move_ratio(eig[:-1], eig[1:], sep[:-1], sep[1:], move_fraction, scale)
    for _ in range(60):
        ratio[np.diff(g) <= 1e-9 * g[-1]] = 0.0  # stop splitting at this width
        # an interval where a pair meets on the real axis (the number of real roots
        # changes) holds a square-root branch point: the step and the separation both
        # scale like sqrt(width), so splitting never settles it; resolved to 1e-4 of its
        # gain, it is accepted (the two roots leaving it are interchangeable anyway)
        n_real = np.sum(np.abs(eig.imag) <= 1e-10 * np.maximum(1.0, np.abs(eig)), axis=1)
        ratio[(n_real[:-1] != n_real[1:]) & (np.diff(g) <= 1e-4 * g[1:])] = 0.0
        bad = np.flatnonzero(ratio > 1.0)
        if bad.size == 0:
            break
        # split each bad interval into about 1.5x its excess pieces at once (2..32):
        # a root's step shrinks with the interval, so one round usually settles it
        pieces = np.clip(np.ceil(1.5 * ratio[bad]), 2, 32).astype(np.intp)
        if g.size + int(np.sum(pieces - 1)) > max_gains:
            raise ConvergenceError(
                f"root locus needs more than {max_gains} gains to track its branches; "
                "raise max_gains or lower x_max"
            )
        at = np.repeat(bad, pieces - 1)
        frac = np.concatenate([np.arange(1, m) / m for m in pieces])
        mids = g[at] + frac * (g[at + 1] - g[at])
        em, sm = _solve_inserted(am, bv, cv, eig, sep, bad, pieces, frac, mids, loop)
        new_g = np.insert(g, at + 1, mids)
        eig = np.insert(eig, at + 1, em, axis=0)
        sep = np.insert(sep, at + 1, sm, axis=0)
        fresh_point = np.insert(np.zeros(g.size, dtype=bool), at + 1, True)
        g = new_g
        fresh = fresh_point[:-1] | fresh_point[1:]  # intervals touching a new gain
        ratio = np.zeros(g.size - 1)
        j = np.flatnonzero(fresh)
        ratio[j] = _move_ratio(eig[j], eig[j + 1], sep[j], sep[j + 1], move_fraction, scale)
    else:  # pragma: no cover - safety net
        raise ConvergenceError("root locus refinement did not settle")
    ordered = _track(eig, sep)
    names = _labels(ordered[0], labels, label_poles, n)
    crossings = _crossings(am, bv, cv, g, ordered, names, loop)
    return RootLocus(gains=g, roots=ordered, labels=names, crossings=crossings)


def _assembled(
    g: FloatArray,
    ordered: ComplexArray,
    found: list[tuple[float, float, int, int]],
    labels: Sequence[str] | None,
    label_poles: ArrayLike | None,
    n: int,
) -> RootLocus:
    """The locus of the compiled pass: its crossings ``(gain, omega, interval, column)``
    named and sorted as :func:`_crossings` does."""
    names = _labels(ordered[0], labels, label_poles, n)
    crossings = [
        BranchCrossing(
            label=names[k],
            gain=gain,
            omega_rad_s=omega,
            direction="unstable" if ordered[i + 1, k].real > 0 else "stable",
            branch=k,
        )
        for gain, omega, i, k in found
    ]
    crossings.sort(key=lambda cr: cr.gain)
    return RootLocus(gains=g, roots=ordered, labels=names, crossings=tuple(crossings))


def _solve_inserted(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    eig: ComplexArray,
    sep: FloatArray,
    bad: NDArray[np.intp],
    pieces: NDArray[np.intp],
    frac: FloatArray,
    mids: FloatArray,
    loop: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None,
) -> tuple[ComplexArray, FloatArray]:
    """Roots and separations at the gains inserted into the intervals ``bad``.

    With the closed-form loop, by Newton from the roots interpolated across each interval
    (its ends matched first), every row checked; eigenvalues for the rest.
    """
    out = np.empty((mids.size, a.shape[0]), dtype=complex)
    sm = np.empty(out.shape)
    todo = np.arange(mids.size)
    if loop is not None and mids.size:
        cols, _ = _match_rows(eig[bad], eig[bad + 1], sep[bad], sep[bad + 1])
        e0 = np.repeat(eig[bad], pieces - 1, axis=0)
        e1 = np.repeat(np.take_along_axis(eig[bad + 1], cols, axis=1), pieces - 1, axis=0)
        z, s, ok = polished_rows(a, b, c, mids, e0 + frac[:, None] * (e1 - e0), loop)
        out[ok], sm[ok] = z[ok], s[ok]
        todo = np.flatnonzero(~ok)
    if todo.size:
        out[todo] = closed_loop_eigenvalues(a, b, c, mids[todo])
        sm[todo] = separations(out[todo])
    return out, sm


def _branch_root(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    x: FloatArray,
    near: ComplexArray,
    start: ComplexArray,
    reach: FloatArray,
    loop: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None,
) -> ComplexArray:
    """The root at each gain ``x`` of the branch last seen at ``near``: by Newton from it with
    the closed-form loop where it lands within ``reach`` of the branch's bracket root
    ``start``, otherwise the nearest eigenvalue."""
    out = np.empty(x.size, dtype=complex)
    todo = np.arange(x.size)
    if loop is not None:
        z, ok = branch_roots(x, near, loop)
        ok &= np.abs(z - start) < reach
        out[ok] = z[ok]
        todo = np.flatnonzero(~ok)
    if todo.size:
        ev = closed_loop_eigenvalues(a, b, c, x[todo])
        out[todo] = ev[np.arange(todo.size), np.argmin(np.abs(ev - near[todo, None]), axis=1)]
    return out


def linear_sum_assignment(cost: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """scipy's optimal assignment, imported on first use (scipy.optimize is slow to import)."""
    from scipy.optimize import linear_sum_assignment as lsa

    rows, cols = lsa(cost)
    return rows, cols


def _match(e0: ComplexArray, e1: ComplexArray) -> tuple[NDArray[np.intp], FloatArray]:
    """For each row pair, the root of ``e1`` that continues each root of ``e0`` and the step.

    Nearest neighbours, all rows at once; a row where they do not form a permutation
    (two roots claiming one) is settled by the optimal assignment. Returns the column
    indices ``(K, n)`` and the distances moved ``(K, n)``.
    """
    k_rows, n = e0.shape
    cols = np.empty((k_rows, n), dtype=np.intp)
    step = np.empty((k_rows, n))
    per = max(1, CHUNK_ELEMENTS // max(1, n * n))
    for lo in range(0, k_rows, per):
        hi = min(k_rows, lo + per)
        cost = np.abs(e0[lo:hi, :, None] - e1[lo:hi, None, :])
        c = np.argmin(cost, axis=2)
        clash = np.flatnonzero(np.any(np.sort(c, axis=1) != np.arange(n), axis=1))
        for r in clash:  # rare: only where two roots are closer than their steps
            c[r] = linear_sum_assignment(cost[r])[1]
        cols[lo:hi] = c
        step[lo:hi] = np.take_along_axis(cost, c[:, :, None], axis=2)[..., 0]
    return cols, step


def _match_rows(
    e0: ComplexArray, e1: ComplexArray, sep0: FloatArray, sep1: FloatArray
) -> tuple[NDArray[np.intp], FloatArray]:
    """:func:`_match`, settled in ``O(n)`` for the rows whose roots keep their order.

    Where every root moves by less than half its distance to the nearest other root (in
    both rows), each root's nearest neighbour across the interval is the root in the same
    column, one to one (the triangle inequality), so the matching is the identity; only
    the other rows are matched pair by pair.
    """
    step = np.abs(e1 - e0)
    cols = np.broadcast_to(np.arange(e0.shape[1]), e0.shape).copy()
    other = np.flatnonzero(~np.all(2.0 * step < np.minimum(sep0, sep1), axis=1))
    if other.size:
        cols[other], step[other] = _match(e0[other], e1[other])
    return cols, step


def _track(eig: ComplexArray, sep: FloatArray) -> ComplexArray:
    """Order each row's roots to continue the previous row's (matching consecutive rows)."""
    first = np.lexsort((eig[0].imag, eig[0].real))
    cols, _ = _match_rows(eig[:-1], eig[1:], sep[:-1], sep[1:])  # raw row i -> raw row i+1
    idx = np.empty(eig.shape, dtype=np.intp)
    # compose the permutations: sequential by nature, but the order only changes at the
    # rows whose matching is not the identity
    start, cur = 0, first
    for i in np.flatnonzero(np.any(cols != np.arange(eig.shape[1]), axis=1)) + 1:
        idx[start:i] = cur
        cur = cols[i - 1][cur]
        start = int(i)
    idx[start:] = cur
    return np.take_along_axis(eig, idx, axis=1)


def _move_ratio(
    e0: ComplexArray,
    e1: ComplexArray,
    sep0: FloatArray,
    sep1: FloatArray,
    fraction: float,
    scale: float,
) -> FloatArray:
    """For each interval, how many times too far its roots move to be tracked safely.

    A root may move at most ``fraction`` of its distance to the nearest other root
    (then its nearest neighbour across the interval is its continuation and the
    matching is unambiguous); the ratio is the largest step over that allowance, and
    an interval with a ratio above 1 is split. Intervals that touch a multiple root (a
    branch point, where the roots leaving it are interchangeable) are accepted (0).
    """
    floor, branch = 1e-9 * scale, 1e-6 * scale
    cols, step = _match_rows(e0, e1, sep0, sep1)
    sep1 = np.take_along_axis(sep1, cols, axis=1)
    near_branch = np.minimum(sep0.min(axis=1), sep1.min(axis=1)) < branch
    allowed = np.maximum(fraction * np.maximum(sep0, sep1), floor)
    ratio = np.max(step / allowed, axis=1)
    return np.asarray(np.where(near_branch, 0.0, ratio))


def _labels(
    start: ComplexArray, labels: Sequence[str] | None, poles: ArrayLike | None, n: int
) -> tuple[str, ...]:
    if labels is None:
        return tuple(f"branch {k + 1}" for k in range(n))
    ref = np.asarray(poles, dtype=complex).ravel()
    if ref.size != len(labels):
        raise InputError("label_poles and labels must have the same length")
    cost = np.abs(start[:, None] - ref[None, :])
    if ref.size == n:
        _, cols = linear_sum_assignment(cost)
        return tuple(labels[j] for j in cols)
    return tuple(labels[int(j)] for j in np.argmin(cost, axis=1))


def _crossings(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    g: FloatArray,
    ordered: ComplexArray,
    names: tuple[str, ...],
    loop: Callable[[ComplexArray], tuple[ComplexArray, ComplexArray]] | None = None,
) -> tuple[BranchCrossing, ...]:
    re = ordered.real
    sg = np.sign(re)
    rows, branches = np.nonzero(sg[:-1] * sg[1:] < 0)  # every (interval, branch) that crosses
    if rows.size == 0:
        return ()
    # how far a crossing branch's root may be from its bracket's: half its distance to the
    # other roots at either end (the refinement keeps its step within move_fraction of that)
    z_start = ordered[rows, branches]
    reach = np.full(rows.size, np.inf)
    for r in (rows, rows + 1):
        d = np.abs(ordered[r] - ordered[r, branches][:, None])
        d[np.arange(rows.size), branches] = np.inf
        reach = np.minimum(reach, 0.5 * d.min(axis=1))
    # Illinois (regula falsi that halves a stale end) on Re z(x) of every crossing at
    # once, following each branch by its nearest root: superlinear, and always bracketed
    lo, hi = g[rows].copy(), g[rows + 1].copy()
    f_lo, f_hi = re[rows, branches].copy(), re[rows + 1, branches].copy()
    z_lo = ordered[rows, branches].copy()
    z_last = z_lo.copy()
    side_kept = np.zeros(rows.size, dtype=np.int8)  # +1: lo kept twice, -1: hi kept twice
    live = np.ones(rows.size, dtype=bool)
    for _ in range(100):
        live &= hi - lo > 1e-12 * np.maximum(1.0, hi)
        if not np.any(live):
            break
        w = np.flatnonzero(live)
        xt = (lo[w] * f_hi[w] - hi[w] * f_lo[w]) / (f_hi[w] - f_lo[w])
        bad = ~((xt > lo[w]) & (xt < hi[w]))
        xt[bad] = 0.5 * (lo[w] + hi[w])[bad]
        zm = _branch_root(a, b, c, xt, z_last[w], z_start[w], reach[w], loop)
        fm = zm.real
        z_last[w] = zm
        same = np.sign(fm) == np.sign(f_lo[w])
        done = np.abs(fm) <= 4e-16 * np.abs(zm)  # on the axis to round-off
        up, dn = w[same & ~done], w[~same & ~done]
        lo[up], f_lo[up], z_lo[up] = xt[same & ~done], fm[same & ~done], zm[same & ~done]
        f_hi[up[side_kept[up] == -1]] *= 0.5  # hi kept again: halve its value (Illinois)
        side_kept[up] = -1
        hi[dn], f_hi[dn] = xt[~same & ~done], fm[~same & ~done]
        f_lo[dn[side_kept[dn] == 1]] *= 0.5
        side_kept[dn] = 1
        live[w[done]] = False
        lo[w[done]] = hi[w[done]] = xt[done]
        z_lo[w[done]] = zm[done]
    out = [
        BranchCrossing(
            label=names[k],
            gain=float(0.5 * (lo[t] + hi[t])),
            omega_rad_s=float(abs(z_last[t].imag)),
            direction="unstable" if re[i + 1, k] > 0 else "stable",
            branch=int(k),
        )
        for t, (i, k) in enumerate(zip(rows, branches, strict=True))
    ]
    out.sort(key=lambda cr: cr.gain)
    return tuple(out)
