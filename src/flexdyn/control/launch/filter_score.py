"""Many candidate filters scored at once on one loop case: the criteria as broadcast arrays.

The loop with a filter is ``L(j w) = P(j w) F(j w)``: the case's unfiltered
response ``P`` on its grid is fixed, so a population of ``S`` candidate filters is
scored by evaluating their responses as one ``(S, n_w)`` array (:func:`filter_responses`,
from each filter's numerator and denominator polynomials in ``s``, or in ``z`` when
sampled) and reading the criteria of :func:`~flexdyn.control.launch.criteria.judge` off
the product row by row, without a Python loop over candidates (:func:`grid_verdicts`):

* the 0 dB and phase crossings of every row located as
  :func:`~flexdyn.control.launch.margins.grid_margins` locates them (linear
  interpolation in log-frequency), kept as masks over the grid's intervals;
* each mode's resonance peak as :func:`~flexdyn.control.launch.criteria.grid_resonance_peak`
  finds it (the largest interior local maximum in the mode's window, else ``|L|``
  nearest the resonance), its 0 dB crossings (the two that bracket the peak) when the
  peak is above 0 dB;
* the rigid phase margin, the aerodynamic and the rigid gain margins by the same
  ownership rules (without a rigid-only loop: the windows decide).

The result is each row's ``met`` and smallest surplus ``margin / required - 1``: what
a search's score needs. ``tests/control/test_launch_filter_score.py`` checks both
against :func:`~flexdyn.control.launch.criteria.judge` on the same grid, filter by filter.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.launch.criteria import resonance_window
from flexdyn.control.launch.verdict import StabilityRequirements, mode_bands

if TYPE_CHECKING:
    from flexdyn.control.launch.cases import LoopCase
    from flexdyn.control.launch.filter_design import BendingFilter
    from flexdyn.control.launch.verdict import StabilityVerdict

__all__ = [
    "CaseCriteria",
    "FilteredLoop",
    "claimed_crossings",
    "closed_loop_stable",
    "exact_verdict",
    "filter_polynomials",
    "filter_responses",
    "grid_verdicts",
    "score_from",
    "stable_many",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
BoolArray = NDArray[np.bool_]


def filter_responses(
    nums: FloatArray, dens: FloatArray, omega_rad_s: FloatArray, dt_s: float | None = None
) -> ComplexArray:
    """``num(x) / den(x)`` of ``S`` filters at ``x = j w`` (or ``e^{j w T}``), shape ``(S, n_w)``.

    Parameters
    ----------
    nums, dens : ndarray, shape (S, m + 1)
        Each filter's numerator and denominator coefficients, highest power first
        (dimensionless; the numerators padded with leading zeros to the denominators' length).
    omega_rad_s : ndarray, shape (n_w,)
        Frequencies, rad/s.
    dt_s : float, optional
        The sampling period, s (None: continuous, ``x = j w``).

    Returns
    -------
    ndarray of complex, shape (S, n_w)

    Examples
    --------
    >>> r = filter_responses(np.array([[0.0, 4.0]]), np.array([[1.0, 4.0]]), np.array([4.0]))
    >>> complex(np.round(r[0, 0], 12))
    (0.5-0.5j)
    """
    w = np.asarray(omega_rad_s, dtype=float)
    if dt_s is None:
        return np.asarray(_horner_jw(nums, w) / _horner_jw(dens, w))
    x = np.exp(1j * w * dt_s)
    num = np.zeros((nums.shape[0], w.size), dtype=complex)
    den = np.zeros((dens.shape[0], w.size), dtype=complex)
    for k in range(nums.shape[1]):  # Horner, all filters and frequencies at once
        num = num * x + nums[:, k : k + 1]
    for k in range(dens.shape[1]):
        den = den * x + dens[:, k : k + 1]
    return np.asarray(num / den)


def _horner_jw(coef: FloatArray, w: FloatArray) -> ComplexArray:
    """Each row's polynomial at ``j w`` by Horner's rule in real arithmetic: a product with
    ``j w`` is ``(re, im) -> (-im w, re w)``, the complex product's own terms (the others
    are products with 0), so the values are the complex Horner's, in a third of the work."""
    re = np.zeros((coef.shape[0], w.size))
    im = np.zeros((coef.shape[0], w.size))
    for k in range(coef.shape[1]):
        re, im = coef[:, k : k + 1] - im * w, re * w
    out = np.empty(re.shape, dtype=complex)
    out.real, out.imag = re, im
    return out


def _times(p: FloatArray, c: FloatArray) -> FloatArray:
    """``np.polymul(p, c)`` (``p`` without leading zeros): the same convolution, without
    ``poly1d``'s round trip."""
    nz = np.flatnonzero(c)
    return np.convolve(p, c[nz[0] :] if nz.size else np.zeros(1))


def filter_polynomials(filt: BendingFilter, dt_s: float | None) -> tuple[FloatArray, FloatArray]:
    """A filter's numerator and denominator in ``s``, or in ``z`` by its bilinear transform.

    Parameters
    ----------
    filt : BendingFilter
        The sections in cascade.
    dt_s : float or None
        The sampling period, s (None: continuous).

    Returns
    -------
    num, den : ndarray
        Highest power first (dimensionless).

    Examples
    --------
    >>> from flexdyn.control.launch.filter_design import BendingFilter, FilterSection
    >>> num, den = filter_polynomials(BendingFilter((FilterSection("lag", 2.0),)), None)
    >>> num.tolist(), den.tolist()
    ([2.0], [1.0, 2.0])
    """
    num, den = np.array([1.0]), np.array([1.0])
    if dt_s is None:
        for sec in filt.sections:
            b, a = sec.coefficients()
            num, den = _times(num, b), _times(den, a)
    elif filt.sections:
        for row in filt.discrete(dt_s).sos:
            num, den = _times(num, row[:3]), _times(den, row[3:])
    return num, den


class CaseCriteria:
    """One case's fixed part of the criteria: its grid, modes, windows and requirements.

    Parameters
    ----------
    grid : ndarray, shape (n_w,)
        The case's frequency grid, rad/s, ascending.
    flexible : sequence of (name, kind, frequency_rad_s)
        The flexible modes, ascending coupled frequencies (rad/s).
    identity : sequence of CoupledMode, optional
        The same modes identified (their damping sizes the windows).
    band : float
        Half-width of each mode's band (a fraction of its frequency, dimensionless).
    requirements : StabilityRequirements
        What the case is judged against.
    """

    def __init__(
        self,
        grid: FloatArray,
        flexible: Sequence[tuple[str, str, float]],
        identity: Sequence[Any] | None,
        band: float,
        requirements: StabilityRequirements,
    ) -> None:
        self.grid = np.asarray(grid, dtype=float)
        self.lg = np.log(self.grid)
        self.dl = np.diff(self.lg)
        self.req = requirements
        freqs = np.asarray([float(f) for _, _, f in flexible], dtype=float)
        lows, highs = mode_bands(freqs.copy(), band)
        self.windows: list[tuple[float, float]] = []
        self.segments: list[tuple[NDArray[np.intp], int]] = []
        self.needs: list[tuple[float, float]] = []
        for j, (_, kind, f) in enumerate(flexible):
            zeta = identity[j].damping_ratio if identity is not None else None
            lo, hi = resonance_window(float(f), zeta, float(lows[j]), float(highs[j]))
            self.windows.append((lo, hi))
            idx = np.flatnonzero((self.grid >= lo) & (self.grid <= hi))
            if idx.size:  # |L| nearest the resonance when there is no local maximum
                near = int(idx[np.argmin(np.abs(self.grid[idx] - f))])
            else:
                near = int(np.argmin(np.abs(self.grid - f)))
            self.segments.append((idx, near))
            self.needs.append(requirements.for_kind(kind))
        # the windows stacked, padded to one length (the padding never an interior point)
        size = max([idx.size for idx, _ in self.segments] + [3])
        self.seg_idx = np.zeros((len(self.segments), size), dtype=np.intp)
        self.seg_inner = np.zeros((len(self.segments), size - 2), dtype=bool)
        for m, (idx, _) in enumerate(self.segments):
            self.seg_idx[m, : idx.size] = idx
            if idx.size >= 3:
                self.seg_inner[m, : idx.size - 2] = True
        self.near = np.array([near for _, near in self.segments], dtype=np.intp)
        self.need_att = np.array([n[0] for n in self.needs], dtype=float)
        self.need_pm = np.array([n[1] for n in self.needs], dtype=float)


def _phase_crossings(
    lw: ComplexArray, lg: FloatArray, dl: FloatArray
) -> tuple[BoolArray, FloatArray, FloatArray]:
    """The phase crossings (mask, w, gain margin ``-1/Re L``) as ``grid_margins`` locates
    them, on the grid's intervals where any row has one (a row's crossings are all kept)."""
    im, re = lw.imag, lw.real
    up, down, left = im > 0, im < 0, re < 0
    cp = ((up[:, :-1] & down[:, 1:]) | (down[:, :-1] & up[:, 1:])) & (left[:, :-1] | left[:, 1:])
    cols = np.flatnonzero(cp.any(axis=0))
    cp = cp[:, cols]
    i0, i1, r0, r1 = im[:, cols], im[:, cols + 1], re[:, cols], re[:, cols + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(cp, i0 / (i0 - i1), 0.0)
        rx = r0 + g * (r1 - r0)
        cp &= rx < 0
        wp = np.exp(lg[cols] + g * dl[cols])
        gm = np.where(cp, -1.0 / np.where(cp, rx, -1.0), 0.0)
    return cp, wp, gm


def _gain_crossings(
    lw: ComplexArray, absmag: FloatArray, lg: FloatArray, dl: FloatArray
) -> tuple[BoolArray, FloatArray, FloatArray]:
    """The 0 dB crossings (mask, w, phase margin in deg) as ``grid_margins`` locates them,
    on the grid's intervals where any row has one: ``log |L|`` and the phase are taken at
    those intervals' ends alone (the unwrapped phase's step between two samples is
    ``numpy.unwrap``'s)."""
    big, small = absmag > 1.0, absmag < 1.0  # the signs of log |L|
    cg = (big[:, :-1] & small[:, 1:]) | (small[:, :-1] & big[:, 1:])
    cols = np.flatnonzero(cg.any(axis=0))
    cg = cg[:, cols]
    with np.errstate(divide="ignore", invalid="ignore"):
        m0, m1 = np.log(absmag[:, cols]), np.log(absmag[:, cols + 1])
        f = np.where(cg, m0 / (m0 - m1), 0.0)
    wc = np.exp(lg[cols] + f * dl[cols])
    p0, p1 = np.angle(-lw[:, cols]), np.angle(-lw[:, cols + 1])
    dd = p1 - p0
    step = np.mod(dd + np.pi, 2 * np.pi) - np.pi
    step[(step == -np.pi) & (dd > 0)] = np.pi
    step = np.where(np.abs(dd) < np.pi, dd, step)
    pm = np.rad2deg(np.angle(np.exp(1j * (p0 + f * step))))
    return cg, wc, pm


def claimed_crossings(
    cp: BoolArray,
    wp: FloatArray,
    gm: FloatArray,
    cpr: BoolArray,
    wpr: FloatArray,
    gmr: FloatArray,
    *,
    rel_frequency: float = 0.1,
    gain_db: float = 3.0,
) -> BoolArray:
    """Row by row, the loop's phase crossings the rigid-only loop's claim: each rigid-only
    crossing takes the loop's nearest within ``rel_frequency`` and ``gain_db``, by
    :func:`~flexdyn.control.launch.criteria.rigid_matches`'s cost (two rigid-only crossings
    may take the same one here; there each takes a crossing not yet taken).

    Parameters
    ----------
    cp, wp, gm : ndarray, shape (S, n)
        The loop's phase-crossing mask, frequencies (rad/s) and gain margins (dimensionless).
    cpr, wpr, gmr : ndarray, shape (S, m)
        The same of the rigid-only loop.
    rel_frequency : float
        The frequency tolerance, a fraction (dimensionless).
    gain_db : float
        The gain-margin tolerance, dB.

    Returns
    -------
    ndarray of bool, shape (S, n)
    """
    claimed = np.zeros_like(cp)
    rr, cc = np.nonzero(cp & (wp > 0) & (gm > 0))  # the loop's crossings, row by row
    r2, k2 = np.nonzero(cpr & (gmr > 0))  # the rigid-only loop's
    if not rr.size or not r2.size:
        return claimed
    # every (rigid-only crossing, loop crossing) pair of one row
    start = np.searchsorted(rr, np.arange(cp.shape[0]))
    counts = np.diff(np.append(start, rr.size))[r2]
    total = int(counts.sum())
    if not total:
        return claimed
    pair_r = np.repeat(np.arange(r2.size), counts)
    first = np.cumsum(counts) - counts
    pair_l = start[r2][pair_r] + np.arange(total) - first[pair_r]
    w_l, g_l = wp[rr, cc], gm[rr, cc]
    w_r, g_r = wpr[r2, k2], gmr[r2, k2]
    with np.errstate(divide="ignore", invalid="ignore"):
        dw = np.abs(np.log(w_l[pair_l] / w_r[pair_r]))
        dg = np.abs((20 * np.log10(g_l))[pair_l] - (20 * np.log10(g_r))[pair_r])
    fit = (dw <= rel_frequency) & (dg <= gain_db)
    cost = np.where(fit, dw / rel_frequency + dg / gain_db, np.inf)
    # each rigid-only crossing's cheapest pair (the lowest frequency of equal costs)
    order = np.lexsort((pair_l, cost, pair_r))
    lead = order[np.flatnonzero(np.diff(pair_r[order], prepend=-1))]
    won = pair_l[lead[np.isfinite(cost[lead])]]
    claimed[rr[won], cc[won]] = True
    return claimed


def grid_verdicts(
    case: CaseCriteria, lw: ComplexArray, stable: BoolArray, rigid_lw: ComplexArray | None = None
) -> tuple[BoolArray, FloatArray]:
    """``(met, surplus)`` of each row of ``lw`` by :func:`~flexdyn.control.launch.criteria.judge`'s
    rules on the case's grid.

    Parameters
    ----------
    case : CaseCriteria
        The case's grid, windows and requirements.
    lw : ndarray of complex, shape (S, n_w)
        The filtered loops' responses on ``case.grid`` (dimensionless).
    stable : ndarray of bool, shape (S,)
        Whether each closed loop is stable.
    rigid_lw : ndarray of complex, shape (S, n_w), optional
        The filtered rigid-only loops' responses (dimensionless): a phase crossing inside a
        mode's window that one of theirs claims (:func:`claimed_crossings`) is the rigid
        body's, as :func:`~flexdyn.control.launch.criteria.judge` has it.

    Returns
    -------
    met : ndarray of bool, shape (S,)
    surplus : ndarray, shape (S,)
        The smallest ``margin / required - 1`` (-1 where the closed loop is unstable).
    """
    lw = np.atleast_2d(np.asarray(lw, dtype=complex))
    ns = lw.shape[0]
    req = case.req
    absmag = np.abs(lw)
    cg, wc, pm = _gain_crossings(lw, absmag, case.lg, case.dl)
    ng = cg.shape[1]
    pos = np.arange(ng)
    any_cg = cg.any(axis=1)
    owned = np.zeros_like(cg)
    surplus = np.full(ns, np.inf)
    met = np.asarray(stable, dtype=bool).copy()
    grid = case.grid
    every = np.arange(ns)
    if case.segments:  # every mode at once: its peak, and the 0 dB crossings around it
        nm = len(case.segments)
        seg = absmag[:, case.seg_idx]  # (S, modes, window)
        mid = seg[:, :, 1:-1]
        inner = (mid >= seg[:, :, :-2]) & (mid >= seg[:, :, 2:]) & (mid > 0) & case.seg_inner
        j = np.argmax(np.where(inner, mid, -np.inf), axis=2)
        modes = np.arange(nm)[None, :]
        at = np.where(inner.any(axis=2), case.seg_idx[:, 1:-1][modes, j], case.near)
        pk = absmag[every[:, None], at]
        wpk = grid[at]
        cgm, wcm = cg[:, None, :], wc[:, None, :]
        below = np.where(cgm & (wcm < wpk[:, :, None]), pos, -1).max(axis=2, initial=-1)
        above = np.where(cgm & (wcm > wpk[:, :, None]), pos, ng).min(axis=2, initial=ng)
        phase = (pk > 1.0) & ((below >= 0) | (above < ng))
        mine = np.zeros((ns, nm, ng), dtype=bool)
        r, m = np.nonzero(phase & (below >= 0))
        mine[r, m, below[r, m]] = True
        r, m = np.nonzero(phase & (above < ng))
        mine[r, m, above[r, m]] = True
        owned = np.asarray(mine.any(axis=1))
        pm_mode = np.where(mine, np.abs(pm)[:, None, :], np.inf).min(axis=2, initial=np.inf)
        att = -20 * np.log10(np.maximum(pk, 1e-300))
        margin = np.where(phase, pm_mode, att)
        need = np.where(phase, case.need_pm, case.need_att)
        surplus = np.minimum(surplus, (margin / need - 1.0).min(axis=1))
        met &= (margin >= need).all(axis=1)
    first = np.argmax(cg, axis=1) if ng else np.zeros(ns, dtype=np.intp)
    rigid = cg & ~owned
    rigid[np.flatnonzero(any_cg), first[any_cg]] = True
    pm_abs = np.where(rigid, np.abs(pm), np.inf).min(axis=1, initial=np.inf)
    top = np.where(any_cg, wc[every, first] if ng else np.inf, np.inf)
    cp, wp, gm = _phase_crossings(lw, case.lg, case.dl)
    resonant = np.zeros_like(cp)
    for lo, hi in case.windows:
        resonant |= (wp >= lo) & (wp <= hi)
    claim = np.flatnonzero((cp & resonant).any(axis=1))  # rows where a claim can change an owner
    if rigid_lw is not None and claim.size:
        cpr, wpr, gmr = _phase_crossings(np.atleast_2d(rigid_lw)[claim], case.lg, case.dl)
        won = claimed_crossings(cp[claim], wp[claim], gm[claim], cpr, wpr, gmr)
        resonant[claim] &= ~won
    keep = cp & ~resonant
    reduce = keep & (gm < 1) & (gm > 0) & (wp <= top[:, None])
    with np.errstate(divide="ignore"):
        aero = -20 * np.log10(np.where(reduce, gm, 0.0).max(axis=1, initial=0.0))  # > 0 dB
        gm_db = 20 * np.log10(np.where(keep & (gm > 1), gm, np.inf).min(axis=1, initial=np.inf))
    for value, required in (
        (gm_db, req.rigid_gain_margin_db),
        (aero, req.aero_gain_margin_db),
        (pm_abs, req.rigid_phase_margin_deg),
    ):
        surplus = np.minimum(surplus, value / required - 1.0)
        met &= value >= required
    return met, np.where(stable, surplus, -1.0)


def closed_loop_stable(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: FloatArray,
    num: FloatArray,
    den: FloatArray,
    *,
    discrete: bool,
) -> NDArray[np.bool_]:
    """Every root of ``1 + F L`` in the left half-plane (inside the unit circle, sampled);
    ``a, b, c, d`` of ``L`` with any leading (case) dimensions, ``F = num / den``."""
    n = den.size - 1
    den_n = den / den[0]
    num_n = np.concatenate([np.zeros(den.size - num.size), num]) / den[0]
    af = np.zeros((n, n))
    bf = np.zeros((n, 1))
    if n:
        af[0, :] = -den_n[1:]
        af[1:, :-1] = np.eye(n - 1)
        bf[0, 0] = 1.0
    cf = (num_n[1:] - num_n[0] * den_n[1:])[None, :]
    df = num_n[0]
    lead = a.shape[:-2]
    na = a.shape[-1]
    big_a = np.zeros((*lead, n + na, n + na))
    big_a[..., :n, :n] = af
    big_a[..., n:, :n] = b @ cf
    big_a[..., n:, n:] = a
    big_b = np.concatenate([np.broadcast_to(bf, (*lead, n, 1)), b * df], axis=-2)
    big_c = np.concatenate([d @ cf, c], axis=-1)
    one = 1.0 + d[..., 0, 0] * df
    ok = np.abs(one) >= 1e-12
    acl = big_a - (big_b @ big_c) / np.where(ok, one, 1.0)[..., None, None]
    ev = np.linalg.eigvals(acl)
    inside = np.all(np.abs(ev) < 1.0, axis=-1) if discrete else np.all(ev.real < 0, axis=-1)
    return np.asarray(inside & ok)


def stable_many(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: FloatArray,
    nums: FloatArray,
    dens: FloatArray,
    *,
    discrete: bool,
) -> NDArray[np.bool_]:
    """:func:`closed_loop_stable` of one loop with each of ``S`` filters ``nums / dens``
    (rows of one length, highest power first): shape ``(S,)``."""
    ns, m = dens.shape[0], dens.shape[1] - 1
    den_n = dens / dens[:, :1]
    num_n = nums / dens[:, :1]
    na = a.shape[-1]
    big_a = np.zeros((ns, m + na, m + na))
    if m:
        big_a[:, 0, :m] = -den_n[:, 1:]
        big_a[:, 1:m, : m - 1] = np.eye(m - 1)
    cf = num_n[:, 1:] - num_n[:, :1] * den_n[:, 1:]  # (S, m)
    df = num_n[:, 0]
    big_a[:, m:, :m] = b[None] @ cf[:, None, :]
    big_a[:, m:, m:] = a
    big_b = np.zeros((ns, m + na, 1))
    if m:
        big_b[:, 0, 0] = 1.0
    big_b[:, m:, :] = b[None] * df[:, None, None]
    big_c = np.concatenate([d[None] @ cf[:, None, :], np.broadcast_to(c, (ns, *c.shape))], axis=-1)
    one = 1.0 + d[0, 0] * df
    ok = np.abs(one) >= 1e-12
    acl = big_a - (big_b @ big_c) / np.where(ok, one, 1.0)[:, None, None]
    ev = np.linalg.eigvals(acl)
    inside = np.all(np.abs(ev) < 1.0, axis=-1) if discrete else np.all(ev.real < 0, axis=-1)
    return np.asarray(inside & ok)


class FilteredLoop:
    """A loop without filter in series with a bending filter: ``L F`` from the two responses.

    Parameters
    ----------
    loop : LaunchLoop or DigitalLoop
        Without a filter.
    filt : BendingFilter
        Run continuous, or by its prewarped bilinear transform when ``loop`` is sampled.
    """

    def __init__(self, loop: Any, filt: Any) -> None:
        self.loop, self.filt = loop, filt
        self.dt: float | None = getattr(loop, "dt_s", None)
        self.num, self.den = filter_polynomials(filt, self.dt)
        self.max_frequency_rad_s = float(loop.max_frequency_rad_s)

    def response(self, omega_rad_s: Any) -> ComplexArray:
        """``L(j w) F(j w)`` (or at ``e^{j w T}``), ``omega_rad_s`` in rad/s."""
        w = np.asarray(omega_rad_s, dtype=float)
        if not self.filt.sections:
            return np.asarray(self.loop.response(w))
        f = self.filt.response(w) if self.dt is None else self.filt.discrete(self.dt).response(w)
        return np.asarray(self.loop.response(w) * f)

    def frequency_poles(self) -> ComplexArray:
        """The loop's and the filter's poles, in ``s``."""
        p = np.roots(self.den).astype(complex)
        if self.dt is not None:
            p = np.log(p[np.abs(p) > 1e-12]) / self.dt
        return np.concatenate([self.loop.frequency_poles(), p])

    def is_stable(self) -> bool:
        """Every root of ``1 + F L`` in the left half-plane (inside the unit circle, sampled)."""
        sys = self.loop.open_loop
        a, b, c, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
        return bool(
            closed_loop_stable(a, b, c, d, self.num, self.den, discrete=self.dt is not None)
        )


#: The quantile of the cases' surpluses that breaks ties in :func:`score_from`.
SCORE_QUANTILE = 0.2


def score_from(met: FloatArray, n_stable: FloatArray, surplus: FloatArray) -> FloatArray:
    """A filter search's score: ``met + (1 + tanh(2 q)) / 2``, ``q`` the 20th percentile of
    the cases' surpluses, or ``-1 - share`` of unstable cases (the cases' margin, not only
    the binding case's, breaks ties between equal counts).

    Parameters
    ----------
    met, n_stable : ndarray, shape (S,)
        Cases met and stable closed loops of each candidate.
    surplus : ndarray, shape (S, n)
        Each case's ``margin / required - 1`` (dimensionless).

    Returns
    -------
    ndarray, shape (S,)

    Examples
    --------
    >>> float(score_from(np.array(3.0), np.array(3.0), np.array([0.0, 0.0, 1.0])))
    3.5
    """
    n = surplus.shape[-1]
    q = np.quantile(surplus, SCORE_QUANTILE, axis=-1)
    q = np.where(n_stable < n, -1.0 - (n - n_stable) / n, q)
    return np.asarray(met + 0.5 * (1 + np.tanh(2 * q)))


def exact_verdict(
    c: LoopCase,
    filt: BendingFilter,
    req: StabilityRequirements,
    rel: StabilityRequirements,
    band: float,
) -> StabilityVerdict:
    """The exact verdict (refined crossings and peaks) of ``c`` with ``filt``: the case's
    loop response times the filter's, the closed loop's roots with the filter in series,
    the rigid-only loop's crossings (when the case has it) times the filter's too.

    Parameters
    ----------
    c : LoopCase
        The case, its loops without a filter.
    filt : BendingFilter
        The filter in series.
    req, rel : StabilityRequirements
        The nominal and the dispersed cases' requirements.
    band : float
        Half-width of each mode's band (a fraction of its frequency, dimensionless).

    Returns
    -------
    StabilityVerdict
    """
    from flexdyn.control.launch.margins import assess_stability

    return assess_stability(
        FilteredLoop(c.loop, filt),
        c.flexible,
        time_s=c.time_s,
        requirements=rel if c.dispersed else req,
        band=band,
        identity=c.identity,
        rigid=None if c.rigid is None else FilteredLoop(c.rigid, filt),
    )
