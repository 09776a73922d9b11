"""Candidate bending filters scored on a set of loop cases, lazily where a search allows it.

:class:`CaseScorer` holds what the cases do not change between candidates (their
unfiltered responses on fixed grids, their open loops' matrices, the criteria's windows)
and scores filters two ways: :meth:`CaseScorer.score`, case by case through
:func:`~flexdyn.control.launch.criteria.judge`, and :meth:`CaseScorer.scores`, many
filters at once as broadcast arrays (:mod:`~flexdyn.control.launch.filter_score`). The two
give the same number.

A search does not need every candidate's score, only whether it beats another:
differential evolution keeps a trial when it scores at least its target, and the best
hand design is the largest score. So :meth:`CaseScorer.scores` takes the scores to
``beat`` and works out a candidate only while it can still reach its own. The score
``met + (1 + tanh(2 q)) / 2`` is bounded above at every step, from what is known so far:

* the cases met on the grid are at most the ones not yet failed (an unstable closed loop
  fails its case too), and ``(1 + tanh(2 q)) / 2 <= 1``;
* the 20th percentile ``q`` of all the surpluses is at most the one of those known (a
  further case can only lower an order statistic; ``q`` interpolates two of them), and
  with an unstable closed loop ``q = -1 - share <= -1 - 1 / n``.

A candidate whose bound falls below its target loses for certain: its cases stop there
and it gets the bound (below the target, so the search rejects it as it would its
score). Stability, the costly part (each closed loop's eigenvalues), is checked last and
only for the candidates still able to win, the cases most often unstable first; the
others are never decided. Every candidate that can win is scored in full, by the same
arithmetic as without a target (the scores of the winners are bit for bit those of
:meth:`CaseScorer.scores` without ``beat``).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.launch.filter_score import (
    SCORE_QUANTILE,
    CaseCriteria,
    closed_loop_stable,
    filter_polynomials,
    filter_responses,
    grid_verdicts,
    score_from,
    stable_many,
)
from flexdyn.exceptions import InputError

if TYPE_CHECKING:
    from flexdyn.control.launch.cases import LoopCase
    from flexdyn.control.launch.filter_design import BendingFilter
    from flexdyn.control.launch.verdict import StabilityRequirements, StabilityVerdict

__all__ = ["CaseScorer", "FilterScore", "summarise"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Slack on the bounds: a candidate is dropped only when its bound is this far below its
#: target (round-off in the bound's own arithmetic cannot drop one that ties).
_SLACK = 1e-9


#: The hand designs' probe: cases whose grid verdicts rank the filters, and the filters
#: then scored in full (their best score is the target of the others' lazy scores).
_PROBE_CASES, _PROBE = 6, 8


def _tie_break(q: FloatArray) -> FloatArray:
    """``(1 + tanh(2 q)) / 2``, as :func:`~flexdyn.control.launch.filter_score.score_from`."""
    return np.asarray(0.5 * (1 + np.tanh(2 * q)))


@dataclass(frozen=True)
class FilterScore:
    """How a filter does on a set of cases.

    Attributes
    ----------
    met, cases, stable : int
        Cases meeting every requirement, cases in all, stable closed loops.
    worst_surplus : float
        The smallest ``margin / required - 1`` (``-1 - share`` of unstable cases).
    score : float
        ``met + (1 + tanh(2 q)) / 2``, ``q`` the 20th percentile of the cases' surpluses
        (``-1 - share`` of unstable cases).
    binding : str
        The binding case and criterion.
    """

    met: int
    cases: int
    stable: int
    worst_surplus: float
    score: float
    binding: str

    def to_dict(self) -> dict[str, object]:
        return {
            "met": self.met,
            "cases": self.cases,
            "stable": self.stable,
            "worst_surplus": self.worst_surplus,
            "score": self.score,
            "binding": self.binding,
        }

    def text(self) -> str:
        return f"meets {self.met} of {self.cases}, worst surplus {self.worst_surplus:+.3f}"


def summarise(verdicts: Sequence[StabilityVerdict], labels: Sequence[str]) -> FilterScore:
    """The score of a filter from its verdicts on every case (see the module docstring).

    Parameters
    ----------
    verdicts : sequence of StabilityVerdict
        One per case.
    labels : sequence of str
        The cases' names (the binding one is named).

    Returns
    -------
    FilterScore
    """
    from flexdyn.control.launch.margins import describe_margin

    n = len(verdicts)
    stable = sum(1 for v in verdicts if v.stable)
    met = sum(1 for v in verdicts if v.met)
    worst = -1.0 - (n - stable) / n if stable < n else float(min(v.surplus for v in verdicts))
    k = int(np.argmin([v.surplus for v in verdicts]))
    binding = f"{describe_margin(verdicts[k].worst)} at {labels[k]}"
    surplus = np.array([v.surplus for v in verdicts], dtype=float)
    sc = float(score_from(np.array(float(met)), np.array(float(stable)), surplus))
    return FilterScore(met, n, stable, worst, sc, binding)


class CaseScorer:
    """The cases' unfiltered responses on their grids and their open loops' matrices.

    Parameters
    ----------
    cases : sequence of LoopCase
        Without a filter; continuous or all sampled at one rate.
    requirements, relaxed : StabilityRequirements
        For the nominal and the dispersed cases.
    band : float
        Half-width of each mode's band (a fraction of its frequency, dimensionless).
    """

    def __init__(
        self,
        cases: Sequence[LoopCase],
        requirements: StabilityRequirements,
        relaxed: StabilityRequirements,
        band: float,
    ) -> None:
        from flexdyn.control.frequency import frequency_grid

        if not cases:
            raise InputError("a filter search needs at least one loop case")
        self.cases, self.band = list(cases), band
        self.req, self.relaxed = requirements, relaxed
        self.dt = getattr(cases[0].loop, "dt_s", None)
        top = 5.0 * max([f for c in cases for _, _, f in c.flexible] + [10.0])
        if self.dt is not None:
            top = min(top, np.pi / self.dt * (1 - 1e-6))
        self.grids, self.resp, self.ss = [], [], []
        self.rigid: list[ComplexArray | None] = []  # the rigid-only loops' responses
        for c in self.cases:
            sys = c.loop.open_loop
            a = np.asarray(sys.A, dtype=float)
            poles = c.loop.frequency_poles()
            # the loop's lightly damped poles, and a log grid (3 % steps) fine enough for
            # the filter's own peaks (damping >= 0.05 over ten half-widths)
            grid = frequency_grid(poles, w_min=2e-2, w_max=top, n_log=300, n_per_mode=41)
            self.grids.append(grid)
            self.resp.append(c.loop.response(grid))
            self.rigid.append(None if c.rigid is None else c.rigid.response(grid))
            self.ss.append((a, *(np.asarray(m, dtype=float) for m in (sys.B, sys.C, sys.D))))
        self.count = 0
        self.criteria = [
            CaseCriteria(g, c.flexible, c.identity, band, relaxed if c.dispersed else requirements)
            for g, c in zip(self.grids, self.cases, strict=True)
        ]
        sizes = {m[0].shape[0] for m in self.ss}
        self.stacked: tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None = None
        if len(sizes) == 1:
            sa, sb, sc, sd = (np.stack([m[i] for m in self.ss]) for i in range(4))
            self.stacked = (sa, sb, sc, sd)
        # how often each case failed on the grid and was unstable: the lazy scores try the
        # likeliest to decide first (the order changes the work, never a score)
        self.low = np.zeros(len(self.cases))  # the sum of each case's surpluses, clipped
        self.unstable = np.zeros(len(self.cases))

    def stable(self, num: FloatArray, den: FloatArray) -> list[bool]:
        """Each case's closed loop with the filter ``num / den``: stable?

        Parameters
        ----------
        num, den : ndarray
            The filter's numerator and denominator, highest power first (dimensionless).

        Returns
        -------
        list of bool
        """
        discrete = self.dt is not None
        if self.stacked is None:
            return [
                bool(closed_loop_stable(a, b, c, d, num, den, discrete=discrete))
                for a, b, c, d in self.ss
            ]
        a, b, c, d = self.stacked
        return [bool(x) for x in closed_loop_stable(a, b, c, d, num, den, discrete=discrete)]

    def filter_response(self, filt: BendingFilter, grid: FloatArray) -> ComplexArray:
        """The filter's response on ``grid`` (rad/s), as flown (sampled: its bilinear twin).

        Parameters
        ----------
        filt : BendingFilter
        grid : ndarray
            Frequencies, rad/s.

        Returns
        -------
        ndarray of complex
        """
        if not filt.sections:
            return np.ones(grid.size, dtype=complex)
        if self.dt is None:
            return filt.response(grid)
        return filt.discrete(self.dt).response(grid)

    def polynomials(self, filt: BendingFilter) -> tuple[FloatArray, FloatArray]:
        """The filter's numerator and denominator in ``s`` (or in ``z``, sampled).

        Parameters
        ----------
        filt : BendingFilter

        Returns
        -------
        num, den : ndarray
            Highest power first (dimensionless).
        """
        return filter_polynomials(filt, self.dt)

    def verdicts(self, filt: BendingFilter) -> list[StabilityVerdict]:
        """Every case's verdict with ``filt`` (grid crossings; exact eigenvalues).

        Parameters
        ----------
        filt : BendingFilter

        Returns
        -------
        list of StabilityVerdict
        """
        from flexdyn.control.launch.filter_design import _grid_peak
        from flexdyn.control.launch.margins import grid_margins, verdict_from

        self.count += 1
        num, den = self.polynomials(filt)
        out = []
        for c, grid, lw, lr, stable in zip(
            self.cases, self.grids, self.resp, self.rigid, self.stable(num, den), strict=True
        ):
            ff = self.filter_response(filt, grid)
            ll, shared = lw * ff, None
            if lr is not None:
                m_r = grid_margins(lr * ff, grid)
                shared = (np.asarray(m_r.phase_crossover_rad_s), np.asarray(m_r.gain_margins))
            out.append(
                verdict_from(
                    grid_margins(ll, grid),
                    functools.partial(_grid_peak, grid, ll),
                    ll,
                    c.flexible,
                    band=self.band,
                    requirements=self.relaxed if c.dispersed else self.req,
                    time_s=c.time_s,
                    stable=stable,
                    identity=c.identity,
                    rigid_crossings=shared,
                )
            )
        return out

    def score(self, filt: BendingFilter) -> FilterScore:
        """The score of ``filt``, case by case (:meth:`verdicts`).

        Parameters
        ----------
        filt : BendingFilter

        Returns
        -------
        FilterScore
        """
        return summarise(self.verdicts(filt), [c.label for c in self.cases])

    def scores(
        self, filters: Sequence[BendingFilter], beat: FloatArray | None = None
    ) -> FloatArray:
        """The score of each filter, all at once (see the module docstring).

        Parameters
        ----------
        filters : sequence of BendingFilter
        beat : ndarray, shape (len(filters),), optional
            The score each filter must reach (dimensionless). A filter that cannot gets an
            upper bound of its score instead, below its ``beat``; one that can gets its
            score. None: every score.

        Returns
        -------
        ndarray, shape (len(filters),)
            The same number :meth:`score` gives (without the binding case's name).
        """
        out = np.empty(len(filters))
        for members, nums, dens in self._groups(filters):
            goal = np.full(len(members), -np.inf) if beat is None else np.asarray(beat)[members]
            out[members] = self._scores(nums, dens, goal)
        self.count += len(filters)
        return out

    def best(self, filters: Sequence[BendingFilter]) -> int:
        """The index of the best-scoring filter (the first of equal scores, as ``argmax`` of
        :meth:`scores` has it): a few filters scored in full first (those the grid verdicts
        of a few cases rank best), then every other one lazily against the best score so
        far (:meth:`scores` with ``beat``: one that cannot reach it cannot be the best).

        Parameters
        ----------
        filters : sequence of BendingFilter

        Returns
        -------
        int
        """
        score = np.full(len(filters), -np.inf)
        best = -np.inf
        n = len(self.cases)
        few = np.unique(np.linspace(0, n - 1, min(n, _PROBE_CASES)).astype(int))
        for members, nums, dens in self._groups(filters):
            at = np.asarray(members)
            free = np.full(at.size, -np.inf)
            _, surplus, fails, _, _ = self._grid(nums, dens, free, only=few)
            rank = np.lexsort((-np.clip(surplus[:, few], -1.0, 2.0).sum(axis=1), fails))
            probe = np.sort(rank[:_PROBE])
            score[at[probe]] = self._scores(nums[probe], dens[probe], free[probe])
            best = max(best, float(score[at[probe]].max()))
            rest = np.setdiff1d(np.arange(at.size), probe)
            if rest.size:
                score[at[rest]] = self._scores(nums[rest], dens[rest], np.full(rest.size, best))
                best = max(best, float(score[at].max()))
        self.count += len(filters)
        return int(np.argmax(score))

    def _groups(
        self, filters: Sequence[BendingFilter]
    ) -> list[tuple[list[int], FloatArray, FloatArray]]:
        """The filters' polynomials, grouped by the denominators' length."""
        groups: dict[int, list[int]] = {}
        polys = [self.polynomials(f) for f in filters]
        for i, (_, den) in enumerate(polys):
            groups.setdefault(den.size, []).append(i)
        out = []
        for size, members in groups.items():
            nums = np.zeros((len(members), size))
            dens = np.zeros((len(members), size))
            for r, i in enumerate(members):
                num, den = polys[i]
                nums[r, size - num.size :], dens[r] = num, den
            out.append((members, nums, dens))
        return out

    def _case_arrays(
        self, j: int, nums: FloatArray, dens: FloatArray
    ) -> tuple[NDArray[np.bool_], FloatArray]:
        """Case ``j``'s grid verdicts (taken as stable) of the filters ``nums / dens``."""
        crit, lw, lr = self.criteria[j], self.resp[j], self.rigid[j]
        f = filter_responses(nums, dens, crit.grid, self.dt)
        rigid = None if lr is None else lr[None, :] * f
        ok, surplus = grid_verdicts(crit, lw[None, :] * f, np.ones(nums.shape[0], bool), rigid)
        return ok, surplus

    def _scores(self, nums: FloatArray, dens: FloatArray, beat: FloatArray) -> FloatArray:
        ok, surplus, fails, alive, bound = self._grid(nums, dens, beat)
        return self._finish(nums, dens, ok, surplus, fails, alive, bound, beat)

    def _grid(
        self,
        nums: FloatArray,
        dens: FloatArray,
        beat: FloatArray,
        only: NDArray[np.intp] | None = None,
    ) -> tuple[NDArray[np.bool_], FloatArray, FloatArray, NDArray[np.bool_], FloatArray]:
        """Every case's grid verdict (taken as stable) of the filters still able to reach
        ``beat``: ``(ok, surplus, fails, alive, bound)``, ``bound`` an upper bound of each
        score (with the last case, of the alive ones' scores whatever their stability).
        ``only``: those cases alone (no bound)."""
        ns, n = nums.shape[0], len(self.cases)
        lazy = bool(np.isfinite(beat).any())
        ok = np.zeros((ns, n), dtype=bool)
        surplus = np.zeros((ns, n))
        fails = np.zeros(ns)
        alive = np.ones(ns, dtype=bool)
        bound = np.full(ns, np.inf)
        h = SCORE_QUANTILE * (n - 1)  # q interpolates the order statistics lo and lo + 1
        lo = int(np.floor(h))
        floor_q = -1.0 - 1.0 / n  # q with an unstable closed loop is at most this
        order = np.argsort(self.low, kind="stable") if lazy else np.arange(n)
        if only is not None:
            order, lazy = np.asarray(only), False
        for m, j in enumerate(order, start=1):
            rows = np.flatnonzero(alive)
            if not rows.size:
                break
            okj, sj = self._case_arrays(int(j), nums[rows], dens[rows])
            ok[rows, j], surplus[rows, j] = okj, sj
            fails[rows] += ~okj
            self.low[j] += np.clip(sj, -1.0, 2.0).sum()
            if not lazy and (m < n or only is not None):
                continue
            tb = np.ones(rows.size)  # (1 + tanh(2 q)) / 2 <= 1
            if m >= lo + 2:  # q is at most the interpolation of the known order statistics
                known = np.sort(surplus[np.ix_(rows, order[:m])], axis=1)
                q_up = known[:, lo] + (h - lo) * (known[:, lo + 1] - known[:, lo])
                tb = _tie_break(np.maximum(q_up, floor_q))
            bound[rows] = (n - fails[rows]) + tb
            alive[rows] &= bound[rows] >= beat[rows] - _SLACK
        return ok, surplus, fails, alive, bound

    def _finish(
        self,
        nums: FloatArray,
        dens: FloatArray,
        ok: NDArray[np.bool_],
        surplus: FloatArray,
        fails: FloatArray,
        alive: NDArray[np.bool_],
        bound: FloatArray,
        beat: FloatArray,
    ) -> FloatArray:
        """The closed loops' stability of the ``alive`` filters (the cases most often
        unstable first, a filter dropped once its bound falls below its ``beat``), then the
        scores of those still alive; the others keep their bound."""
        ns, n = nums.shape[0], len(self.cases)
        lazy = bool(np.isfinite(beat).any())
        alive = alive.copy()
        stable = np.ones((ns, n), dtype=bool)
        met_up = n - fails
        n_bad = np.zeros(ns)
        for j in np.argsort(-self.unstable, kind="stable"):
            rows = np.flatnonzero(alive)
            if not rows.size:
                break
            a, b, c, d = self.ss[j]
            st = stable_many(a, b, c, d, nums[rows], dens[rows], discrete=self.dt is not None)
            stable[rows, j] = st
            bad = ~st
            self.unstable[j] += np.count_nonzero(bad)
            n_bad[rows] += bad
            met_up[rows] -= ok[rows, j] & bad
            if lazy and bad.any():
                r = rows[bad]
                bound[r] = met_up[r] + _tie_break(-1.0 - n_bad[r] / n)
                alive[r] &= bound[r] >= beat[r] - _SLACK
        out = bound.copy()
        rows = np.flatnonzero(alive)
        if rows.size:
            st = stable[rows]
            met = (ok[rows] & st).sum(axis=1).astype(float)
            out[rows] = score_from(
                met, st.sum(axis=1).astype(float), np.where(st, surplus[rows], -1.0)
            )
        return out
