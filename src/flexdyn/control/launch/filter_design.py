"""Bending filters in second-order sections, and their design by constrained optimisation.

A :class:`BendingFilter` is a cascade of sections, each a ratio of quadratics in ``s``, DC gain 1:

* ``lag``      ``w / (s + w)`` (first order, as TN D-3109's filter);
* ``lowpass``  ``w^2 / (s^2 + 2 zeta w s + w^2)``;
* ``notch``    ``(s^2 + 2 depth zeta w s + w^2) / (s^2 + 2 zeta w s + w^2)`` (gain depth < 1 at w);
* ``leadlag``  ``(1 + s / w_z) / (1 + s / w_p)`` with ``w_z = w / sqrt(ratio)``,
  ``w_p = w sqrt(ratio)`` (``ratio`` > 1: lead centred on ``w``).

Its discrete form at the flight computer's rate is the bilinear transform of
each section with the frequency prewarped to the section's own ``w`` (the
package's :class:`~flexdyn.control.filters.DiscreteFilter`, scipy's SOS rows).

:func:`design_filter` chooses the sections' parameters to maximise the smallest margin surplus
(margin / required - 1) of the bending and slosh modes over a set of loop cases (frozen times x
dispersions), subject to the rigid-body gain and phase margins meeting their requirements (or,
where the unfiltered loop already falls short, not falling below its own) and the rigid-body
crossover staying at least ``keep_bandwidth`` of the unfiltered one (steep penalties), every closed
loop stable: scipy's differential evolution, seeded, so that the design is reproducible. Each
candidate is judged on a fixed frequency grid from the cases' unfiltered responses (the filter's
response multiplies them), with the crossings located by interpolation and the closed loop's
stability from its eigenvalues; the chosen design is then judged again by the exact
:func:`~flexdyn.control.launch.margins.assess_stability`.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.control.launch.cases import LoopCase
from flexdyn.control.launch.margins import describe_margin
from flexdyn.display import Displayable
from flexdyn.exceptions import InputError

if TYPE_CHECKING:
    import control

    from flexdyn.control.filters import DiscreteFilter
    from flexdyn.control.launch.margins import StabilityRequirements, StabilityVerdict

__all__ = ["BendingFilter", "FilterDesign", "FilterSection", "design_filter"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
KINDS = ("lag", "lowpass", "notch", "leadlag")


@dataclass(frozen=True)
class FilterSection(Displayable):
    """One second-order section (see the module docstring).

    Parameters
    ----------
    kind : {"lag", "lowpass", "notch", "leadlag"}
        The section's form (see the module docstring).
    frequency_rad_s : float
        Its frequency ``w``, rad/s (a lag's break, a low-pass's or notch's centre, a lead-lag's
        geometric centre).
    damping_ratio : float
        Damping ratio ``zeta`` (dimensionless) of a low-pass or notch.
    depth : float
        A notch's attenuation at ``w`` (dimensionless, < 1).
    ratio : float
        A lead-lag's pole-to-zero frequency ratio (dimensionless, > 1 for lead).
    """

    kind: str
    frequency_rad_s: float
    damping_ratio: float = 0.7
    depth: float = 0.1
    ratio: float = 2.0

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InputError(f"filter section kind {self.kind!r}: allowed {', '.join(KINDS)}")
        for name in ("frequency_rad_s", "damping_ratio", "depth", "ratio"):
            v = float(getattr(self, name))
            if not np.isfinite(v) or v <= 0:
                raise InputError(f"filter section {name} = {v!r}: must be a number > 0")

    def coefficients(self) -> tuple[FloatArray, FloatArray]:
        """``(b, a)``: numerator and denominator in ``s`` (``[s^2, s, 1]``)."""
        w, z = self.frequency_rad_s, self.damping_ratio
        if self.kind == "lag":
            return np.array([0.0, 0.0, w]), np.array([0.0, 1.0, w])
        if self.kind == "lowpass":
            return np.array([0.0, 0.0, w * w]), np.array([1.0, 2 * z * w, w * w])
        if self.kind == "notch":
            return np.array([1.0, 2 * self.depth * z * w, w * w]), np.array([1.0, 2 * z * w, w * w])
        r = np.sqrt(self.ratio)
        return np.array([0.0, r / w, 1.0]), np.array([0.0, 1.0 / (w * r), 1.0])

    def to_dict(self) -> dict[str, object]:
        """JSON-ready section: its kind, frequency (rad/s) and the parameters its kind uses."""
        d: dict[str, object] = {"kind": self.kind, "frequency_rad_s": self.frequency_rad_s}
        if self.kind in ("lowpass", "notch"):
            d["damping_ratio"] = self.damping_ratio
        if self.kind == "notch":
            d["depth"] = self.depth
        if self.kind == "leadlag":
            d["ratio"] = self.ratio
        return d


@dataclass(frozen=True, repr=False)
class BendingFilter(Displayable):
    """A cascade of :class:`FilterSection` (no sections: the unit filter).

    Parameters
    ----------
    sections : tuple of FilterSection
        The sections in cascade, each of unit DC gain.
    """

    sections: tuple[FilterSection, ...] = ()

    def response(self, omega_rad_s: ArrayLike) -> ComplexArray:
        """``F(j w)``.

        Parameters
        ----------
        omega_rad_s : array_like
            Frequencies, rad/s, any shape.
        """
        s = 1j * np.asarray(omega_rad_s, dtype=float)
        out = np.ones(s.shape, dtype=complex)
        for sec in self.sections:
            b, a = sec.coefficients()
            (b2, b1, b0), (a2, a1, a0) = b.tolist(), a.tolist()
            # np.polyval's Horner steps written out: the same arithmetic, without its overhead
            # (the filter is evaluated point by point when the exact margins are refined)
            out *= ((b2 * s + b1) * s + b0) / ((a2 * s + a1) * s + a0)
        return out

    def sos(self) -> FloatArray:
        """The analog sections as rows ``[b2, b1, b0, a2, a1, a0]`` (coefficients of ``s^2, s, 1``)."""
        return np.array([np.concatenate(sec.coefficients()) for sec in self.sections]).reshape(
            -1, 6
        )

    def to_control(self) -> control.TransferFunction:
        """The cascade as one python-control ``TransferFunction``."""
        import control

        out = control.tf([1.0], [1.0])
        for sec in self.sections:
            b, a = sec.coefficients()
            out = out * control.tf(np.trim_zeros(b, "f"), np.trim_zeros(a, "f"))
        return out

    def discrete(self, dt_s: float) -> DiscreteFilter:
        """The bilinear transform at sampling period ``dt_s``, each section prewarped at its ``w``.

        Parameters
        ----------
        dt_s : float
            Sampling period, s.
        """
        from scipy import signal

        from flexdyn.control.filters import DiscreteFilter

        if not np.isfinite(dt_s) or dt_s <= 0:
            raise InputError(f"dt_s = {dt_s}: must be a number > 0")
        rows = []
        for sec in self.sections:
            w = sec.frequency_rad_s
            if w * dt_s >= np.pi:
                raise InputError(
                    f"section at {w:g} rad/s is above the Nyquist frequency {np.pi / dt_s:g} rad/s"
                )
            b, a = sec.coefficients()
            fs = w / np.tan(w * dt_s / 2) / 2  # prewarp: exact response at w
            bz, az = signal.bilinear(np.trim_zeros(b, "f"), np.trim_zeros(a, "f"), fs=fs)
            bz = np.concatenate([bz, np.zeros(3 - bz.size)])
            az = np.concatenate([az, np.zeros(3 - az.size)])
            rows.append(np.concatenate([bz / az[0], az / az[0]]))
        return DiscreteFilter(np.array(rows).reshape(-1, 6), float(dt_s), "bilinear")

    def to_dict(self) -> dict[str, object]:
        """JSON-ready filter: the list of its sections' :meth:`FilterSection.to_dict`."""
        return {"sections": [s.to_dict() for s in self.sections]}

    def _summary(self) -> str:
        parts = [f"{s.kind} {s.frequency_rad_s:.4g} rad/s" for s in self.sections]
        return ", ".join(parts) or "no sections (unit filter)"

    def _table(self) -> dict[str, object]:
        return {
            "kind": [s.kind for s in self.sections],
            "frequency_rad_s": [s.frequency_rad_s for s in self.sections],
            "damping_ratio": [s.damping_ratio for s in self.sections],
            "depth": [s.depth for s in self.sections],
            "ratio": [s.ratio for s in self.sections],
        }


@dataclass(frozen=True, eq=False, repr=False)
class FilterDesign(Displayable):
    """A designed bending filter and the verdicts it gets.

    Attributes
    ----------
    filter : BendingFilter
    start : BendingFilter
        The rule-of-thumb design the optimiser started from.
    verdicts : tuple of StabilityVerdict
        The exact verdict of every case with the filter.
    verdicts_unfiltered : tuple of StabilityVerdict
        The same without it.
    labels : tuple of str
    worst_surplus : float
        The smallest ``margin / required - 1`` over the cases (the objective, exact).
    evaluations : int
    seed : int
    """

    filter: BendingFilter
    start: BendingFilter
    verdicts: tuple[StabilityVerdict, ...]
    verdicts_unfiltered: tuple[StabilityVerdict, ...]
    labels: tuple[str, ...]
    worst_surplus: float
    evaluations: int
    seed: int

    def binding(self, filtered: bool = True) -> tuple[str, tuple[str, float, float, str]]:
        """``(case label, (what, margin, required, unit))`` of the smallest surplus.

        Parameters
        ----------
        filtered : bool
            The binding case with the designed filter (True) or without any filter (False).
        """
        vs = self.verdicts if filtered else self.verdicts_unfiltered
        k = int(np.argmin([v.surplus for v in vs]))
        return self.labels[k], vs[k].worst

    def to_dict(self) -> dict[str, object]:
        """JSON-ready design: the filter, and with and without it the binding case, its margin against the requirement and whether every case is met."""

        def side(filtered: bool) -> dict[str, object]:
            label, (what, margin, required, unit) = self.binding(filtered)
            vs = self.verdicts if filtered else self.verdicts_unfiltered
            return {
                "binding_case": label,
                "binding": {"what": what, "margin": margin, "required": required, "unit": unit},
                "all_met": all(v.met for v in vs),
                "all_stable": all(v.stable for v in vs),
                "cases": [
                    {"label": lb, **v.to_dict()} for lb, v in zip(self.labels, vs, strict=True)
                ],
            }

        return {
            "filter": self.filter.to_dict(),
            "start": self.start.to_dict(),
            "worst_surplus": self.worst_surplus,
            "evaluations": self.evaluations,
            "seed": self.seed,
            "after": side(True),
            "before": side(False),
        }

    def _summary(self) -> str:
        label, worst = self.binding()
        return f"{self.filter._summary()}; binding {describe_margin(worst)} at {label}"

    def _table(self) -> dict[str, object]:
        return {
            "case": list(self.labels),
            "surplus_before": [v.surplus for v in self.verdicts_unfiltered],
            "surplus_after": [v.surplus for v in self.verdicts],
            "stable_after": [v.stable for v in self.verdicts],
        }


def rule_of_thumb(cases: Sequence[LoopCase]) -> BendingFilter:
    """A starting design: a second-order low-pass at the geometric mean of the rigid crossover
    and the lowest bending frequency, and a notch on the lowest mode above the low-pass.

    The common practice (NASA SP-8036; Jang et al. 2008): phase-stabilise the first
    bending mode with the low-pass's lag kept small at crossover, gain-stabilise the
    higher modes with the low-pass's roll-off and a notch.
    """
    crossover, bending = [], []
    for c in cases:
        w = np.geomspace(1e-2, 1e3, 3000)
        mag = np.abs(c.loop.response(w))
        above = np.flatnonzero(mag >= 1)
        if above.size:
            crossover.append(float(w[above[-1]] if above[-1] < w.size - 1 else w[-1]))
        bending += [f for _, kind, f in c.flexible if kind == "bending"]
    if not bending:
        raise InputError("the cases have no bending mode to filter")
    wc = min(crossover) if crossover else 1.0
    w1 = min(bending)
    sections = [FilterSection("lowpass", float(np.sqrt(wc * max(w1, wc))) * 2.0, 0.5)]
    higher = sorted(f for f in set(bending) if f > 1.5 * w1)
    if higher:
        sections.append(FilterSection("notch", float(higher[0]), 0.3, 0.1))
    return BendingFilter(tuple(sections))


class _Evaluator:
    """Each case's unfiltered response on one grid and the pieces of its closed loop."""

    def __init__(
        self, cases: Sequence[LoopCase], requirements: StabilityRequirements, band: float
    ) -> None:
        from flexdyn.control.frequency import frequency_grid

        self.cases, self.req, self.band = list(cases), requirements, band
        top = 5.0 * max([f for c in cases for _, _, f in c.flexible] + [10.0])
        self.grids, self.resp, self.ss = [], [], []
        for c in self.cases:
            sys = c.loop.open_loop
            # the loop's lightly damped poles, and a log grid fine enough for the filter's
            # own (damping >= 0.2) peaks, which the loop's poles do not place
            grid = np.union1d(
                frequency_grid(np.linalg.eigvals(np.asarray(sys.A, dtype=float)), w_max=top),
                np.geomspace(1e-2, top, 2000),
            )
            self.grids.append(grid)
            self.resp.append(c.loop.response(grid))
            self.ss.append(tuple(np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D)))
        self.count = 0
        # the rigid margins to keep: the requirement, or the unfiltered loop's own if lower
        self.targets = []
        for c, grid, lw in zip(self.cases, self.grids, self.resp, strict=True):
            v = self._verdict(c, grid, lw)
            self.targets.append(
                (
                    min(requirements.rigid_gain_margin_db, v.rigid_gain_margin_db),
                    min(requirements.rigid_phase_margin_deg, abs(v.rigid_phase_margin_deg)),
                )
            )

    def _verdict(self, c: LoopCase, grid: FloatArray, ll: ComplexArray) -> StabilityVerdict:
        from flexdyn.control.launch.margins import grid_margins, verdict_from

        return verdict_from(
            grid_margins(ll, grid),
            functools.partial(_grid_peak, grid, ll),
            ll,
            c.flexible,
            band=self.band,
            requirements=self.req,
            time_s=c.time_s,
            stable=True,
        )

    def crossover(self, filt: BendingFilter | None) -> float:
        """The lowest rigid-body crossover over the cases (rad/s)."""
        from flexdyn.control.launch.margins import grid_margins

        out = []
        for grid, lw in zip(self.grids, self.resp, strict=True):
            f = np.ones(grid.size) if filt is None else filt.response(grid)
            wc = grid_margins(lw * f, grid).gain_crossover_rad_s
            out.append(float(wc[0]) if wc.size else 0.0)
        return min(out)

    def worst(self, filt: BendingFilter) -> tuple[float, float]:
        """``(flexible, rigid)``: the smallest margin surplus of the flexible modes over the
        cases, and how far the rigid body's margins fall short of their requirements (0 when
        met), on the grid. An unstable case scores ``-1 - (share of unstable cases)``."""

        self.count += 1
        flex, short = np.inf, 0.0
        num, den = _ss(filt)
        unstable = 0
        for c, grid, lw, (a, b, cc, d), (gm0, pm0) in zip(
            self.cases, self.grids, self.resp, self.ss, self.targets, strict=True
        ):
            ll = lw * filt.response(grid)
            if not _stable(a, b, cc, d, num, den):
                unstable += 1
                continue
            v = self._verdict(c, grid, ll)
            flex = min([flex, *(m.surplus for m in v.modes)])
            short = max(
                short,
                max(0.0, 1.0 - v.rigid_gain_margin_db / gm0) if gm0 > 0 else 0.0,
                max(0.0, 1.0 - abs(v.rigid_phase_margin_deg) / pm0) if pm0 > 0 else 0.0,
            )
        if unstable:
            return -1.0 - unstable / len(self.cases), 1.0
        return float(flex), float(short)


def _grid_peak(
    grid: FloatArray, lw: ComplexArray, lo: float, hi: float, w0: float
) -> tuple[float, float]:
    """The resonance peak of ``|L|`` on the grid points in ``[lo, hi]`` (see
    :func:`~flexdyn.control.launch.criteria.grid_resonance_peak`)."""
    from flexdyn.control.launch.criteria import grid_resonance_peak

    return grid_resonance_peak(grid, lw, lo, hi, w0)


def _ss(filt: BendingFilter) -> tuple[FloatArray, FloatArray]:
    """Numerator and denominator polynomials of the cascade."""
    num, den = np.array([1.0]), np.array([1.0])
    for sec in filt.sections:
        b, a = sec.coefficients()
        num, den = np.polymul(num, np.trim_zeros(b, "f")), np.polymul(den, np.trim_zeros(a, "f"))
    return num, den


def _stable(
    a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray, num: FloatArray, den: FloatArray
) -> bool:
    """All roots of ``1 + F(s) L(s)`` in the left half-plane (F in controllable form)."""
    n = den.size - 1
    den_n = den / den[0]
    num_n = np.concatenate([np.zeros(den.size - num.size), num]) / den[0]
    if n == 0:
        af, bf, cf, df = (
            np.zeros((0, 0)),
            np.zeros((0, 1)),
            np.zeros((1, 0)),
            np.array([[num_n[0]]]),
        )
    else:
        af = np.zeros((n, n))
        af[0, :] = -den_n[1:]
        af[1:, :-1] = np.eye(n - 1)
        bf = np.zeros((n, 1))
        bf[0, 0] = 1.0
        cf = (num_n[1:] - num_n[0] * den_n[1:])[None, :]
        df = np.array([[num_n[0]]])
    # series F -> L, then unity negative feedback
    na = a.shape[0]
    big_a = np.block([[af, np.zeros((n, na))], [b @ cf, a]])
    big_b = np.vstack([bf, b @ df])
    big_c = np.hstack([d @ cf, c])
    big_d = d @ df
    if abs(1.0 + big_d[0, 0]) < 1e-12:
        return False
    acl = big_a - big_b @ big_c / (1.0 + big_d[0, 0])
    return bool(np.all(np.linalg.eigvals(acl).real < 0))


def _pack(
    start: BendingFilter,
) -> tuple[FloatArray, list[tuple[float, float]], list[tuple[int, str]]]:
    """Free parameters (logarithms) of the start design, their bounds and where they go."""
    x, bounds, where = [], [], []
    for k, sec in enumerate(start.sections):
        names = {
            "lag": ["frequency_rad_s"],
            "lowpass": ["frequency_rad_s", "damping_ratio"],
            "notch": ["frequency_rad_s", "damping_ratio", "depth"],
            "leadlag": ["frequency_rad_s", "ratio"],
        }[sec.kind]
        for name in names:
            v = float(getattr(sec, name))
            lo, hi = {
                "frequency_rad_s": (v / 2.5, v * 2.5),
                "damping_ratio": (0.2, 1.2),
                "depth": (0.01, 0.9),
                "ratio": (1.01, 20.0),
            }[name]
            x.append(np.log(v))
            bounds.append((np.log(lo), np.log(hi)))
            where.append((k, name))
    return np.array(x), bounds, where


def _unpack(start: BendingFilter, x: FloatArray, where: list[tuple[int, str]]) -> BendingFilter:
    secs = list(start.sections)
    for v, (k, name) in zip(x, where, strict=True):
        secs[k] = replace(secs[k], **{name: float(np.exp(v))})  # type: ignore[arg-type]
    return BendingFilter(tuple(secs))


def design_filter(
    cases: Sequence[LoopCase],
    *,
    start: BendingFilter | None = None,
    requirements: StabilityRequirements | None = None,
    keep_bandwidth: float = 0.8,
    band: float = 0.25,
    seed: int = 0,
    maxiter: int = 40,
    popsize: int = 12,
) -> FilterDesign:
    """The bending filter that maximises the worst margin surplus over ``cases``.

    Parameters
    ----------
    cases : sequence of LoopCase
        Frozen times and dispersions, each loop without a filter.
    start : BendingFilter, optional
        The sections to tune (default ``rule_of_thumb``); their kinds stay, their
        parameters move within bounds (frequencies x/÷ 2.5).
    requirements : StabilityRequirements, optional
        The margins each mode must meet (default: :class:`~flexdyn.control.launch.margins.StabilityRequirements`'s).
    keep_bandwidth : float
        The rigid-body crossover must stay above this fraction of the unfiltered one.
    band : float
        Half-width of each mode's band (:func:`~flexdyn.control.launch.margins.assess_stability`).
    seed, maxiter, popsize : int
        Of scipy's ``differential_evolution`` (the same seed gives the same design).

    Returns
    -------
    FilterDesign
    """
    from scipy.optimize import differential_evolution

    from flexdyn.control.launch.margins import StabilityRequirements, assess_stability

    if not cases:
        raise InputError("design_filter needs at least one loop case")
    if not 0 < keep_bandwidth <= 1:
        raise InputError(f"keep_bandwidth = {keep_bandwidth}: must lie in (0, 1]")
    req = requirements or StabilityRequirements()
    first = start or rule_of_thumb(cases)
    ev = _Evaluator(cases, req, band)
    floor = keep_bandwidth * ev.crossover(None)
    x0, bounds, where = _pack(first)

    def cost(x: FloatArray) -> float:
        filt = _unpack(first, x, where)
        flex, rigid_short = ev.worst(filt)
        bandwidth_short = max(0.0, floor - ev.crossover(filt)) / max(floor, 1e-12)
        return -flex + 100.0 * (rigid_short + bandwidth_short)

    if x0.size:
        res = differential_evolution(
            cost,
            bounds,
            x0=x0,
            seed=seed,
            maxiter=maxiter,
            popsize=popsize,
            tol=1e-6,
            polish=False,
            updating="immediate",
        )
        best = _unpack(first, res.x, where)
    else:
        best = first
    exact = tuple(
        assess_stability(
            replace(c.loop, filter=best.to_control()),
            c.flexible,
            time_s=c.time_s,
            requirements=req,
            band=band,
            rigid=None if c.rigid is None else replace(c.rigid, filter=best.to_control()),
        )
        for c in cases
    )
    before = tuple(
        assess_stability(
            c.loop, c.flexible, time_s=c.time_s, requirements=req, band=band, rigid=c.rigid
        )
        for c in cases
    )
    return FilterDesign(
        filter=best,
        start=first,
        verdicts=exact,
        verdicts_unfiltered=before,
        labels=tuple(c.label for c in cases),
        worst_surplus=min(v.surplus for v in exact),
        evaluations=ev.count,
        seed=seed,
    )
