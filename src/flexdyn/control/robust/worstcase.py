"""Worst-case gain of the wind channel over the uncertainty box: the worst parameters found.

The channel is the wind angle of attack ``alpha_w`` (rad, at the centre of pressure) to
the attitude ``theta`` and to the engine angle ``delta`` (rad/rad), through the LFT of
:mod:`.lft` closed with the parameters ``d`` (``|d_i| <= scale``)::

    T_d(s) = Cp_d (sI - A_d)^-1 Bp_d + Dp_d.

Its peak gain ``max_w |T_d(jw)|`` is evaluated on a grid with points at every closed-loop
pole's frequency, refined by a bounded scalar search around the largest sample; the box
is searched at its vertices (up to 6 parameters), along its axes and at random points,
then polished by Nelder-Mead within the box. The largest gain **found** is a lower bound
of the worst case, with the parameters that give it, checked against the wind channel of
the loop rebuilt with those values put into the vehicle (``verified``).

**Upper bound (skewed mu).** With ``N(jw) = [[M, M_zp], [M_pw, M_pp]]`` the LFT's
matrix with the wind input and the output appended, the main loop theorem (Packard &
Doyle, Automatica 29, 1993, Thm 4.3; Zhou, Doyle & Glover, *Robust and Optimal Control*,
1996, Thm 11.8) says: ``|T_d(jw)| < gamma`` for every ``|d_i| <= k`` (and the loop well
posed there) iff ``mu(diag(k I, 1 / gamma) N(jw)) < 1`` for the structure ``diag(Delta,
delta_p)``, ``delta_p`` a full complex 1 x 1 performance block -- the parametric blocks held
at size 1 (their range scaled into ``N``): *skewed* mu. Every D-G certificate of
``mu_upper < 1`` (:func:`~flexdyn.control.robust.mu.mu_upper_bound`) proves ``gamma``; the
smallest ``gamma`` proved is found by bisection at each frequency: on a logarithmic grid,
``w = 0``, three points at every lightly damped closed-loop pole (``w``, ``w (1 +- zeta)``)
and the worst-found peak's frequency. Between the points the bound is then proved as
the margin's is: :func:`~flexdyn.control.robust.frequency.guaranteed_peak` of the scaled
``N`` at ``1.02`` times the largest pointwise ``gamma``; when it certifies ``mu < 1`` at every
frequency, that ``gamma`` is the certified upper bound (``upper_guaranteed`` true);
otherwise the bound holds at the points only and says so.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.robust.mu import Block, mu_upper_bound

if TYPE_CHECKING:
    from flexdyn.control.robust.lft import LoopLFT

__all__ = ["SkewedBound", "WorstCaseGain", "peak_gain", "skewed_mu_gain", "worst_case_gain"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WorstCaseGain:
    """Per output (``theta``, ``delta``): the nominal and worst peak gains, rad/rad.

    ``worst`` is the largest found (a lower bound of the worst case), ``upper`` the
    skewed-mu upper bound (module docstring; inf when none was proved), ``upper_guaranteed``
    whether it holds between frequency points, ``verified`` the worst-found gain against the
    loop rebuilt by direct substitution (relative difference, NaN when not checked).
    """

    scale: float
    nominal: dict[str, float]
    worst: dict[str, float]
    frequency_rad_s: dict[str, float]
    parameters: dict[str, dict[str, float]]
    upper: dict[str, float] = field(default_factory=dict)
    upper_frequency_rad_s: dict[str, float] = field(default_factory=dict)
    upper_guaranteed: dict[str, bool] = field(default_factory=dict)
    verified: dict[str, float] = field(default_factory=dict)

    def gap(self, name: str) -> float:
        """``(upper - worst) / worst`` of output ``name`` (inf without an upper bound)."""
        up, lo = self.upper.get(name, np.inf), self.worst[name]
        return float((up - lo) / lo) if lo > 0 and np.isfinite(up) else float("inf")

    def to_dict(self) -> dict[str, object]:
        fin = {k: (v if np.isfinite(v) else None) for k, v in self.upper.items()}
        return {
            "box_scale": self.scale,
            "input": "wind angle of attack alpha_w, rad",
            "nominal_peak": self.nominal,
            "worst_found_peak": self.worst,
            "frequency_rad_s": self.frequency_rad_s,
            "worst_parameters": self.parameters,
            "worst_found_check_relative": {
                k: (v if np.isfinite(v) else None) for k, v in self.verified.items()
            },
            "upper_bound": fin,
            "upper_bound_frequency_rad_s": self.upper_frequency_rad_s,
            "upper_bound_guaranteed_between_frequencies": self.upper_guaranteed,
            "gap": {k: (self.gap(k) if np.isfinite(self.gap(k)) else None) for k in self.worst},
            "kind": "worst found (a lower bound, the parameters that give it) and the "
            "skewed-mu upper bound (D-G scalings, bisection in gamma)",
        }


def _closed(lft: LoopLFT, d: FloatArray) -> tuple[FloatArray, ...]:
    return lft.closed_system(d)


def peak_gain(
    a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Per output row: ``max_w |T(jw)|`` and where (a single input), refined near the peak."""
    from scipy.optimize import minimize_scalar

    lam = np.linalg.eigvals(a)
    if np.any(lam.real >= 0):
        return np.full(c.shape[0], np.inf), np.zeros(c.shape[0])
    n = a.shape[0]
    wp = np.abs(lam.imag[lam.imag > 0])
    grid = np.unique(
        np.concatenate([[0.0], np.geomspace(1e-3, 1e3, 150), wp, wp * 0.999, wp * 1.001])
    )

    eye = np.eye(n)

    def resp_many(ws: FloatArray) -> FloatArray:
        x = np.linalg.solve(
            1j * ws[:, None, None] * eye - a, np.broadcast_to(b, (ws.size, *b.shape))
        )
        return np.abs((c @ x)[:, :, 0] + d[:, 0])

    def resp(w: float) -> FloatArray:
        return resp_many(np.array([w]))[0]

    vals = resp_many(grid)
    peaks, where = np.zeros(c.shape[0]), np.zeros(c.shape[0])
    for r in range(c.shape[0]):
        k = int(np.argmax(vals[:, r]))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        best_w, best = float(grid[k]), float(vals[k, r])
        if hi > lo:
            res = minimize_scalar(lambda w, r=r: -resp(w)[r], bounds=(lo, hi), method="bounded")
            if -res.fun > best:
                best_w, best = float(res.x), float(-res.fun)
        peaks[r], where[r] = best, best_w
    return peaks, where


@dataclass(frozen=True, eq=False)
class SkewedBound:
    """The skewed-mu upper bound of one channel's peak gain over the box (module docstring).

    Attributes
    ----------
    upper : float
        ``gamma``: the gain is below it at every frequency point (and between them if
        ``guaranteed``); inf when none was proved.
    frequency_rad_s : float
        Where the largest pointwise ``gamma`` was needed.
    guaranteed : bool
        Proved between the points too (by the certified frequency search).
    points : int
        Frequency points tested.
    how : str
    """

    upper: float
    frequency_rad_s: float
    guaranteed: bool
    points: int
    how: str


def skewed_mu_gain(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: FloatArray,
    bp: FloatArray,
    cp: FloatArray,
    dzp: FloatArray,
    dpw: FloatArray,
    blocks: Sequence[Block],
    *,
    scale: float = 1.0,
    lower: Callable[[float], float] | None = None,
    omega_rad_s: Sequence[float] = (),
    rtol: float = 0.01,
    between: bool = True,
) -> SkewedBound:
    """The certified upper bound of ``sup |T(jw)|`` over ``|Delta| <= scale`` by skewed mu.

    ``x' = a x + b w + bp u``, ``z = c x + d w + dzp u``, ``y = cp x + dpw w`` (a scalar
    ``u`` and ``y``, no direct ``u`` to ``y``), closed by ``w = Delta z``.

    Parameters
    ----------
    a, b, c, d : ndarray
        The LFT's realisation (normalised channels), ``a`` stable.
    bp, cp, dzp, dpw : ndarray
        The performance input (shape (n, 1)) and output (shape (1, n)) and their direct
        terms (shapes (nw, 1), (1, nw)).
    blocks : sequence of Block
        The structure of ``Delta``.
    scale : float
        The box's scaling ``k`` (dimensionless).
    lower : callable, optional
        A known lower bound of the worst gain at a frequency (rad/s -> gain), where the
        bisection starts; default the nominal gain.
    omega_rad_s : sequence of float
        Frequencies to include (the worst-found peak's), rad/s.
    rtol : float
        Relative precision of the bisection in ``gamma``.
    between : bool
        Also prove the bound between the points (a certified frequency search).

    Returns
    -------
    SkewedBound

    Examples
    --------
    >>> import numpy as np  # 1 / (s + 1 + 0.5 d), |d| <= 1: the worst gain is 1 / 0.5 = 2
    >>> one = np.ones((1, 1))
    >>> r = skewed_mu_gain(-one, -0.5 * one, one, 0 * one, one, one, 0 * one, 0 * one,
    ...                    [Block("real")], between=False)
    >>> 2.0 <= r.upper <= 2.0 * 1.011
    True
    """
    n, nw = a.shape[0], b.shape[1]
    eye = np.eye(n)
    lam = np.linalg.eigvals(a)
    if np.any(lam.real >= 0):
        return SkewedBound(np.inf, 0.0, False, 0, "the nominal loop is unstable: no bound")
    mag = np.abs(lam[np.abs(lam) > 0]) if np.any(np.abs(lam) > 0) else np.ones(1)
    pts = [0.0, *np.geomspace(max(1e-3, 0.1 * mag.min()), 10 * mag.max(), 40), *omega_rad_s]
    for p in lam:
        z = -p.real / max(abs(p), 1e-300)
        if z < 0.2 and p.imag > 0:
            pts += [p.imag, p.imag * (1 - z), p.imag * (1 + z)]
    allb = [*blocks, Block("full", 1)]

    def matrix(w: float) -> FloatArray:
        r = np.linalg.solve(1j * w * eye - a, np.hstack([b, bp]))
        top = np.hstack([c @ r[:, :nw] + d, c @ r[:, nw:] + dzp])
        bot = np.hstack([cp @ r[:, :nw] + dpw, cp @ r[:, nw:]])
        return np.vstack([scale * top, bot])

    def proves(m: FloatArray, g: float, theta: list) -> bool:
        sm = m.copy()
        sm[-1] /= g
        bd = mu_upper_bound(sm, allb, theta0=theta[0], target=0.999, maxiter=100)
        if bd.value < 1.0:
            theta[0] = bd.theta
            return True
        return False

    def nominal(w: float) -> float:
        return float(abs(matrix(w)[-1, -1]))

    low = nominal if lower is None else lower
    order = sorted(set(float(w) for w in pts), key=lambda w: -low(w))
    gamma, where = 0.0, 0.0
    theta: list = [None]
    for w in order:
        m = matrix(w)
        if gamma > 0 and proves(m, gamma, theta):
            continue
        lo = max(low(w), gamma, 1e-300)
        hi = max(lo, 1e-12) * (1 + rtol)
        for _ in range(60):
            if proves(m, hi, theta):
                break
            lo, hi = hi, 2 * hi
        else:
            return SkewedBound(np.inf, w, False, len(order), f"no bound proved at {w:.4g} rad/s")
        while hi - lo > rtol * hi:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if proves(m, mid, theta) else (mid, hi)
        gamma, where = hi, w
    how = f"{len(order)} frequency points, a D-G certificate of skewed mu < 1 at each"
    guaranteed = False
    if between:
        from flexdyn.control.robust.frequency import guaranteed_peak
        from flexdyn.exceptions import InputError

        g2 = 1.02 * gamma
        big_b = np.hstack([b, bp])
        big_c = np.vstack([scale * c, cp / g2])
        big_d = np.block([[scale * d, scale * dzp], [dpw / g2, np.zeros((1, 1))]])
        try:
            srch = guaranteed_peak(
                a, big_b, big_c, big_d, allb, tolerance=0.01, max_points=300, n_log=30
            )
        except InputError:
            srch = None
        if srch is not None and srch.guaranteed and srch.bound < 1:
            gamma, guaranteed = g2, True
            how += (
                f"; at 1.02 times it, skewed mu <= {srch.bound:.4f} < 1 at every frequency "
                f"({srch.omega_rad_s.size} points, certified between them)"
            )
        else:
            how += "; NOT proved between the points (the certified search did not close)"
    return SkewedBound(float(gamma), float(where), guaranteed, len(order), how)


def worst_case_gain(
    lft: LoopLFT,
    *,
    scale: float = 1.0,
    seed: int = 0,
    upper: bool = True,
    between: bool = False,
    check: Callable[[dict[str, float]], tuple[FloatArray, ...]] | None = None,
) -> WorstCaseGain:
    """The worst peak gain found over ``|d_i| <= scale`` and its upper bound (module docstring).

    Parameters
    ----------
    lft : LoopLFT
        The loop as an LFT with its wind input and outputs.
    scale : float
        The box's scaling (1: the user's box; less when the margin is below 1).
    seed : int
        Seed of the random points searched.
    upper : bool
        Also the skewed-mu upper bound.
    between : bool
        Prove the upper bound between the frequency points too (a certified frequency
        search per output: tens of seconds on the launch vehicle).
    check : callable, optional
        ``values -> (A, B, C, D)`` of the wind channel of the loop rebuilt with the values
        (by key, SI) put into the vehicle: the worst found is re-evaluated on it.

    Returns
    -------
    WorstCaseGain
    """
    from scipy.optimize import minimize

    k = len(lft.params)
    names = ("theta", "delta")
    nom, _nom_w = peak_gain(*_closed(lft, np.zeros(k)))
    cands = [np.zeros(k)]
    if k <= 6:
        cands += [scale * np.array(v, dtype=float) for v in itertools.product((-1, 1), repeat=k)]
    cands += [s * scale * np.eye(k)[i] for i in range(k) for s in (-1, 1)]
    cands += list(np.random.default_rng(seed).uniform(-scale, scale, (6, k)))
    worst: dict[str, float] = {}
    freq: dict[str, float] = {}
    where: dict[str, dict[str, float]] = {}
    dbest: dict[str, FloatArray] = {}
    for r, name in enumerate(names):

        def neg(d: FloatArray, r: int = r) -> float:
            g, _ = peak_gain(*_closed(lft, np.clip(d, -scale, scale)))
            return -float(g[r]) if np.isfinite(g[r]) else -1e300

        scores = [neg(d) for d in cands]
        d0 = cands[int(np.argmin(scores))]
        res = minimize(neg, d0, method="Nelder-Mead", options={"maxfev": 40, "xatol": 1e-4})
        d_best = np.clip(res.x if res.fun < min(scores) else d0, -scale, scale)
        g, w = peak_gain(*_closed(lft, d_best))
        worst[name], freq[name] = float(g[r]), float(w[r])
        dbest[name] = d_best
        where[name] = {p.key: p.value(float(x)) for p, x in zip(lft.params, d_best, strict=True)}
    ups: dict[str, float] = {}
    up_w: dict[str, float] = {}
    up_g: dict[str, bool] = {}
    ver: dict[str, float] = {}
    for r, name in enumerate(names):
        if check is not None:
            g_chk, _ = peak_gain(*(np.asarray(x) for x in check(where[name])))
            ver[name] = float(abs(g_chk[r] - worst[name]) / max(worst[name], 1e-300))
        else:
            ver[name] = float("nan")
        if not upper or (lft.cover is not None and lft.cover[0] > scale * (1 + 1e-12)):
            continue  # (a delay's cover that does not hold at this scale proves nothing)
        d_best = dbest[name]

        def low(w: float, r: int = r, d_best: FloatArray = d_best) -> float:
            vals = [_gain_at(lft, np.zeros(k), w, r), _gain_at(lft, d_best, w, r)]
            return max(vals)

        sb = skewed_mu_gain(
            lft.A,
            lft.B,
            lft.C,
            lft.D,
            lft.Bp,
            lft.Cp[r : r + 1],
            lft.Dzp,
            lft.Dpw[r : r + 1],
            lft.blocks,
            scale=scale,
            lower=low,
            omega_rad_s=[freq[name]],
            between=between,
        )
        ups[name], up_w[name], up_g[name] = sb.upper, sb.frequency_rad_s, sb.guaranteed
    return WorstCaseGain(
        float(scale),
        {n: float(nom[i]) for i, n in enumerate(names)},
        worst,
        freq,
        where,
        ups,
        up_w,
        up_g,
        ver,
    )


def _gain_at(lft: LoopLFT, d: FloatArray, w: float, r: int) -> float:
    a, b, c, dd = lft.closed_system(d)
    if np.any(np.linalg.eigvals(a).real >= 0):
        return 0.0
    x = np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b)
    return float(abs((c @ x + dd)[r, 0]))
