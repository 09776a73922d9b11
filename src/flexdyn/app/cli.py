"""The ``flexdyn`` command line: a thin layer over the public API.

Every command runs with no vehicle file (it then uses an embedded reference
vehicle), prints a human summary or, with ``--json``, one JSON object on
stdout. User errors give one line on stderr and exit code 2, no traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from flexdyn._version import __version__
from flexdyn.exceptions import FlexdynError, InputError

__all__ = ["main"]

EPILOG = """examples:
  flexdyn check                          show the embedded booster in SI units
  flexdyn blend --json                   processing functions at the report's stations
  flexdyn blend --sensors 19.3 48.1 69.7 --kind rate
  flexdyn blend modes.csv --sensors 10 40 70 --modes 1 2
  flexdyn report --out report            the HTML report of every embedded vehicle
"""


def _common(p: argparse.ArgumentParser, *, plot: bool = False) -> None:
    p.add_argument("--json", action="store_true", help="machine-readable JSON on stdout")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors (and --json)")
    if plot:
        p.add_argument("--plot", metavar="FILE", help="write a figure (.png, .svg, .pdf)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every command."""
    parser = argparse.ArgumentParser(
        prog="flexdyn",
        description="Dynamics and control of flexible aerospace vehicles.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"flexdyn {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser(
        "check",
        help="read a vehicle file and print it in SI units",
        epilog="example: flexdyn check my_vehicle.toml --json",
    )
    p.add_argument("vehicle", nargs="?", help="vehicle file (default: embedded booster)")
    _common(p)
    p.set_defaults(run=_cmd_check)

    p = sub.add_parser(
        "blend",
        help="processing functions (blending weights) of a sensor layout",
        epilog="example: flexdyn blend --sensors 19.3 48.1 69.7 --json",
    )
    p.add_argument("vehicle", nargs="?", help="vehicle file or mode table (.csv)")
    p.add_argument("--sensors", nargs="+", metavar="X", help="sensor stations (m, or with unit)")
    p.add_argument("--kind", choices=["attitude", "rate", "accel"], help="sensor kind")
    p.add_argument("--x-cg", metavar="X", help="centre-of-gravity station for accelerometers")
    p.add_argument("--modes", nargs="+", type=int, metavar="J", help="modes to reject (1-based)")
    _common(p)
    p.set_defaults(run=_cmd_blend)

    p = sub.add_parser(
        "report",
        help="write the HTML report of every analysis for each vehicle",
        epilog="example: flexdyn report --out report",
    )
    p.add_argument("vehicles", nargs="*", help="vehicle files (default: the embedded vehicles)")
    p.add_argument("--out", default="report", help="output folder (default: report)")
    _common(p)
    p.set_defaults(run=_cmd_report)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 2 user error)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help/--version (0) or a usage error (2)
        return int(exc.code or 0)
    if not getattr(args, "run", None):
        parser.print_help()
        return 0
    try:
        result, text = args.run(args)
    except FlexdynError as exc:
        print(f"flexdyn {args.command}: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=2, default=_jsonable))
    elif not args.quiet and text:
        print(text)
    return 0


def _jsonable(obj: Any) -> Any:
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "to_dict"):
        return obj.to_dict()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


Command = Callable[[argparse.Namespace], tuple[dict[str, Any], str]]


# ---------------------------------------------------------------------- commands
def _cmd_check(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from flexdyn.app.vehicle import load_vehicle

    v = load_vehicle(args.vehicle)
    d = v.to_dict()
    lines = [f"{v.title}", f"  file: {v.path}", f"  analyses: {', '.join(v.analyses)}"]
    m = v.modes
    lines.append(
        f"  structure: {m.n_modes} modes at {m.n_stations} stations, "
        f"{m.span_m[0]:g}..{m.span_m[1]:g} m"
    )
    if m.omega_rad_s is not None:
        lines.append("  frequencies: " + ", ".join(f"{w:g} rad/s" for w in m.omega_rad_s))
    if m.damping_ratio is not None:
        lines.append("  damping ratios: " + ", ".join(f"{z:g}" for z in m.damping_ratio))
    lines.append(f"  sensors: {v.sensor_kind} at " + ", ".join(f"{x:g} m" for x in v.stations_m))
    if v.nose_station_m is not None:
        lines.append(f"  nose station: {v.nose_station_m:g} m")
    if v.autopilot is not None:
        lines.append("  autopilot (SI):")
        for k, val in v.autopilot.to_dict().items():
            lines.append(f"    {k} = {val}")
    return d, "\n".join(lines)


def _cmd_blend(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from flexdyn.app.vehicle import load_vehicle, parse_stations
    from flexdyn.sensing.blending import Blender
    from flexdyn.structures.modal import ModalModel

    src = args.vehicle
    x_cg = None
    if src is not None and Path(src).suffix.lower() == ".csv":
        model = ModalModel.from_csv(src)
        stations: tuple[float, ...] | None = None
        kind = "attitude"
    else:
        v = load_vehicle(src)
        model, stations, kind, x_cg = v.modes, v.stations_m, v.sensor_kind, v.x_cg_m
    if args.sensors:
        stations = parse_stations(args.sensors, where="--sensors")
    if stations is None:
        raise InputError("a mode table has no sensor stations: give --sensors X [X ...]")
    kind = args.kind or kind
    if args.x_cg is not None:
        x_cg = parse_stations([args.x_cg], where="--x-cg")[0]
    if kind == "accel":
        if x_cg is None:
            raise InputError("accelerometer blending needs the centre of gravity: give --x-cg X")
        b = Blender.accelerometers(model, stations, x_cg_m=x_cg, modes=args.modes)
    elif kind == "rate":
        b = Blender.rate(model, stations, modes=args.modes)
    else:
        b = Blender.attitude(model, stations, modes=args.modes)
    d = b.to_dict()
    width = max(len(c) for c in b.channels)
    lines = [
        f"{kind} sensors at "
        + ", ".join(f"{x:g} m" for x in b.stations_m)
        + f" rejecting {', '.join(b.mode_names)}",
        f"condition number {b.condition_number:.4g}, noise-variance gain {b.noise_gain:.4g}",
    ]
    for name, row in zip(b.channels, b.rows, strict=True):
        lines.append(f"  {name:<{width}}  " + "  ".join(f"{w:+.6f}" for w in row))
    return d, "\n".join(lines)


def _cmd_report(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from flexdyn.app.report import write_report

    summary = write_report(args.vehicles or None, args.out)
    text = f"report written to {summary['index']} ({summary['seconds']:.1f} s)"
    return summary, text
