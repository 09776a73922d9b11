"""Root loci of SISO state-space loops that stay right for lightly damped, high-order systems.

The closed-loop roots at gain ``x`` are the eigenvalues of ``A - x B C`` (unity
negative feedback, no direct feed-through), never roots of a characteristic
polynomial. Gains are refined adaptively until every root moves by less than
a fraction of its distance to the nearest other root between consecutive
gains, so that branches are tracked by continuity (an optimal assignment
between consecutive root sets) and cannot swap.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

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
class BranchCrossing:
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
        """Roots of the branches whose label is ``label``, shape ``(n_gains, k)``."""
        idx = [i for i, name in enumerate(self.labels) if name == label]
        if not idx:
            raise InputError(f"no branch {label!r}; branches: {sorted(set(self.labels))}")
        return self.roots[:, idx]

    def first_unstable_gain(self, label: str | None = None) -> float:
        """Lowest gain at which a branch (``label``, or any) enters the right half-plane."""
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
        onset = "stable throughout" if not np.isfinite(unstable) else (
            f"first unstable at gain x{unstable:.4g}")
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
    scale = max(1.0, float(np.max(np.abs(np.linalg.eigvals(am)))))
    eig = closed_loop_eigenvalues(am, bv, cv, g)
    bad = _bad_intervals(eig[:-1], eig[1:], move_fraction, scale)
    for _ in range(60):
        bad &= np.diff(g) > 1e-9 * g[-1]  # stop halving at this width
        if not np.any(bad):
            break
        if g.size + bad.sum() > max_gains:
            raise ConvergenceError(
                f"root locus needs more than {max_gains} gains to track its branches; "
                "raise max_gains or lower x_max"
            )
        idx = np.flatnonzero(bad)
        mids = 0.5 * (g[idx] + g[idx + 1])
        em = closed_loop_eigenvalues(am, bv, cv, mids)
        # each halved interval becomes two, judged once each; the others keep their verdict
        left = _bad_intervals(eig[idx], em, move_fraction, scale)
        right = _bad_intervals(em, eig[idx + 1], move_fraction, scale)
        g = np.insert(g, idx + 1, mids)
        eig = np.insert(eig, idx + 1, em, axis=0)
        flags = np.insert(bad, idx + 1, right)
        flags[idx + np.arange(idx.size)] = left
        bad = flags
    else:  # pragma: no cover - safety net
        raise ConvergenceError("root locus refinement did not settle")
    ordered = _track(eig)
    names = _labels(ordered[0], labels, label_poles, n)
    crossings = _crossings(am, bv, cv, g, ordered, names)
    return RootLocus(gains=g, roots=ordered, labels=names, crossings=crossings)


def linear_sum_assignment(cost: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """scipy's optimal assignment, imported on first use (scipy.optimize is slow to import)."""
    from scipy.optimize import linear_sum_assignment as lsa

    rows, cols = lsa(cost)
    return rows, cols


def _track(eig: ComplexArray) -> ComplexArray:
    """Order each row's roots to continue the previous row's (optimal assignment)."""
    out = np.empty_like(eig)
    out[0] = eig[0][np.lexsort((eig[0].imag, eig[0].real))]
    for i in range(1, eig.shape[0]):  # sequential by nature: row i continues row i-1
        cost = np.abs(out[i - 1][:, None] - eig[i][None, :])
        _, cols = linear_sum_assignment(cost)
        out[i] = eig[i][cols]
    return out


def _bad_intervals(
    e0: ComplexArray, e1: ComplexArray, fraction: float, scale: float
) -> NDArray[np.bool_]:
    """Intervals across which some root moves too far to be tracked safely.

    A root may move at most ``fraction`` of its distance to the nearest other
    root. Intervals that touch a multiple root (a branch point, where the roots
    leaving it are interchangeable) are accepted.
    """
    out = np.zeros(e0.shape[0], dtype=bool)
    n = e0.shape[1]
    off = ~np.eye(n, dtype=bool)
    floor, branch = 1e-9 * scale, 1e-6 * scale
    for k in range(e0.shape[0]):  # one small assignment per interval, each judged once
        cost = np.abs(e0[k][:, None] - e1[k][None, :])
        rows, cols = linear_sum_assignment(cost)
        step = cost[rows, cols]
        sep0 = np.min(np.where(off, np.abs(e0[k][:, None] - e0[k][None, :]), np.inf), axis=1)
        sep1 = np.min(np.where(off, np.abs(e1[k][:, None] - e1[k][None, :]), np.inf), axis=1)
        if min(sep0.min(), sep1.min()) < branch:
            continue
        out[k] = bool(np.any(step > np.maximum(fraction * np.maximum(sep0, sep1[cols]), floor)))
    return out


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
) -> tuple[BranchCrossing, ...]:
    out = []
    re = ordered.real
    for k in range(ordered.shape[1]):
        s = np.sign(re[:, k])
        idx = np.flatnonzero((s[:-1] * s[1:]) < 0)
        for i in idx:
            lo, hi = g[i], g[i + 1]
            z_lo = ordered[i, k]
            for _ in range(60):  # bisection, following the branch by nearest root
                mid = 0.5 * (lo + hi)
                z = closed_loop_eigenvalues(a, b, c, [mid])[0]
                zm = z[np.argmin(np.abs(z - z_lo))]
                if np.sign(zm.real) == np.sign(re[i, k]):
                    lo, z_lo = mid, zm
                else:
                    hi = mid
                if hi - lo <= 1e-12 * max(1.0, hi):
                    break
            out.append(
                BranchCrossing(
                    label=names[k],
                    gain=float(0.5 * (lo + hi)),
                    omega_rad_s=float(abs(z_lo.imag)),
                    direction="unstable" if re[i + 1, k] > 0 else "stable",
                    branch=k,
                )
            )
    out.sort(key=lambda cr: cr.gain)
    return tuple(out)
