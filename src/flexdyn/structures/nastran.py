"""Modal data from a Nastran normal-modes run (SOL 103): OP2 or F06 -> :class:`~flexdyn.structures.modal.ModalModel`.

:func:`read_nastran` reads the run (``nastran_op2.read_op2`` or
``nastran_f06.read_f06``, both flexdyn's own and needing nothing but numpy); :func:`import_nastran` makes the package's modal
table from it:

1. **Stations.** The user names the grids that form the vehicle's axis; the
   station of each is one of its basic coordinates (``axis``: ``"x"``, or
   ``"-x"`` when the nose points to -X), in metres, plus ``station_offset_m``.
   Coordinates come from the OP2 (GEOM1), the F06's bulk-data echo, or a
   deck given as ``bdf``.
2. **Plane.** ``plane = "xz"`` takes the lateral displacement T3 and the
   rotation R2; ``"xy"`` takes T2 and R3 (any axis: ``"zy"`` takes T2 and R1).
3. **Rigid-body modes** (eigenvalue <= 0 or below ``rigid_below_hz``) are
   recognised and set aside.
4. **Repeated frequencies.** An axisymmetric vehicle has its bending modes in
   pairs, each an arbitrary mix of the two planes. Within each cluster of equal
   eigenvalues the shapes are rotated (an orthogonal change of basis in the
   metric of the generalised masses) so that one member lies in the chosen
   plane and the other out of it; both stay mass-orthogonal eigenvectors.
5. **Kinds.** Each mode is classed by where its translation lies at the chosen
   grids: ``bending`` (at least 70 % of the sum of squares of the translations in
   the plane), ``out-of-plane``, ``axial`` (70 % along the axis), ``torsion``
   (no translation, rotation about the axis) or ``mixed``. The in-plane bending modes are kept unless
   ``modes`` names the run's mode numbers to keep.
6. **Slopes.** ``sigma = -d phi / dx`` (the package's convention,
   :mod:`~flexdyn.structures.modal`) from the rotation component where every
   chosen grid carries rotations; otherwise (solid-element grids) from the
   translations by the derivative of a not-a-knot cubic spline through them.
   The choice is reported.
7. **Units** (:data:`~flexdyn.structures.nastran_run.UNIT_SYSTEMS`): shapes are
   dimensionless per unit generalised coordinate, so the generalised mass
   converts as a mass, slopes by one over the length unit, eigenvalues by one
   over the time unit squared. A ``PARAM,WTMASS`` in the run that contradicts
   the unit system is an error.
8. **Normalisation**: ``"mass"`` (unit generalised mass, 1 kg), ``"max"`` (largest
   deflection 1 at the chosen grids, as Nastran's NORM=MAX) or ``"station"``
   (unit deflection at ``reference_station_m``); the generalised mass is scaled
   with the shape, and the largest deflection of each mode made positive.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.structures.modal import ModalModel
from flexdyn.structures.nastran_run import COMPONENTS, NastranRun, UnitSystem, unit_system

__all__ = ["ImportedMode", "NastranImport", "import_nastran", "list_nastran_modes", "read_nastran"]

FloatArray = NDArray[np.float64]
_AXES = "xyz"
_CLUSTER_RTOL = 1e-5
_CLEAR = 0.7  # share of the translation that names a mode's kind


def read_nastran(path: str | os.PathLike[str]) -> NastranRun:
    """Read a SOL 103 run from its ``.op2`` or ``.f06`` (by the file's suffix, else its content)."""
    from flexdyn.structures.nastran_f06 import read_f06
    from flexdyn.structures.nastran_op2 import read_op2

    suffix = os.fspath(path).lower().rsplit(".", 1)[-1]
    if suffix == "op2":
        return read_op2(path)
    if suffix == "f06":
        return read_f06(path)
    try:
        with open(path, "rb") as fh:
            head = fh.read(4)
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from exc
    framed = head in (b"\x04\x00\x00\x00", b"\x00\x00\x00\x04")
    return read_op2(path) if framed else read_f06(path)


@dataclass(frozen=True)
class ImportedMode:
    """One mode of the run, as the import saw it.

    Attributes
    ----------
    number : int
        Nastran's mode number.
    frequency_hz : float
    generalized_mass : float or None
        As the run prints it (run units).
    rigid : bool
    kind : str
        ``rigid``, ``bending``, ``out-of-plane``, ``axial``, ``torsion`` or ``mixed``.
    in_plane_fraction : float
        Share of the mode's translation (sum of squares over the chosen grids) in the plane.
    kept : bool
        In the imported :class:`~flexdyn.structures.modal.ModalModel`.
    note : str
        E.g. how a repeated pair was resolved.
    """

    number: int
    frequency_hz: float
    generalized_mass: float | None
    rigid: bool
    kind: str
    in_plane_fraction: float
    kept: bool
    note: str = ""

    def to_dict(self) -> dict[str, object]:
        return {
            "number": self.number,
            "frequency_hz": self.frequency_hz,
            "generalized_mass": self.generalized_mass,
            "rigid": self.rigid,
            "kind": self.kind,
            "in_plane_fraction": self.in_plane_fraction,
            "kept": self.kept,
            "note": self.note,
        }


@dataclass(frozen=True, eq=False, repr=False)
class NastranImport(Displayable):
    """A Nastran run turned into the package's modal table, with what was done to it.

    Attributes
    ----------
    model : ModalModel
        The kept modes at the chosen grids (SI units, the package's sign convention).
    run : NastranRun
    units : UnitSystem
    modes : tuple of ImportedMode
        Every mode of the run, in the run's order.
    kept : tuple of int
        The run's mode numbers of ``model``'s modes, in order.
    grids : tuple of int
        The chosen grids, ordered by station.
    axis, plane : str
    slope_source : str
        Where the slopes came from, in words.
    largest_slope : ndarray, shape (n_kept,)
        ``max |sigma|`` over the stations, 1/m (after normalisation).
    effective_mass_fraction : ndarray, shape (n_modes,), or None
        Each run mode's effective mass in the lateral direction / the total
        (None: no mass matrix given).
    checks : dict
        ``eigen_table``: largest ``|K - lambda M| / |K|`` of the printed table;
        ``orthogonality``: ``nastran_mass.mass_orthogonality`` (with a mass matrix); ``total_mass_kg``; ``wtmass``.
    """

    model: ModalModel
    run: NastranRun
    units: UnitSystem
    modes: tuple[ImportedMode, ...]
    kept: tuple[int, ...]
    grids: tuple[int, ...]
    axis: str
    plane: str
    slope_source: str
    largest_slope: FloatArray
    effective_mass_fraction: FloatArray | None
    checks: Mapping[str, Any]

    def _summary(self) -> str:
        return (
            f"{self.model.n_modes} of {self.run.n_modes} modes from {self.run.source} "
            f"({self.run.kind}, {self.units.name}), {len(self.grids)} grids, plane {self.plane}"
        )

    def _table(self) -> Mapping[str, Any]:
        frac = self.effective_mass_fraction
        return {
            "mode": [m.number for m in self.modes],
            "frequency_hz": [m.frequency_hz for m in self.modes],
            "generalized_mass": [m.generalized_mass for m in self.modes],
            "kind": [m.kind for m in self.modes],
            "in_plane_fraction": [m.in_plane_fraction for m in self.modes],
            "effective_mass_fraction": [None] * len(self.modes) if frac is None else list(frac),
            "kept": [m.kept for m in self.modes],
        }

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: every run mode, the kept ones with their largest slopes, the checks."""
        frac = self.effective_mass_fraction
        omega = self.model.omega_rad_s
        assert omega is not None
        mass = self.model.generalized_mass_kg
        modes = []
        for k, m in enumerate(self.modes):
            row = m.to_dict()
            row["effective_mass_fraction"] = None if frac is None else float(frac[k])
            modes.append(row)
        return {
            "source": self.run.source,
            "format": self.run.kind,
            "title": self.run.title,
            "units": self.units.name,
            "axis": self.axis,
            "plane": self.plane,
            "grids": list(self.grids),
            "slope_source": self.slope_source,
            "modes": modes,
            "kept": [
                {
                    "number": n,
                    "frequency_hz": float(omega[k] / (2 * np.pi)),
                    "generalized_mass_kg": None if mass is None else float(mass[k]),
                    "largest_slope_per_m": float(self.largest_slope[k]),
                }
                for k, n in enumerate(self.kept)
            ],
            "checks": dict(self.checks),
        }


def _rigid(
    run: NastranRun, time_s: float, rigid_below_hz: float
) -> tuple[FloatArray, NDArray[np.bool_]]:
    if not (np.isfinite(rigid_below_hz) and rigid_below_hz >= 0):
        raise InputError(f"rigid_below_hz = {rigid_below_hz}: must be a number >= 0")
    freq_hz = run.cycles / time_s
    return freq_hz, (run.eigenvalues <= 0) | (freq_hz < rigid_below_hz)


def list_nastran_modes(
    source: str | os.PathLike[str] | NastranRun,
    *,
    units: str | None = None,
    rigid_below_hz: float = 0.01,
) -> tuple[ImportedMode, ...]:
    """The run's mode table, rigid-body modes marked, before any grid is chosen.

    Parameters
    ----------
    source : path-like or NastranRun
    units : str, optional
        The run's unit system; only its time unit matters here (default: seconds).
    rigid_below_hz : float

    Returns
    -------
    tuple of ImportedMode
        In the run's order; ``kind`` is ``"rigid"`` or ``"elastic"``, ``kept`` False.
    """
    run = source if isinstance(source, NastranRun) else read_nastran(source)
    time_s = 1.0 if units is None else unit_system(units).time_s
    freq_hz, rigid = _rigid(run, time_s, rigid_below_hz)
    return tuple(
        ImportedMode(
            number=int(run.mode_numbers[j]),
            frequency_hz=float(freq_hz[j]),
            generalized_mass=None
            if run.generalized_mass is None
            else float(run.generalized_mass[j]),
            rigid=bool(rigid[j]),
            kind="rigid" if rigid[j] else "elastic",
            in_plane_fraction=float("nan"),
            kept=False,
        )
        for j in range(run.n_modes)
    )


def _geometry(axis: str, plane: str) -> tuple[int, int, int, float, float]:
    """(axis, lateral, rotation) component indices, the forward sign and Levi-Civita sign."""
    a = axis.strip().lower()
    sign = -1.0 if a.startswith("-") else 1.0
    a = a.lstrip("+-")
    if a not in _AXES:
        raise InputError(
            f"axis {axis!r}: allowed 'x', 'y', 'z' (or '-x' etc. when the nose points that way)"
        )
    pl = plane.strip().lower()
    if len(pl) != 2 or a not in pl or pl[0] == pl[1] or any(c not in _AXES for c in pl):
        raise InputError(
            f"plane {plane!r}: two of x, y, z including the axis {a!r} (e.g. {a + ('z' if a != 'z' else 'x')!r})"
        )
    b = pl.replace(a, "", 1)
    ia, ib = _AXES.index(a), _AXES.index(b)
    ic = 3 - ia - ib
    eps = 1.0 if (ia, ib, ic) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    return ia, ib, ic, sign, eps


def import_nastran(
    source: str | os.PathLike[str] | NastranRun,
    *,
    grids: Sequence[int],
    axis: str = "x",
    plane: str = "xz",
    units: str = "si",
    modes: Sequence[int] | None = None,
    normalization: str = "mass",
    reference_station_m: float | None = None,
    station_offset_m: float = 0.0,
    slopes: str = "auto",
    rigid_below_hz: float = 0.01,
    damping_ratio: float | Sequence[float] | None = None,
    bdf: str | os.PathLike[str] | None = None,
    mass_matrix: Any = None,
) -> NastranImport:
    """The bending modes of a Nastran run as a :class:`~flexdyn.structures.modal.ModalModel` at chosen grids.

    Parameters
    ----------
    source : path-like or NastranRun
        The ``.op2`` / ``.f06``, or a run already read.
    grids : sequence of int
        The grid points along the vehicle's axis (any order; sorted by station).
    axis : str
        The basic coordinate that is the station: ``"x"``, ``"y"``, ``"z"``,
        with a leading ``-`` when the nose points to the negative direction.
    plane : str
        The bending plane: two letters including the axis (``"xz"``: T3 and R2).
    units : str
        The run's unit system (:data:`~flexdyn.structures.nastran_run.UNIT_SYSTEMS`).
    modes : sequence of int, optional
        The run's mode numbers to keep (default: every elastic in-plane bending mode).
    normalization : {"mass", "max", "station"}
    reference_station_m : float, optional
        For ``"station"``: where the deflection is 1, m.
    station_offset_m : float
        Added to every station, m (``x = sign * coordinate * length_unit + offset``).
    slopes : {"auto", "rotations", "translations"}
    rigid_below_hz : float
        Modes below this frequency (or with eigenvalue <= 0) are rigid-body modes, Hz.
    damping_ratio : float or sequence of float, optional
    bdf : path-like, optional
        A bulk-data deck holding the GRID entries (when the file has no coordinates).
    mass_matrix : array_like or path-like, optional
        The g-set mass matrix (an array, an ``.npy`` file, or an ``.op4`` file read with
        pyyeti, the ``nastran`` extra) for the orthogonality check and effective masses.

    Returns
    -------
    NastranImport

    Raises
    ------
    InputError
        For a grid not in the run, a grid off the basic system, repeated
        stations, a contradicting WTMASS, no mode left to keep, or a
        normalisation the data cannot give.
    """
    run = source if isinstance(source, NastranRun) else read_nastran(source)
    try:
        return _import(
            run,
            grids,
            axis,
            plane,
            units,
            modes,
            normalization,
            reference_station_m,
            station_offset_m,
            slopes,
            rigid_below_hz,
            damping_ratio,
            bdf,
            mass_matrix,
        )
    except InputError as exc:
        if run.source in str(exc):
            raise
        raise InputError(f"{run.source}: {exc}") from exc


def _import(
    run: NastranRun,
    grids: Sequence[int],
    axis: str,
    plane: str,
    units: str,
    modes: Sequence[int] | None,
    normalization: str,
    reference_station_m: float | None,
    station_offset_m: float,
    slopes: str,
    rigid_below_hz: float,
    damping_ratio: float | Sequence[float] | None,
    bdf: str | os.PathLike[str] | None,
    mass_matrix: Any,
) -> NastranImport:
    u = unit_system(units)
    _check_wtmass(run, u)
    ia, ib, ic, sign, eps = _geometry(axis, plane)
    if slopes not in ("auto", "rotations", "translations"):
        raise InputError(f"slopes {slopes!r}: allowed 'auto', 'rotations', 'translations'")
    if normalization not in ("mass", "max", "station"):
        raise InputError(f"normalization {normalization!r}: allowed 'mass', 'max', 'station'")
    freq_hz, rigid = _rigid(run, u.time_s, rigid_below_hz)
    grid_list = [int(g) for g in grids]
    if len(grid_list) < 2:
        raise InputError(f"grids: at least 2 grids along the axis are needed, got {len(grid_list)}")
    rows = [run.grid_index(g) for g in grid_list]
    coords, where = _coordinates(run, grid_list, bdf)
    station = sign * np.array([coords[g][ia] for g in grid_list]) * u.length_m + station_offset_m
    order = np.argsort(station, kind="stable")
    station, rows = station[order], [rows[i] for i in order]
    grid_list = [grid_list[i] for i in order]
    same = np.flatnonzero(np.diff(station) <= 1e-12 * max(1.0, float(np.ptp(station))))
    if same.size:
        k = int(same[0])
        raise InputError(
            f"grids {grid_list[k]} and {grid_list[k + 1]} are at the same station "
            f"({station[k]:.6g} m along {axis}, coordinates from {where}); choose one grid "
            "per station"
        )
    vec, genm, notes = _resolve_clusters(run, rows, ib, ic, rigid)
    kinds, frac = _kinds(vec[:, rows, :], ia, ib, ic, rigid, float(np.ptp(station)) / u.length_m)
    if rigid.all():
        raise InputError(
            f"every mode is below the rigid-body threshold of {rigid_below_hz:g} Hz "
            "(rigid_below_hz; --rigid-below on the command line)"
        )
    keep = _keep(run, kinds, rigid, modes)
    phi = vec[:, rows, ib][keep].T  # (n_stations, n_kept), dimensionless
    use_rot, slope_source = _slope_choice(vec[:, rows, :], keep, ib, ic, grid_list, slopes)
    if use_rot:
        sigma = -sign * eps * vec[:, rows, 3 + ic][keep].T / u.length_m
    else:
        from scipy.interpolate import CubicSpline

        sigma = -CubicSpline(station, phi, axis=0)(station, 1)
    mass_kg = None if genm is None else genm[keep] * u.mass_kg
    phi, sigma, mass_kg = _normalize(
        phi, sigma, mass_kg, station, normalization, reference_station_m
    )
    numbers = tuple(int(n) for n in run.mode_numbers[keep])
    model = ModalModel.from_arrays(
        station,
        shapes=phi,
        slopes=sigma,
        omega_rad_s=2 * np.pi * freq_hz[keep],
        generalized_mass_kg=mass_kg,
        damping_ratio=damping_ratio,
        names=tuple(f"mode {n}" for n in numbers),
    )
    table = tuple(
        ImportedMode(
            number=int(run.mode_numbers[j]),
            frequency_hz=float(freq_hz[j]),
            generalized_mass=None
            if run.generalized_mass is None
            else float(run.generalized_mass[j]),
            rigid=bool(rigid[j]),
            kind=kinds[j],
            in_plane_fraction=float(frac[j]),
            kept=bool(keep[j]),
            note=notes[j],
        )
        for j in range(run.n_modes)
    )
    checks, eff = _checks(run, u, vec, genm, ib, mass_matrix)
    return NastranImport(
        model=model,
        run=run,
        units=u,
        modes=table,
        kept=numbers,
        grids=tuple(grid_list),
        axis=axis,
        plane=plane,
        slope_source=slope_source,
        largest_slope=np.abs(sigma).max(axis=0),
        effective_mass_fraction=eff,
        checks=checks,
    )


def _check_wtmass(run: NastranRun, u: UnitSystem) -> None:
    if run.wtmass is None or abs(run.wtmass / u.wtmass - 1.0) < 1e-3:
        return
    from flexdyn.structures.nastran_run import UNIT_SYSTEMS

    fits = [k for k, v in UNIT_SYSTEMS.items() if abs(run.wtmass / v.wtmass - 1.0) < 1e-3]
    hint = f"; units {' or '.join(repr(k) for k in fits)} fit it" if fits else ""
    raise InputError(
        f"{run.source}: mismatched units: the run has PARAM,WTMASS = {run.wtmass:.6g}, "
        f"units {u.name!r} mean WTMASS = {u.wtmass:.6g}{hint}"
    )


def _coordinates(
    run: NastranRun, grids: list[int], bdf: str | os.PathLike[str] | None
) -> tuple[dict[int, tuple[float, float, float]], str]:
    if bdf is not None:
        from flexdyn.structures.nastran_bdf import read_bdf_grids

        deck = read_bdf_grids(bdf)
        coords, systems, where = deck.coordinates, deck.systems, str(bdf)
        extra = f" (INCLUDE not found: {deck.missing_includes[0]})" if deck.missing_includes else ""
    elif run.coordinates is not None:
        coords, systems, where, extra = run.coordinates, run.coordinate_systems, run.source, ""
    else:
        raise InputError(
            f"{run.source}: holds no grid coordinates (an F06 prints them only with ECHO = SORT); "
            "give the bulk data with bdf= (--bdf)"
        )
    for g in grids:
        if g not in coords:
            raise InputError(f"{where}: grid {g} has no GRID entry{extra}")
        cp, cd = systems.get(g, (0, 0))
        if cp != 0:
            raise InputError(
                f"{where}: grid {g} is located in coordinate system {cp}; only grids located in "
                "the basic system (CP = 0) are read"
            )
        if cd != 0:
            raise InputError(
                f"{where}: grid {g} outputs its displacements in coordinate system {cd}; rerun "
                "with PARAM,OUGCORD,BASIC or CD = 0 on the axis grids"
            )
    return {g: coords[g] for g in grids}, where


def _resolve_clusters(
    run: NastranRun, rows: list[int], ib: int, ic: int, rigid: NDArray[np.bool_]
) -> tuple[FloatArray, FloatArray | None, list[str]]:
    """Rotate each cluster of repeated eigenvalues so its members lie in or out of the plane."""
    vec = run.vectors.copy()
    genm = None if run.generalized_mass is None else run.generalized_mass.astype(float).copy()
    notes = [""] * run.n_modes
    lam = run.eigenvalues
    j = 0
    while j < run.n_modes:
        k = j + 1
        while (
            k < run.n_modes
            and not rigid[k]
            and abs(lam[k] - lam[j]) <= _CLUSTER_RTOL * max(abs(lam[j]), abs(lam[k]))
        ):
            k += 1
        if k - j >= 2 and not rigid[j]:
            idx = list(range(j, k))
            w = np.ones(len(idx)) if genm is None else genm[idx]
            basis = vec[idx] / np.sqrt(w)[:, None, None]  # unit generalised mass each
            out = basis[:, rows, ic].reshape(len(idx), -1)  # out-of-plane translations
            _, _, vt = np.linalg.svd(out.T, full_matrices=True)
            rot = vt[::-1]  # smallest out-of-plane content first
            new = np.einsum("ij,jpc->ipc", rot, basis)
            vec[idx] = new
            if genm is not None:
                genm[idx] = 1.0
            span = f"{run.mode_numbers[j]}-{run.mode_numbers[k - 1]}"
            for i in idx:
                notes[i] = f"repeated frequency: modes {span} rotated into and out of the plane"
        j = k
    return vec, genm, notes


def _kinds(
    v: FloatArray, ia: int, ib: int, ic: int, rigid: NDArray[np.bool_], span: float
) -> tuple[list[str], FloatArray]:
    t = np.sum(v[:, :, :3] ** 2, axis=1)  # (n_modes, 3)
    total = t.sum(axis=1)
    twist = np.sum(v[:, :, 3 + ia] ** 2, axis=1) * max(span, 1e-300) ** 2
    frac = np.divide(t[:, ib], total, out=np.zeros_like(total), where=total > 0)
    kinds = []
    for j in range(v.shape[0]):
        if rigid[j]:
            kinds.append("rigid")
        elif total[j] == 0 and twist[j] == 0:
            kinds.append("no motion")
        elif total[j] <= 1e-9 * twist[j]:
            kinds.append("torsion")
            frac[j] = 0.0
        else:
            share = t[j] / total[j]
            kinds.append(
                "bending"
                if share[ib] >= _CLEAR
                else "out-of-plane"
                if share[ic] >= _CLEAR
                else "axial"
                if share[ia] >= _CLEAR
                else "mixed"
            )
    return kinds, frac


def _keep(
    run: NastranRun, kinds: list[str], rigid: NDArray[np.bool_], modes: Sequence[int] | None
) -> NDArray[np.bool_]:
    if modes is None:
        keep = np.array([k == "bending" for k in kinds])
        if not keep.any():
            raise InputError(
                f"{run.source}: no elastic bending mode in that plane at those grids "
                f"(kinds: {', '.join(f'{n}: {k}' for n, k in zip(run.mode_numbers, kinds, strict=True))})"
            )
        return keep
    keep = np.zeros(run.n_modes, dtype=bool)
    numbers = [int(n) for n in run.mode_numbers]
    for n in modes:
        if int(n) not in numbers:
            raise InputError(
                f"{run.source}: mode {n} is not in the run (modes {numbers[0]}..{numbers[-1]})"
            )
        j = numbers.index(int(n))
        if rigid[j]:
            raise InputError(f"{run.source}: mode {n} is a rigid-body mode; it is set aside")
        keep[j] = True
    if not keep.any():
        raise InputError("modes: at least one mode must be kept")
    return keep


def _slope_choice(
    v: FloatArray, keep: NDArray[np.bool_], ib: int, ic: int, grids: list[int], slopes: str
) -> tuple[bool, str]:
    rot = v[keep][:, :, 3 + ic]
    lat = v[keep][:, :, ib]
    missing = [g for k, g in enumerate(grids) if not rot[:, k].any() and lat[:, k].any()]
    comp = COMPONENTS[3 + ic]
    if slopes == "rotations" or (slopes == "auto" and not missing):
        return True, f"rotations ({comp})"
    why = f" (grids {', '.join(map(str, missing[:5]))} carry no {comp})" if missing else ""
    return False, f"translations ({COMPONENTS[ib]}, cubic-spline derivative){why}"


def _normalize(
    phi: FloatArray,
    sigma: FloatArray,
    mass_kg: FloatArray | None,
    station: FloatArray,
    normalization: str,
    reference: float | None,
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    big = phi[np.argmax(np.abs(phi), axis=0), np.arange(phi.shape[1])]
    if np.any(big == 0):
        k = int(np.argmax(big == 0))
        raise InputError(f"kept mode {k + 1} has no lateral deflection at the chosen grids")
    if normalization == "mass":
        if mass_kg is None:
            raise InputError(
                "normalization 'mass' needs the generalised masses, which this file does not "
                "hold (an OP2 without LAMA); use 'max' or 'station', or read the F06"
            )
        scale = np.sign(big) / np.sqrt(mass_kg)
    elif normalization == "max":
        scale = 1.0 / big
    else:
        if reference is None:
            raise InputError("normalization 'station' needs reference_station_m")
        if not station[0] <= reference <= station[-1]:
            raise InputError(
                f"reference station {reference} m is outside the grids' span "
                f"[{station[0]:.6g}, {station[-1]:.6g}] m"
            )
        from scipy.interpolate import CubicSpline

        at = np.atleast_1d(CubicSpline(station, phi, axis=0)(reference))
        if np.any(np.abs(at) < 1e-9 * np.abs(phi).max(axis=0)):
            raise InputError(f"a mode has a node at the reference station {reference} m")
        scale = 1.0 / at
    mass = None if mass_kg is None else mass_kg * scale**2
    return phi * scale + 0.0, sigma * scale + 0.0, mass  # + 0.0: no negative zeros


def _checks(
    run: NastranRun,
    u: UnitSystem,
    vec: FloatArray,
    genm: FloatArray | None,
    ib: int,
    mass_matrix: Any,
) -> tuple[dict[str, Any], FloatArray | None]:
    checks: dict[str, Any] = {
        "total_mass_kg": None if run.total_mass is None else run.total_mass * u.mass_kg,
        "wtmass": run.wtmass,
        "eigen_table": None,
        "orthogonality": None,
    }
    if run.generalized_mass is not None and run.generalized_stiffness is not None:
        k, m, lam = run.generalized_stiffness, run.generalized_mass, run.eigenvalues
        ok = np.abs(k) > 0
        checks["eigen_table"] = (
            float(np.max(np.abs(k[ok] - lam[ok] * m[ok]) / np.abs(k[ok]))) if ok.any() else 0.0
        )
    if mass_matrix is None:
        return checks, None
    from flexdyn.structures.nastran_mass import (
        dof_vectors,
        effective_mass_fractions,
        load_mass_matrix,
        mass_orthogonality,
    )

    phi = dof_vectors(vec, run.point_types)
    mass = load_mass_matrix(mass_matrix, phi.shape[0])
    checks["orthogonality"] = mass_orthogonality(phi, mass, genm)
    unit = np.zeros((1, run.grids.size, 6))
    unit[0, [i for i, t in enumerate(run.point_types) if t == "G"], ib] = 1.0
    direction = dof_vectors(unit, run.point_types)[:, 0]
    frac, total = effective_mass_fractions(phi, mass, direction)
    checks["lateral_mass_kg"] = total * u.mass_kg
    return checks, frac
