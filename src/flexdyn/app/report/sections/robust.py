"""Report section: the certified robust stability margin across the flight (mu).

A light uncertainty set (the attitude gain +-30 %, the one parameter the loop's designer
tunes) at the schedule's frozen times, with a coarse frequency target (10 %), keeps it to a
few seconds: ``flexdyn robust`` runs any other set.
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from typing import Any

from flexdyn import UncertainSpec, robust_across_flight, robust_margin
from flexdyn.app.html import figure, note, table, unstable
from flexdyn.app.plots.figures import to_svg
from flexdyn.app.plots.robust import mu_plot
from flexdyn.app.vehicle.load import Vehicle
from flexdyn.exceptions import InputError

__all__ = [
    "OPTIONS",
    "SPECS",
    "render",
    "robust_at",
    "robust_combine",
    "robust_parts",
    "robust_section",
]

#: The section's uncertainty set and the options of :func:`flexdyn.robust_across_flight`.
SPECS = (UncertainSpec("flight.attitude_gain", 30.0),)
OPTIONS: dict[str, Any] = {"max_points": 120, "tolerance": 0.1, "worst_case": False}


def robust_section(v: Vehicle) -> str:
    """The margin at every frozen time (lower and upper bound, gap), the verified
    destabilising perturbation, and the mu bounds against frequency with the modes marked."""
    if v.launch is None:
        raise InputError(f"{v.path}: the vehicle has no [flight] table")
    return render(robust_across_flight(v.launch, SPECS, **OPTIONS))


def robust_parts(v: Vehicle) -> list[Any]:
    """The section's parts for the report's processes: the margin at each frozen time,
    as :func:`flexdyn.robust_across_flight` computes them one after the other."""
    if v.launch is None:
        raise InputError(f"{v.path}: the vehicle has no [flight] table")
    return [partial(robust_at, k) for k in range(len(v.launch.schedule.matched[0]))]


def robust_at(k: int, v: Vehicle) -> Any:
    """The margin (a ``RobustMargin``) at the schedule's ``k``-th frozen time (its own
    MAC-matched point, as :func:`flexdyn.robust_across_flight` takes them)."""
    assert v.launch is not None
    return robust_margin(v.launch, v.launch.schedule.matched[0][k], SPECS, **OPTIONS)


def robust_combine(v: Vehicle, margins: list[Any]) -> str:
    """The section from its parts: :func:`render` of the margins in the schedule's order."""
    assert v.launch is not None
    # the report of no times (nothing computed) carries the vehicle's name and law
    empty = robust_across_flight(v.launch, SPECS, times_s=[], **OPTIONS)
    return render(replace(empty, margins=tuple(margins)))


def render(r: Any) -> str:
    """The section's HTML of a :class:`~flexdyn.control.robust.RobustReport`."""
    rows = []
    for m in r.margins:
        rows.append(
            [
                m.time_s,
                m.lower,
                "yes" if m.search.guaranteed else "NO",
                m.upper if m.verified else "not verified",
                f"{100 * m.gap:.1f} %" if m.verified else "",
                m.frequency_rad_s,
                ", ".join(f"{k} = {val:.5g}" for k, val in m.destabilizing.items()),
                "yes" if m.verified else "NO",
            ]
        )
    keys = ", ".join(f"{s.key} ±{s.percent:g} %" for s in SPECS)
    b = r.binding
    exact = bool(r.margins) and all(m.search.exact for m in r.margins)
    how = (
        "exact (one real parameter: every frequency at once, no grid; mu is |M(jw)| where "
        "M(jw) is real, all of them found, and 0 elsewhere)"
        if exact
        else "certified by D-G mu scalings between every frequency point"
    )
    parts = [
        unstable("a robust margin below 1: the loop is NOT robust over the box")
        if b.lower < 1
        else "",
        f"<p>The box: {keys}. The margin is the largest scaling of the box for which the "
        f"loop stays stable; the lower bound is {how}, the upper is a destabilising "
        f"perturbation verified by the "
        f"closed-loop eigenvalues at 0.99 and 1.01 of it. Smallest: <b>{b.lower:.4g}</b> at "
        f"t = {b.time_s:g} s.</p>",
        table(
            [
                "t (s)",
                "margin lower",
                "certified",
                "margin upper",
                "gap",
                "frequency (rad/s)",
                "destabilising (SI)",
                "verified",
            ],
            rows,
            caption="Robust stability margin across the flight (gyros "
            f"{'blended' if r.blend else 'single'})",
        ),
        figure(
            to_svg(mu_plot(r)),
            (
                "mu at each time, exact, as stems at the frequencies where it is not 0 "
                "(one real parameter: no curve between them), the level 1 / margin dashed, "
                "the destabilising frequency starred, the modes as lines."
                if exact
                else "The D-G upper bound of mu against frequency at each time, the certified "
                "level 1 / margin dashed, the destabilising frequency starred, the modes as lines."
            ),
        ),
        note(
            "A light set keeps the report fast; flexdyn robust --uncertain KEY=PCT% ... "
            "analyses any other set (the documentation's robust page)."
        ),
    ]
    return "\n".join(parts)
