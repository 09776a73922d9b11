"""Study files: TOML descriptions of sweeps (documented in ``docs/studies.md``)."""

from __future__ import annotations

import os
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from flexdyn.app.vehicle import EMBEDDED_VEHICLES, embedded_path, load_vehicle
from flexdyn.exceptions import InputError
from flexdyn.sweep.evaluators import PitchLoopEvaluator
from flexdyn.sweep.study import CorrelatedGroup, Parameter, Study

__all__ = ["default_study_path", "load_study"]

EVALUATORS = ("pitch_loop",)


def default_study_path() -> Path:
    """The embedded Monte Carlo study of the booster."""
    return Path(str(resources.files("flexdyn").joinpath("data").joinpath("booster_study.toml")))


def load_study(path: str | os.PathLike[str] | None = None) -> tuple[Study, dict[str, Any]]:
    """Read a study file; returns the study and its ``[summary]`` options."""
    p = default_study_path() if path is None else Path(path)
    label = str(p)
    try:
        doc = tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(f"{label}: cannot read the study file ({exc.strerror})") from exc
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{label}: not valid TOML ({exc})") from exc
    for key in doc:
        if key not in ("study", "parameters", "correlated", "summary"):
            raise InputError(
                f"{label}: unknown table [{key}]; allowed: study, parameters, correlated, summary"
            )
    st = doc.get("study")
    if not isinstance(st, dict):
        raise InputError(f"{label}: the [study] table is missing")

    def need(table: dict[str, Any], key: str, kind: type, where: str) -> Any:
        if key not in table:
            raise InputError(f"{label}: [{where}] {key} is missing")
        val = table[key]
        if kind is int and (not isinstance(val, int) or isinstance(val, bool) or val < 1):
            raise InputError(f"{label}: [{where}] {key} = {val!r}: must be a whole number >= 1")
        if kind is str and not isinstance(val, str):
            raise InputError(f"{label}: [{where}] {key} must be a string")
        return val

    vname = need(st, "vehicle", str, "study")
    vpath = embedded_path(vname) if vname in EMBEDDED_VEHICLES else (p.parent / vname)
    vehicle = load_vehicle(vpath)
    kind = st.get("evaluate", "pitch_loop")
    if kind not in EVALUATORS:
        raise InputError(f"{label}: [study] evaluate = {kind!r}: allowed {list(EVALUATORS)}")
    if vehicle.autopilot is None or vehicle.modes is None:
        raise InputError(
            f"{label}: evaluate = 'pitch_loop' needs a launch vehicle with an [autopilot] table"
        )
    nose = vehicle.nose_station_m if vehicle.nose_station_m is not None else vehicle.modes.span_m[1]
    evaluator = PitchLoopEvaluator(
        vehicle.modes.slopes_at(np.asarray(vehicle.stations_m)),
        vehicle.modes.slopes_at(nose),
        vehicle.autopilot,
    )
    params = []
    for name, spec in (doc.get("parameters") or {}).items():
        if not isinstance(spec, dict):
            raise InputError(
                f"{label}: [parameters] {name} must be a table like {{ distribution = 'uniform', ... }}"
            )
        dist = spec.get("distribution")
        allowed = {
            "uniform": {"low", "high"},
            "normal": {"mean", "std"},
            "list": {"values"},
            "grid": {"values"},
        }
        if dist not in allowed:
            raise InputError(
                f"{label}: [parameters] {name}: distribution {dist!r}; allowed {sorted(allowed)}"
            )
        extra = set(spec) - allowed[dist] - {"distribution"}
        if extra:
            raise InputError(
                f"{label}: [parameters] {name}: unknown keys {sorted(extra)} for {dist}"
            )
        try:
            params.append(
                Parameter(
                    name,
                    dist,
                    low=float(spec.get("low", 0.0)),
                    high=float(spec.get("high", 0.0)),
                    mean=float(spec.get("mean", 0.0)),
                    std=float(spec.get("std", 0.0)),
                    values=tuple(float(x) for x in spec.get("values", ())),
                )
            )
        except (TypeError, ValueError) as exc:
            raise InputError(f"{label}: [parameters] {name}: {exc}") from exc
    groups = []
    for k, g in enumerate(doc.get("correlated") or []):
        try:
            groups.append(
                CorrelatedGroup(
                    tuple(g["names"]),
                    tuple(tuple(float(x) for x in row) for row in g["correlation"]),
                )
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(
                f"{label}: [[correlated]] {k}: needs names and correlation ({exc})"
            ) from exc
    known = {
        f"psi{i + 1}{j + 1}"
        for i in range(len(vehicle.stations_m))
        for j in range(vehicle.modes.n_modes)
    }
    for prm in params:
        if prm.name not in known | {"gain"}:
            raise InputError(
                f"{label}: [parameters] {prm.name}: the pitch_loop study knows {sorted(known)} and gain"
            )
    try:
        study = Study(
            name=str(st.get("name", p.stem)),
            parameters=tuple(params),
            n_samples=need(st, "samples", int, "study"),
            seed=int(st.get("seed", 0)),
            chunk_size=int(st.get("chunk_size", 10_000)),
            evaluator=evaluator,
            groups=tuple(groups),
            description={"file": label, "vehicle": vehicle.path, "evaluate": kind},
        )
    except InputError as exc:
        raise InputError(f"{label}: {exc}") from exc
    summary = doc.get("summary") or {}
    return study, {"worst_by": list(summary.get("worst_by", ["display_bound", "max_real"]))}
