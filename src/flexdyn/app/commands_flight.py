"""``flexdyn flight`` and ``flexdyn design-filter``: the launch vehicle across its flight."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from flexdyn import BendingFilter, design_flight_filter, flight_stability, load_vehicle
from flexdyn.app.vehicle import embedded_path, parse_stations
from flexdyn.exceptions import InputError

__all__ = ["_cmd_design_filter", "_cmd_flight", "filter_toml"]


def _launch(args: argparse.Namespace) -> Any:
    v = load_vehicle(args.vehicle if args.vehicle is not None else embedded_path("booster_flight"))
    if v.launch is None:
        raise InputError(f"{v.path}: the vehicle has no [flight] table (a launch vehicle's schedule)")
    return v


def _times(args: argparse.Namespace) -> list[float] | None:
    if not args.times:
        return None
    return list(parse_stations(args.times, where="--times", dimension="[time]"))


def _cmd_flight(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    v = _launch(args)
    result = flight_stability(
        v.launch, times_s=_times(args), dispersions=args.dispersions, seed=args.seed
    )
    d = result.to_dict()
    lines = [f"{v.title}: {len(result.nominal)} frozen times, {len(result.verdicts)} cases"]
    for n in result.nominal:
        lines.append(
            f"t = {n.time_s:>6.4g} s  {'stable' if n.stable else 'UNSTABLE':8s} rigid GM "
            f"{n.rigid_gain_margin_db:5.1f} dB  PM {n.rigid_phase_margin_deg:5.1f} deg"
        )
        for m in n.modes:
            unit = "dB" if m.stabilisation == "gain" else "deg"
            ok = "met" if m.met else "NOT MET"
            lines.append(
                f"    {m.name:<12s} {m.frequency_rad_s:6.3g} rad/s  {m.stabilisation}-stabilised "
                f"{m.margin:6.2f} {unit} (required {m.required:g}) {ok}"
            )
    w = d["worst"]
    assert isinstance(w, dict)
    lines.append(
        f"binding: {w['what']} {w['margin']:.3g} {w['unit']} (required {w['required']:g}) "
        f"at {w['case']}"
    )
    if args.plot:
        from flexdyn.app.plots import save

        save(result.plot().figure, args.plot)
    return d, "\n".join(lines)


def filter_toml(filt: BendingFilter) -> str:
    """The filter as the ``[flight.filter]`` table of a vehicle file."""
    rows = []
    for s in filt.sections:
        parts = [f'kind = "{s.kind}"', f'frequency = "{s.frequency_rad_s!r} rad/s"']
        if s.kind in ("lowpass", "notch"):
            parts.append(f"damping_ratio = {s.damping_ratio!r}")
        if s.kind == "notch":
            parts.append(f"depth = {s.depth!r}")
        if s.kind == "leadlag":
            parts.append(f"ratio = {s.ratio!r}")
        rows.append("  { " + ", ".join(parts) + " },")
    return "[flight.filter]\nsections = [\n" + "\n".join(rows) + "\n]\n"


def _cmd_design_filter(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    v = _launch(args)
    design = design_flight_filter(
        v.launch,
        times_s=_times(args),
        dispersions=args.dispersions,
        seed=args.seed,
        maxiter=args.maxiter,
    )
    d = design.to_dict()
    before, after = design.binding(False), design.binding(True)
    lines = [
        f"{v.title}: filter designed over {len(design.labels)} cases "
        f"({design.evaluations} evaluations, seed {design.seed})",
        f"start:    {design.start._summary()}",
        f"designed: {design.filter._summary()}",
    ]
    for name, (label, (what, margin, required, unit)) in (("before", before), ("after", after)):
        lines.append(
            f"binding {name}: {what} {margin:.3g} {unit} (required {required:g}) at {label}"
        )
    if args.out:
        text = (
            f"# bending filter designed by flexdyn design-filter for {v.name} (seed {design.seed})\n"
            + filter_toml(design.filter)
        )
        target = Path(args.out)
        tmp = target.with_name(target.name + ".part")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(target)
        d["out"] = str(target)
        lines.append(f"wrote {target}")
    if args.plot:
        from flexdyn.app.plots import save

        save(design.plot().figure, args.plot)
    return d, "\n".join(lines)
