"""A bending filter found by global search, checked against hand designs and on held-out cases.

:func:`search_filter` scores every candidate filter on a set of loop cases
(frozen times x dispersions, :class:`~flexdyn.control.launch.cases.LoopCase`)
by the criteria of :mod:`~flexdyn.control.launch.criteria` read on a fixed grid
from the cases' unfiltered responses (the filter's response multiplies them) and
the closed loops' eigenvalues: the nominal cases against the nominal
requirements, the dispersed ones against the relaxed set. The score is ::

    score = (cases met) + (1 + tanh(2 q)) / 2,   q = the 20th percentile of the surpluses,

the number of cases that meet every requirement first, then the margin surplus
``margin / required - 1`` of the cases (``-1 - share`` with unstable cases) to break
ties: a low quantile, not the smallest, so that the search buys margin across the
cases rather than on the one binding case. With the worst case alone the search
overfitted a few dispersions per time (notches at 6-8 rad/s on no mode that widened
the binding case's margin and lost rigid phase in fresh dispersions): on the
booster's 15 design cases it beat the hand designs but met fewer held-out cases
(32 of 63 against 42 at seed 0). The quantile and more design dispersions per time
(12 in :func:`~flexdyn.control.launch.flight_filter.design_flight_filter`) keep the held-out
count at or above the best hand design's at seeds 0-3 (not at 4 and 6: the output says so).

1. **The hand designs**: a low-pass and one notch on a coarse grid (the low-pass
   at 7 frequencies from 2 to 30 rad/s and damping 0.5 or 0.7; the notch at every
   flexible mode's coupled frequency in the nominal cases and 5 frequencies from 3 to
   16 rad/s, to 0.1 rad/s, damping 0.3, depth 0.1): what a practitioner tries first, scored on the same cases.
2. **The global search**: scipy's differential evolution (seeded) over a low-pass
   and two notches, in logarithms of their frequencies, dampings and depths. A
   notch of depth near 1 is no notch, so the search ranges over the structures
   "low-pass", "low-pass + notch" and "low-pass + two notches" at once; the best hand
   design is a member of the first population, so the result is at least as good
   on the design cases. Sections the result does not need (a notch whose removal
   does not lower the score) are then pruned. A trial is worked out only while it can
   still beat the member it would replace (an upper bound of its score from the cases
   judged so far, the closed loops' eigenvalues last; ``flexdyn.control.launch.candidates``):
   the search is the one that scores every trial in full (on the booster's 39 design cases
   at seed 0: 21,636 grid verdicts and 8,994 closed loops of the full 42,042).
3. **Validation**: the design and the best hand design are scored on a held-out
   set of cases (other dispersions, other seed), reported beside the design score.

With a sample rate, the cases are the sampled loops
(:class:`~flexdyn.control.launch.digital.DigitalLoop`) and the filter is scored as
flown, by its prewarped bilinear transform: the digital filter is designed.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.launch.candidates import CaseScorer, FilterScore
from flexdyn.control.launch.cases import LoopCase
from flexdyn.control.launch.filter_design import BendingFilter, FilterSection
from flexdyn.control.launch.filter_score import exact_verdict
from flexdyn.control.launch.margins import StabilityRequirements, StabilityVerdict
from flexdyn.display import Displayable
from flexdyn.exceptions import InputError

__all__ = ["FilterScore", "FilterSearch", "hand_designs", "score_filter", "search_filter"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def score_filter(
    cases: Sequence[LoopCase],
    filt: BendingFilter,
    *,
    requirements: StabilityRequirements | None = None,
    relaxed: StabilityRequirements | None = None,
    band: float = 0.25,
) -> FilterScore:
    """The score of ``filt`` on ``cases`` (see the module docstring).

    Parameters
    ----------
    cases : sequence of LoopCase
        Without a filter; continuous or all sampled at one rate.
    filt : BendingFilter
    requirements, relaxed : StabilityRequirements, optional
        For the nominal and the dispersed cases (default 6 dB / 30 deg and 3 dB / 20 deg).
    band : float
    """
    return CaseScorer(
        cases,
        requirements or StabilityRequirements(),
        relaxed or StabilityRequirements.relaxed_default(),
        band,
    ).score(filt)


def hand_designs(
    cases: Sequence[LoopCase], nyquist_rad_s: float = np.inf, *, notch: bool = True
) -> list[BendingFilter]:
    """The coarse grid of low-pass + one notch designs (see the module docstring).

    Parameters
    ----------
    cases : sequence of LoopCase
        The nominal cases' flexible modes place notches.
    nyquist_rad_s : float
        Sections at or above 0.9 of it are left out, rad/s.
    notch : bool
        False: the low-passes alone.
    """
    modes = sorted({round(f, 1) for c in cases if not c.dispersed for _, _, f in c.flexible})
    notches = sorted(set(modes) | {round(float(x), 1) for x in np.geomspace(3.0, 16.0, 5)})
    lows = np.geomspace(2.0, 30.0, 7)
    out = []
    for wl in lows:
        for zl in (0.5, 0.7):
            if not notch:
                if wl < 0.9 * nyquist_rad_s:
                    out.append(BendingFilter((FilterSection("lowpass", float(wl), zl),)))
                continue
            for wn in notches:
                if max(wl, wn) < 0.9 * nyquist_rad_s:
                    out.append(
                        BendingFilter(
                            (
                                FilterSection("lowpass", float(wl), zl),
                                FilterSection("notch", float(wn), 0.3, 0.1),
                            )
                        )
                    )
    return out


@dataclass(frozen=True, eq=False, repr=False)
class FilterSearch(Displayable):
    """The searched filter, the best hand design, and both on the design and held-out cases.

    Attributes
    ----------
    filter, best_hand : BendingFilter
    design, hand_design, held_out, hand_held_out : FilterScore
        The filter's and the best hand design's scores on the design cases and on
        the held-out ones.
    unfiltered : FilterScore
        No filter, on the design cases.
    verdicts : tuple of StabilityVerdict
        The filter's exact verdicts on the design cases.
    labels : tuple of str
    n_hand : int
        Hand designs tried.
    evaluations : int
    seed : int
    sample_rate_hz : float or None
        The rate the filter was designed for, Hz (None: the continuous loop).
    seconds, cpu_seconds : float
        Wall and processor time of the search (the cases' assembly apart), s.
    """

    filter: BendingFilter
    best_hand: BendingFilter
    design: FilterScore
    hand_design: FilterScore
    held_out: FilterScore
    hand_held_out: FilterScore
    unfiltered: FilterScore
    verdicts: tuple[StabilityVerdict, ...]
    labels: tuple[str, ...]
    n_hand: int
    evaluations: int
    seed: int
    sample_rate_hz: float | None
    seconds: float
    cpu_seconds: float = float("nan")

    @property
    def beats_hand(self) -> bool:
        """At least as good as the best hand design on the design cases."""
        return bool(self.design.score >= self.hand_design.score)  # a plain bool for JSON

    @property
    def holds_out(self) -> bool:
        """Meets at least as many held-out cases as the best hand design."""
        return bool(self.held_out.met >= self.hand_held_out.met)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: both filters, their scores, the search's cost and every case's verdict."""
        return {
            "filter": self.filter.to_dict(),
            "best_hand_design": self.best_hand.to_dict(),
            "design_score": self.design.to_dict(),
            "hand_design_score": self.hand_design.to_dict(),
            "held_out_score": self.held_out.to_dict(),
            "hand_held_out_score": self.hand_held_out.to_dict(),
            "unfiltered_score": self.unfiltered.to_dict(),
            "at_least_as_good_as_hand": self.beats_hand,
            "held_out_at_least_as_good_as_hand": self.holds_out,
            "hand_designs_tried": self.n_hand,
            "evaluations": self.evaluations,
            "seed": self.seed,
            "sample_rate_hz": self.sample_rate_hz,
            "seconds": self.seconds,
            "cpu_seconds": self.cpu_seconds,
            "cases": [
                {"label": lb, **v.to_dict()}
                for lb, v in zip(self.labels, self.verdicts, strict=True)
            ],
        }

    def _summary(self) -> str:
        return (
            f"{self.filter._summary()}: design {self.design.text()}, held-out "
            f"{self.held_out.text()}; best hand design {self.hand_design.text()}"
        )

    def _table(self) -> dict[str, object]:
        return {
            "filter": ["searched", "best hand design", "none"],
            "design_met": [self.design.met, self.hand_design.met, self.unfiltered.met],
            "design_worst_surplus": [
                self.design.worst_surplus,
                self.hand_design.worst_surplus,
                self.unfiltered.worst_surplus,
            ],
            "held_out_met": [self.held_out.met, self.hand_held_out.met, float("nan")],
        }


_LOG_BOUNDS = {
    "lowpass": [(2.0, 40.0), (0.2, 1.2)],
    "notch": [(2.0, 20.0), (0.05, 1.0), (0.01, 1.0)],
}


def _pack(filt: BendingFilter) -> FloatArray:
    x = []
    for sec in filt.sections:
        x.append(np.log(sec.frequency_rad_s))
        x.append(np.log(sec.damping_ratio))
        if sec.kind == "notch":
            x.append(np.log(sec.depth))
    return np.array(x)


def _superstructure(best_hand: BendingFilter, notches: int = 2) -> BendingFilter:
    """The hand design with inactive notches (depth 1) up to ``notches``: the search's start."""
    lp, *given = best_hand.sections
    out = [lp, *given[:notches]]
    at = given[0].frequency_rad_s if given else lp.frequency_rad_s / 2
    while len(out) < notches + 1:
        at = float(np.clip(at * 2.0, 2.0, 20.0))
        out.append(FilterSection("notch", at, 0.3, 1.0))
    return BendingFilter(tuple(out))


def _unpack(x: FloatArray) -> BendingFilter:
    v = np.exp(np.asarray(x, dtype=float))
    out = [FilterSection("lowpass", float(v[0]), float(v[1]))]
    for k in range(2, v.size, 3):
        out.append(FilterSection("notch", float(v[k]), float(v[k + 1]), float(min(v[k + 2], 1.0))))
    return BendingFilter(tuple(out))


def _bounds(nyquist: float, notches: int = 2) -> list[tuple[float, float]]:
    out = []
    for kind in ("lowpass", *("notch",) * notches):
        for k, (lo, hi) in enumerate(_LOG_BOUNDS[kind]):
            if k == 0:
                hi = min(hi, 0.9 * nyquist)
            out.append((float(np.log(lo)), float(np.log(hi))))
    return out


def _prune(
    scorer: CaseScorer, filt: BendingFilter, best: float
) -> tuple[BendingFilter, FilterScore]:
    """Drop notches (shallow first) while the score does not fall."""
    current, current_score = filt, scorer.score(filt)
    for _ in range(2):
        notches = [k for k, s in enumerate(current.sections) if s.kind == "notch"]
        if not notches:
            break
        k = max(notches, key=lambda i: current.sections[i].depth)
        trial = BendingFilter(tuple(s for i, s in enumerate(current.sections) if i != k))
        sc = scorer.score(trial)
        if sc.score >= current_score.score - 1e-12 and sc.score >= best - 1e-12:
            current, current_score = trial, sc
        else:
            break
    return current, current_score


def _callback_has_result() -> bool:
    """scipy >= 1.12 passes differential evolution's callback an ``intermediate_result``
    (its population's energies among them, read with ``getattr``; older scipy: no
    targets, every score in full)."""
    import scipy

    major, minor = (int(x) for x in scipy.__version__.split(".")[:2])
    return (major, minor) >= (1, 12)


def search_filter(
    cases: Sequence[LoopCase],
    held_out: Sequence[LoopCase],
    *,
    requirements: StabilityRequirements | None = None,
    relaxed: StabilityRequirements | None = None,
    band: float = 0.25,
    seed: int = 0,
    maxiter: int = 20,
    popsize: int = 5,
    notches: int = 2,
) -> FilterSearch:
    """Hand designs, then a global search, then the held-out check (see the module docstring).

    Parameters
    ----------
    cases : sequence of LoopCase
        The design cases, without a filter (continuous, or all sampled at one rate).
    held_out : sequence of LoopCase
        Cases the search never sees (other dispersions).
    requirements, relaxed : StabilityRequirements, optional
        For the nominal and the dispersed cases.
    band : float
        Half-width of each mode's band (fraction of its frequency).
    seed, maxiter, popsize : int
        Of scipy's ``differential_evolution`` (the same seed gives the same design).
    notches : int
        The most notches beside the low-pass (0, 1 or 2; 0: the hand designs and the search
        are low-passes alone).

    Returns
    -------
    FilterSearch
    """
    from scipy.optimize import differential_evolution

    t0, c0 = time.perf_counter(), time.process_time()
    req = requirements or StabilityRequirements()
    rel = relaxed or StabilityRequirements.relaxed_default()
    scorer = CaseScorer(cases, req, rel, band)
    nyquist = np.inf if scorer.dt is None else np.pi / scorer.dt
    if notches not in (0, 1, 2):
        raise InputError(f"notches = {notches}: search 0, 1 or 2 notches beside the low-pass")
    hands = hand_designs(cases, nyquist, notch=notches > 0)
    if not hands:
        raise InputError("no hand design fits below the Nyquist frequency: raise the sample rate")
    k = scorer.best(hands)  # every hand design on the grid, the best ones' stability first
    best_hand, hand_score = hands[k], scorer.score(hands[k])
    bounds = _bounds(nyquist, notches)
    start = _superstructure(best_hand, notches)
    x0 = np.clip(_pack(start), [b[0] for b in bounds], [b[1] for b in bounds])
    dim = len(bounds)

    # the population's energies after each generation: trial i replaces member i when it
    # scores at least as well, so a trial that cannot is left undecided (CaseScorer.scores)
    targets: list[FloatArray] = []

    def cost(x: FloatArray) -> FloatArray:  # x: (dim, S), the whole population at once
        filters = [_unpack(col) for col in np.asarray(x).reshape(dim, -1).T]
        beat = -targets[-1] if targets and targets[-1].size == len(filters) else None
        return -scorer.scores(filters, beat)

    def generation(intermediate_result: Any) -> None:  # scipy calls it by this name
        energies = getattr(intermediate_result, "population_energies", None)
        targets[:] = [] if energies is None else [np.array(energies, dtype=float)]

    res = differential_evolution(
        cost,
        bounds,
        x0=x0,
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        tol=1e-8,
        polish=False,
        updating="deferred",
        vectorized=True,
        init="latinhypercube",
        callback=generation if _callback_has_result() else None,
    )
    found = _unpack(res.x)
    if -res.fun < hand_score.score:  # cannot happen with x0 in the population; kept honest
        found = start
    filt, design = _prune(scorer, found, max(-float(res.fun), hand_score.score))
    unfiltered = scorer.score(BendingFilter())
    hold = CaseScorer(held_out, req, rel, band) if held_out else None
    held = hold.score(filt) if hold else design
    hand_held = hold.score(best_hand) if hold else hand_score
    exact = tuple(exact_verdict(c, filt, req, rel, band) for c in cases)
    return FilterSearch(
        filter=filt,
        best_hand=best_hand,
        design=design,
        hand_design=hand_score,
        held_out=held,
        hand_held_out=hand_held,
        unfiltered=unfiltered,
        verdicts=exact,
        labels=tuple(c.label for c in cases),
        n_hand=len(hands),
        evaluations=scorer.count + (hold.count if hold else 0),
        seed=seed,
        sample_rate_hz=None if scorer.dt is None else 1.0 / scorer.dt,
        seconds=time.perf_counter() - t0,
        cpu_seconds=time.process_time() - c0,
    )
