"""Report sections, one module per analysis; each builder takes a Vehicle and returns HTML."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from flexdyn.app.report.sections.assembly import assembly_section
from flexdyn.app.report.sections.attitude import (
    attitude_loop,
    attitude_section,
    damper_part,
    simulation_section,
)
from flexdyn.app.report.sections.autopilot import autopilot_section
from flexdyn.app.report.sections.beam_modes import beam_modes_section
from flexdyn.app.report.sections.blending import blending_section
from flexdyn.app.report.sections.flight import flight_section
from flexdyn.app.report.sections.fly import fly_section
from flexdyn.app.report.sections.modal_errors import modal_errors_section
from flexdyn.app.report.sections.robust import robust_combine, robust_parts, robust_section
from flexdyn.app.report.sections.spacecraft import (
    array_modes_section,
    inertance_section,
    modification_section,
)
from flexdyn.app.report.sections.sweep import sweep_section
from flexdyn.app.vehicle.load import Vehicle

__all__ = ["PARTS", "SECTIONS"]

#: analysis name -> (section title, builder)
SECTIONS: dict[str, tuple[str, Callable[[Vehicle], str]]] = {
    "beam_modes": ("Free-free beam modes", beam_modes_section),
    "blending": ("Rigid-body extraction by sensor blending", blending_section),
    "modal_errors": ("Errors in the modal data", modal_errors_section),
    "autopilot": ("Pitch autopilot with bending modes", autopilot_section),
    "inertance": ("Exact inertance of the spacecraft", inertance_section),
    "array_modes": ("Constrained and unconstrained modes", array_modes_section),
    "modification": ("Active modification by acceleration feedback", modification_section),
    "attitude": ("Attitude control loop", attitude_section),
    "simulation": ("Nonlinear sampled-data simulation", simulation_section),
    "sweeps": ("Monte Carlo sweep", sweep_section),
    "flight": ("Flight control across the flight", flight_section),
    "fly": ("Flown through the design wind: loads under three laws", fly_section),
    "robust": ("Robust stability margin (mu) across the flight", robust_section),
    "spacecraft": ("The spacecraft in six degrees of freedom", assembly_section),
}


def _attitude_parts(v: Vehicle) -> list[Callable[[Vehicle], str]]:
    return [attitude_loop, damper_part]


def _joined(v: Vehicle, parts: list[str]) -> str:
    return "\n".join(parts)


#: Sections the report computes in independent parts, in parallel: analysis ->
#: (its parts for a vehicle, the section's HTML from the parts' values, the builder in
#: SECTIONS that they replace, whose result they equal; a test that replaces the builder
#: replaces the split too).
PARTS: dict[
    str,
    tuple[
        Callable[[Vehicle], list[Callable[[Vehicle], Any]]],
        Callable[[Vehicle, list[Any]], str],
        Callable[[Vehicle], str],
    ],
] = {
    "attitude": (_attitude_parts, _joined, attitude_section),
    "robust": (robust_parts, robust_combine, robust_section),
}
