"""The exact margin of one real scalar entering once: a gain margin in its direction, no grid.

With one real parameter ``d`` repeated once, ``Delta = d`` and ``M(s) = C (sI - A)^-1 B + D``
is a scalar; ``det(I - M(jw) Delta) = 1 - d M(jw)`` vanishes for a real ``d`` only where
``M(jw)`` is real, so ``mu(M(jw)) = |M(jw)|`` there and 0 elsewhere, exactly (no bound).
The nominal loop is stable and its poles move continuously with ``d``; they cross the
imaginary axis only at ``d = 1 / M(jw)`` for a real ``M(jw)`` (``w = 0`` included), and
leave through infinity only where ``1 - d D = 0``. So the smallest positive and the
largest negative of these values are the two sides' margins, and the box's margin is the
smaller of their sizes -- a classical gain margin, taken in the parameter's direction.

**Every such frequency, none missed.** ``M(jw)`` is real exactly where
``H(s) = M(s) - M(-s) = [C, C] (sI - diag(A, -A))^-1 [B; B]`` vanishes on the imaginary
axis (``M(-jw)`` is the conjugate of ``M(jw)``): the finite eigenvalues of the
``(2n + 1)``-pencil of ``H``'s zeros (QZ), taken near the axis and refined by Newton's
method on ``Im M(jw)``. The pencil holds them all; as a second, independent check, every
sign change of ``Im M(jw)`` on a logarithmic grid must hold one of them (a bracket that
holds none is solved by Brent's method and added, and counted).

The lower bound is then the exact margin; it is checked by the closed-loop eigenvalues
(stable at ``0.99`` of both sides' margins, and at points of ``[-0.99 k, 0.99 k]``), the
upper bound is verified by :mod:`.margin` (stable at ``0.99 d*``, unstable at ``1.01 d*``).
Not for a repeated parameter (a frequency enters twice: ``det`` is then a polynomial in
``d`` and ``M`` is a matrix) nor a delay (a complex cover).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.robust.frequency import FrequencySearch
from flexdyn.control.robust.lft import LoopLFT
from flexdyn.control.robust.uncertain import UncertainParameter

__all__ = ["ScalarMargin", "real_frequencies", "scalar_margin"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: A pencil eigenvalue is a candidate when ``|Re s| <= _NEAR |s|`` (refined, then kept
#: only where ``Im M`` vanishes): wide, since a candidate too many costs one Newton run.
_NEAR = 1e-2
#: Points of the sign-change check of ``Im M(jw)`` (logarithmic, around the poles).
_N_CHECK = 4000


@dataclass(frozen=True)
class ScalarMargin:
    """The exact margin of one real scalar (module docstring).

    Attributes
    ----------
    lower_side, upper_side : float
        Sizes of the smallest destabilising ``d < 0`` and ``d > 0`` (inf: none).
    lower_frequency_rad_s, upper_frequency_rad_s : float
        Where each side's crossing is, rad/s (inf: through infinity, ``1 - d D = 0``).
    margin : float
        ``min(lower_side, upper_side)``.
    omega_rad_s : ndarray
        Every frequency where ``M(jw)`` is real (``0`` first), rad/s.
    m_real : ndarray
        ``M(jw)`` at those frequencies (real).
    added : int
        Roots the grid's sign changes found that the pencil had not (0 expected).
    search : FrequencySearch
        The same result in the frequency search's form: ``bound = 1 / margin`` (0 when the
        margin is past ``cap``).
    cap : float
        The box's range (:meth:`~flexdyn.control.robust.uncertain.UncertainParameter.max_scale`).
    """

    lower_side: float
    upper_side: float
    lower_frequency_rad_s: float
    upper_frequency_rad_s: float
    margin: float
    omega_rad_s: FloatArray
    m_real: FloatArray
    added: int
    search: FrequencySearch
    cap: float = np.inf

    @property
    def direction(self) -> FloatArray:
        """The destabilising direction (``[-1]`` or ``[+1]``) of the smaller side."""
        return np.array([-1.0 if self.lower_side <= self.upper_side else 1.0])

    @property
    def start(self) -> tuple[float, Any]:
        """``(scale, direction)`` of the destabilising point (``(inf, None)``: none)."""
        if not self.margin <= 0.999 * self.cap:  # none, or past the box's range
            return float("inf"), None
        return float(self.margin), self.direction


def _response(a: FloatArray, b: FloatArray, c: FloatArray, d: float, w: float) -> complex:
    n = a.shape[0]
    return complex((c @ np.linalg.solve(1j * w * np.eye(n) - a, b))[0, 0] + d)


def _newton(a: FloatArray, b: FloatArray, c: FloatArray, w: float) -> tuple[float, bool]:
    """Newton's method on ``Im M(jw) = 0`` (``dM/dw = -j C R^2 B``, ``R = (jw - A)^-1``)."""
    n = a.shape[0]
    eye = np.eye(n)
    for _ in range(30):
        x = np.linalg.solve(1j * w * eye - a, b)
        m = complex((c @ x)[0, 0])
        dm = complex((-1j * c @ np.linalg.solve(1j * w * eye - a, x))[0, 0])
        if dm.imag == 0:
            break
        step = m.imag / dm.imag
        w_new = w - step
        if not np.isfinite(w_new) or w_new < 0:
            return w, False
        w = w_new
        if abs(step) <= 1e-13 * max(w, 1e-6):
            break
    m = _response(a, b, c, 0.0, w)
    return w, bool(abs(m.imag) <= 1e-8 * max(abs(m), 1e-300))


def real_frequencies(
    a: FloatArray, b: FloatArray, c: FloatArray, *, check: bool = True
) -> tuple[FloatArray, int]:
    """Every ``w >= 0`` where ``M(jw) = C (jwI - A)^-1 B + D`` is real, and how many the
    pencil missed (found by the sign changes of ``Im M`` instead; 0 expected).

    Parameters
    ----------
    a, b, c : ndarray
        A stable realisation of a SISO ``M``, shapes (n, n), (n, 1), (1, n).
    check : bool
        Also bracket every sign change of ``Im M(jw)`` on a logarithmic grid.

    Returns
    -------
    omega_rad_s : ndarray
        The frequencies, rad/s, ascending, ``0`` first.
    added : int
        Roots found by the grid's sign changes that the pencil had not.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -3.0, -3.0]])  # 1 / (s + 1)^3
    >>> w, added = real_frequencies(a, np.array([[0.0], [0.0], [1.0]]), np.array([[1.0, 0, 0]]))
    >>> [round(float(x), 9) for x in w], added  # the phase is -180 deg at tan(60 deg)
    ([0.0, 1.732050808], 0)
    """
    import scipy.linalg

    a, b, c = _balanced(a, b, c)
    n = a.shape[0]
    ah = np.block([[a, np.zeros((n, n))], [np.zeros((n, n)), -a]])
    bh = np.vstack([b, b])
    ch = np.hstack([c, c])
    big = np.block([[ah, bh], [ch, np.zeros((1, 1))]])
    e = np.zeros_like(big)
    e[: 2 * n, : 2 * n] = np.eye(2 * n)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = scipy.linalg.eig(big, e, right=False)
    z = z[np.isfinite(z)]
    near = z[np.abs(z.real) <= _NEAR * np.abs(z) + 1e-12]
    found: list[float] = [0.0]
    for w0 in sorted(set(float(abs(x.imag)) for x in near)):
        if w0 <= 0:
            continue
        w, ok = _newton(a, b, c, w0)
        if ok and w > 0:
            found.append(w)
    roots = _unique(found)
    added = 0
    if check:
        lam = np.linalg.eigvals(a)
        mags = np.abs(lam)
        lo, hi = max(1e-4, 0.01 * float(mags.min())), 100.0 * float(mags.max())
        grid = np.unique(np.concatenate([np.geomspace(lo, hi, _N_CHECK), np.abs(lam.imag)]))
        grid = grid[grid > 0]
        im = _im_response(a, b, c, grid)
        for k in np.nonzero(np.sign(im[:-1]) * np.sign(im[1:]) < 0)[0]:
            w0, w1 = float(grid[k]), float(grid[k + 1])
            if any(w0 <= r <= w1 for r in roots):
                continue
            from scipy.optimize import brentq

            r = float(brentq(lambda t: _response(a, b, c, 0.0, t).imag, w0, w1, xtol=1e-14 * w1))
            roots = _unique([*roots, r])
            added += 1
    return np.array(roots), added


def _balanced(
    a: FloatArray, b: FloatArray, c: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The same ``M`` by a diagonal similarity that balances ``A`` (LAPACK's gebal) and
    ``B``, ``C`` of equal norms: the loop's ``A`` spans twelve decades unbalanced, and the
    pencil's zeros near ``s = 0`` are then lost in round-off."""
    import scipy.linalg

    ab, t = scipy.linalg.matrix_balance(a, permute=False, separate=False)
    bb = np.linalg.solve(t, b)
    cb = c @ t
    nb, nc = float(np.linalg.norm(bb)), float(np.linalg.norm(cb))
    if nb > 0 and nc > 0:
        al = np.sqrt(nc / nb)
        bb, cb = bb * al, cb / al
    return np.asarray(ab), np.asarray(bb), np.asarray(cb)


def _im_response(a: FloatArray, b: FloatArray, c: FloatArray, w: FloatArray) -> FloatArray:
    """``Im M(jw)`` at many frequencies (eigen-decomposition; solves where it is ill-conditioned)."""
    lam, v = np.linalg.eig(a)
    if np.linalg.cond(v) > 1e8:
        return np.array([_response(a, b, c, 0.0, float(x)).imag for x in w])
    left = (c @ v)[0]
    right = np.linalg.solve(v, b)[:, 0]
    res = left * right
    return np.asarray(np.imag((res[None, :] / (1j * w[:, None] - lam[None, :])).sum(axis=1)))


def _unique(ws: list[float]) -> list[float]:
    out: list[float] = []
    for w in sorted(ws):
        if not out or w - out[-1] > 1e-10 * max(w, 1e-6):
            out.append(w)
    return out


def scalar_margin(lft: LoopLFT, cap: float = np.inf) -> ScalarMargin | None:
    """The exact margin when the box is one real parameter entering once (else None).

    Parameters
    ----------
    lft : LoopLFT
        The loop's LFT (:func:`~flexdyn.control.robust.lft.build_lft`).
    cap : float
        The largest scaling the parameter's model holds at
        (:meth:`~flexdyn.control.robust.uncertain.UncertainParameter.max_scale`): a crossing
        beyond ``0.999 cap`` is not a destabilising point.

    Returns
    -------
    ScalarMargin or None
        None: not one real scalar entering once, or a closed-loop check refused the result
        (the general search then runs).
    """
    if (
        len(lft.params) != 1
        or lft.D.shape != (1, 1)
        or lft.exact is not None
        or lft.cover is not None
        or lft.blocks[0].kind != "real"
    ):
        return None
    a, b, c = _balanced(lft.A, lft.B, lft.C)
    dd = float(lft.D[0, 0])
    if np.max(np.linalg.eigvals(a).real) >= 0:
        return None
    probe = [_response(a, b, c, dd, w) for w in (0.37, 3.7, 37.0)]
    if all(abs(m.imag) <= 1e-12 * max(abs(m), 1e-300) for m in probe):
        return None  # M(jw) real everywhere (a singular pencil): not this path
    om, added = real_frequencies(a, b, c)
    vals = np.array([_response(a, b, c, dd, float(w)).real for w in om])
    cand = [(1.0 / m, float(w)) for m, w in zip(vals, om, strict=True) if m != 0]
    if dd != 0:
        cand.append((1.0 / dd, float("inf")))  # 1 - d D = 0: poles through infinity
    lim_lo, lim_hi = _side_limits(lft.params[0])
    pos = [(x, w) for x, w in cand if 0 < x < 0.999 * lim_hi]
    neg = [(-x, w) for x, w in cand if 0 < -x < 0.999 * lim_lo]
    up = min(pos, default=(np.inf, np.nan))
    lo = min(neg, default=(np.inf, np.nan))
    k = min(up[0], lo[0])
    # the closed loop stable inside, both sides (the pencil's claim, checked apart)
    inside = min(k, 0.999 * cap, 1e6) * 0.99  # (no crossing and no cap: a wide check)
    for t in np.linspace(-inside, inside, 17):
        if not lft.is_stable(np.array([t])):
            return None
    mu = np.abs(vals)
    # the search's points: those that can matter (|M| within 1e-6 of the largest; past the
    # poles M(jw) -> 0 and Im M's sign changes there are round-off; all count for the margin)
    show = mu >= 1e-6 * float(np.max(mu, initial=0.0))
    top = int(np.argmax(mu)) if mu.size else 0
    how = (
        f"exact (one real scalar entering once): mu(M(jw)) = |M(jw)| at the {om.size} "
        "frequencies where M(jw) is real (the imaginary-axis zeros of M(s) - M(-s), a pencil "
        "of order 2n + 1, checked by the sign changes of Im M(jw) on a 4000-point grid"
        f"{f', which added {added}' if added else ''}) and 0 elsewhere; w = 0 and "
        "w -> infinity included; no frequency grid"
    )
    bound = 1.0 / k if np.isfinite(k) else 0.0
    search = FrequencySearch(
        bound,
        float(om[top]) if om.size else 0.0,
        om[show].astype(float),
        mu[show].astype(float),
        True,
        how,
        exact=True,
    )
    if k > 0.999 * cap:  # beyond the box's range: a capped margin, no destabilising point
        search = replace(search, bound=0.0)
    return ScalarMargin(lo[0], up[0], lo[1], up[1], k, om, vals, added, search, cap)


def _side_limits(p: UncertainParameter) -> tuple[float, float]:
    """How far each side (``d < 0``, ``d > 0``) may go with the parameter in its model's
    range (``UncertainParameter.max_scale`` is the smaller of the two)."""
    c, e = p.scaling
    lo_v, hi_v = p.valid
    k_lo = 1 / e if e < 0 else np.inf  # p(d) -> -inf at d = 1/e
    k_hi = 1 / e if e > 0 else np.inf
    k_lo, k_hi = abs(k_lo), abs(k_hi)
    if np.isfinite(lo_v):
        k_lo = min(k_lo, abs((lo_v - p.nominal) / (c + e * (lo_v - p.nominal))))
    if np.isfinite(hi_v):
        k_hi = min(k_hi, abs((hi_v - p.nominal) / (c + e * (hi_v - p.nominal))))
    return float(k_lo), float(k_hi)
