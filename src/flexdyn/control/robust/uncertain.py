"""Uncertain parameters by their vehicle-file names, their bounds, and direct substitution.

A parameter is named as in the vehicle file's ``[flight]`` table (values in SI):

========================================  ==========  =======================================
key                                       unit        what
========================================  ==========  =======================================
``flight.attitude_gain``                  1           ``K_theta`` at the time
``flight.normal_force``                   N/rad       ``N_alpha``
``flight.center_of_pressure``             m           station of the centre of pressure
``flight.frequencies[j]``                 rad/s       mode ``j`` (1-based); no index: each mode
``flight.damping_ratio[j]``               1           idem
``flight.generalized_mass[j]``            kg          idem
``sensors.slopes[i][j]``                  1/m         slope of mode ``j`` at gyro ``i``; ``[i]``: each mode
``flight.actuator.bandwidth``             rad/s       the actuator's natural frequency
``flight.slosh[k].mass``                  kg          tank ``k``'s sloshing mass; no index: each
``flight.delay``                          s           the command's delay (a complex cover)
========================================  ==========  =======================================

A slosh mass is uncertain **at a held total mass** (the propellant load is known, the
part of it that sloshes is not): the mass taken by the pendulum is taken from the rigid
vehicle at its centre of mass, so the axial acceleration ``a = (T - A) / (m + sum m_k)``
is unchanged. Then the mass enters the equations of motion linearly (the pendulum's
frequency ``sqrt(a / L)`` does not depend on it) and the LFT is exact. With the total
mass free instead (the file's ``mass`` held), ``a`` depends on ``m_k`` and the slosh
damping ``2 zeta sqrt(a / L) m_k L^2`` holds ``sqrt(1 / (m + sum m_k))``: not rational in
``m_k``, so no exact LFT exists unless every tank's damping ratio is 0.

The delay ``tau`` is not rational: the loop keeps its nominal delay's Pade approximant and
the change ``exp(-s (tau - tau0)) - 1`` is covered by a complex dynamic uncertainty
(``control.robust.delaycover``); the margin is then that of the covering (larger) set.

Each parameter ``p`` lies in ``[lo, hi]`` around its nominal ``p0`` (``lo < p0 < hi``).
It is normalised to ``d`` in ``[-1, 1]`` by the bilinear map (MATLAB ``ureal``'s for an
asymmetric range)::

    p = p0 + c d / (1 - e d),   c = 2 a b / (a + b),   e = (b - a) / (a + b),

``a = p0 - lo``, ``b = hi - p0``: ``d = -1, 0, 1`` give ``lo, p0, hi``, and the box scaled
by ``k`` is ``|d| <= k`` (symmetric ranges: ``e = 0``, the plain linear scaling). The map
is itself an LFT, so the normalised loop is an LFT in ``d`` with the same repetitions.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from flexdyn.control.launch.flight import FlightControlLaw, LaunchVehicle
from flexdyn.control.launch.plant import FrozenPoint
from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.structures.modal import ModalModel

__all__ = ["KEYS", "UNCERTAIN_KEYS", "UncertainParameter", "UncertainSpec", "resolve", "substitute"]

#: The supported keys (an index ``[j]`` is 1-based) and their SI units.
KEYS: dict[str, str] = {
    "flight.attitude_gain": "1",
    "flight.normal_force": "N/rad",
    "flight.center_of_pressure": "m",
    "flight.frequencies": "rad/s",
    "flight.damping_ratio": "1",
    "flight.generalized_mass": "kg",
    "sensors.slopes": "1/m",
    "flight.actuator.bandwidth": "rad/s",
    "flight.slosh.mass": "kg",
    "flight.delay": "s",
}

_NOT_YET = {
    "flight.slosh": "of a slosh tank only the mass is uncertain (flight.slosh[k].mass)",
}

_KEY = re.compile(r"^([a-z_.]+?)((?:\[\d+\])*)$")
_SLOSH = re.compile(r"^flight\.slosh((?:\[\d+\])*)\.mass$")


#: The same table under its public name (``flexdyn.UNCERTAIN_KEYS``).
UNCERTAIN_KEYS = KEYS


@dataclass(frozen=True)
class UncertainSpec(Displayable):
    """What the user asks for: a key and a range, relative or absolute.

    Attributes
    ----------
    key : str
        A key of :data:`KEYS`, with or without the mode / gyro index.
    percent : float or None
        Symmetric range ``p0 (1 +- percent / 100)``.
    lower, upper : float or None
        Absolute range in SI units (``percent`` None).
    """

    key: str
    percent: float | None = None
    lower: float | None = None
    upper: float | None = None

    def __post_init__(self) -> None:
        if self.percent is None and (self.lower is None or self.upper is None):
            raise InputError(f"--uncertain {self.key}: give PCT% or LO:HI")
        if self.percent is not None and not (np.isfinite(self.percent) and 0 < self.percent < 100):
            raise InputError(f"--uncertain {self.key}={self.percent}%: a percentage in (0, 100)")
        for v in (self.lower, self.upper):
            if v is not None and not np.isfinite(v):
                raise InputError(f"--uncertain {self.key}: bounds must be finite numbers")


@dataclass(frozen=True)
class UncertainParameter:
    """One real uncertain parameter at one frozen time.

    Attributes
    ----------
    key : str
        Fully indexed (``flight.frequencies[2]``).
    nominal, lower, upper : float
        SI (unit ``unit``), ``lower < nominal < upper``.
    unit : str
    valid : tuple of float
        Where the loop's model holds (a frequency or mass above zero, a centre of pressure
        inside its spline piece): the margin is capped where the scaled box leaves it.
    """

    key: str
    nominal: float
    lower: float
    upper: float
    unit: str
    valid: tuple[float, float] = (-np.inf, np.inf)

    def __post_init__(self) -> None:
        if not (self.lower < self.nominal < self.upper):
            raise InputError(
                f"--uncertain {self.key}: the range [{self.lower:g}, {self.upper:g}] {self.unit} "
                f"must contain the nominal value {self.nominal:g} {self.unit} strictly inside"
            )

    @property
    def symmetric(self) -> bool:
        a, b = self.nominal - self.lower, self.upper - self.nominal
        return bool(abs(a - b) <= 1e-12 * max(a, b))

    @property
    def scaling(self) -> tuple[float, float]:
        """``(c, e)`` of ``p = p0 + c d / (1 - e d)``."""
        a, b = self.nominal - self.lower, self.upper - self.nominal
        return 2 * a * b / (a + b), 0.0 if self.symmetric else (b - a) / (a + b)

    @property
    def note(self) -> str | None:
        """How the parameter enters the analysis, when not as a plain real (for reports)."""
        if self.covered:
            return (
                "a complex dynamic cover of exp(-s (tau - tau0)) - 1 (the nominal delay's Pade "
                "kept): the margin is that of the covering set, conservative for the delay; "
                "the destabilising delay is a real one, verified by direct substitution"
            )
        if self.key.startswith("flight.slosh"):
            return (
                "at the held total mass: the sloshing mass is traded with the rigid vehicle at "
                "its centre of mass, so the axial acceleration is unchanged (exact LFT)"
            )
        return None

    @property
    def covered(self) -> bool:
        """A delay: covered by a complex uncertainty, its range scaled linearly each side."""
        return self.key == "flight.delay"

    def value(self, d: float) -> float:
        """The parameter at normalised ``d`` (``|d| < 1 / |e|``; a delay: ``p0 + a d`` below,
        ``p0 + b d`` above, ``a, b`` the range's sides)."""
        if self.covered:
            side = self.nominal - self.lower if d < 0 else self.upper - self.nominal
            return float(self.nominal + side * d)
        c, e = self.scaling
        return float(self.nominal + c * d / (1 - e * d))

    def range_at(self, k: float) -> tuple[float, float]:
        """The parameter's range when the box is scaled by ``k`` (``|d| <= k``)."""
        return self.value(-k), self.value(k)

    def max_scale(self) -> float:
        """The largest ``k`` for which the scaled range stays in ``valid`` (and finite)."""
        if self.covered:
            lo, hi = self.valid
            a, b = self.nominal - self.lower, self.upper - self.nominal
            return float(min((self.nominal - lo) / a, (hi - self.nominal) / b))
        c, e = self.scaling
        k = 1 / abs(e) if e else np.inf
        lo, hi = self.valid
        # p(d) is monotone increasing; solve p(d) = lo for d < 0 and p(d) = hi for d > 0
        if np.isfinite(lo):
            d = (lo - self.nominal) / (c + e * (lo - self.nominal))
            k = min(k, abs(d))
        if np.isfinite(hi):
            d = (hi - self.nominal) / (c + e * (hi - self.nominal))
            k = min(k, abs(d))
        return float(k)


def _index(key: str, text: str, n: int, what: str) -> int:
    j = int(text)
    if not 1 <= j <= n:
        raise InputError(f"--uncertain {key}: {what} {j} does not exist (1 to {n})")
    return j


def _parse_key(key: str) -> tuple[str, list[int]]:
    sl = _SLOSH.match(key.strip())
    if sl is not None:
        return "flight.slosh.mass", [int(x) for x in re.findall(r"\[(\d+)\]", sl.group(1))]
    if key.strip().startswith("flight.slosh"):
        raise InputError(f"--uncertain {key}: {_NOT_YET['flight.slosh']}")
    m = _KEY.match(key.strip())
    if m is None:
        raise InputError(f"--uncertain {key!r}: not a parameter name; allowed {', '.join(KEYS)}")
    base = m.group(1)
    idx = [int(x) for x in re.findall(r"\[(\d+)\]", m.group(2))]
    for bad, why in _NOT_YET.items():
        if base.startswith(bad):
            raise InputError(f"--uncertain {key}: {why}")
    if base not in KEYS:
        raise InputError(f"--uncertain {key!r}: unknown parameter; allowed {', '.join(KEYS)}")
    return base, idx


def nominal_value(vehicle: LaunchVehicle, point: FrozenPoint, key: str) -> float:
    """The nominal value of a fully indexed key at ``point`` (SI)."""
    base, idx = _parse_key(key)
    modes = point.modes
    if base == "flight.attitude_gain":
        return vehicle.law.gains_at(point.time_s)[0]
    if base == "flight.actuator.bandwidth":
        return vehicle.law.actuator_bandwidth_rad_s
    if base == "flight.delay":
        return vehicle.law.delay_s
    if base == "flight.slosh.mass":
        return point.slosh[idx[0] - 1].mass_kg
    if base in ("flight.normal_force", "flight.center_of_pressure"):
        if point.aero is None:
            raise InputError(f"--uncertain {key}: the vehicle has no aerodynamics")
        a = point.aero
        return a.normal_force_n_per_rad if base == "flight.normal_force" else a.center_of_pressure_m
    if modes is None:
        raise InputError(f"--uncertain {key}: the vehicle has no bending modes")
    assert modes.omega_rad_s is not None and modes.generalized_mass_kg is not None
    if base == "sensors.slopes":
        i = idx[0] - 1
        return float(modes.slopes_at(vehicle.law.gyro_stations_m[i])[idx[1] - 1])
    j = idx[0] - 1
    if base == "flight.frequencies":
        return float(modes.omega_rad_s[j])
    if base == "flight.damping_ratio":
        return 0.0 if modes.damping_ratio is None else float(modes.damping_ratio[j])
    return float(modes.generalized_mass_kg[j])


def _expand(vehicle: LaunchVehicle, point: FrozenPoint, key: str) -> list[str]:
    base, idx = _parse_key(key)
    nm = 0 if point.modes is None else point.modes.n_modes
    ng = len(vehicle.law.gyro_stations_m)
    if base in ("flight.frequencies", "flight.damping_ratio", "flight.generalized_mass"):
        if len(idx) > 1:
            raise InputError(f"--uncertain {key}: one mode index, as {base}[1]")
        if nm == 0:
            raise InputError(f"--uncertain {key}: the vehicle has no bending modes")
        js = [_index(key, str(idx[0]), nm, "mode")] if idx else list(range(1, nm + 1))
        return [f"{base}[{j}]" for j in js]
    if base == "sensors.slopes":
        if not idx or len(idx) > 2:
            raise InputError(f"--uncertain {key}: name the gyro, as sensors.slopes[1] or [1][2]")
        if nm == 0:
            raise InputError(f"--uncertain {key}: the vehicle has no bending modes")
        i = _index(key, str(idx[0]), ng, "gyro")
        js = [_index(key, str(idx[1]), nm, "mode")] if len(idx) == 2 else list(range(1, nm + 1))
        return [f"sensors.slopes[{i}][{j}]" for j in js]
    if base == "flight.slosh.mass":
        ns = len(point.slosh)
        if ns == 0:
            raise InputError(
                f"--uncertain {key}: the vehicle has no slosh tanks ([[flight.slosh]])"
            )
        if len(idx) > 1:
            raise InputError(f"--uncertain {key}: one tank index, as flight.slosh[1].mass")
        qs = [_index(key, str(idx[0]), ns, "slosh tank")] if idx else list(range(1, ns + 1))
        return [f"flight.slosh[{q}].mass" for q in qs]
    if base == "flight.delay" and vehicle.law.delay_s <= 0:
        raise InputError(
            f"--uncertain {key}: the law has no delay (flight.delay = 0); give it a nominal one"
        )
    if idx:
        raise InputError(f"--uncertain {key}: {base} takes no index")
    return [base]


def _valid(point: FrozenPoint, key: str) -> tuple[float, float]:
    base, _ = _parse_key(key)
    if base in (
        "flight.frequencies",
        "flight.generalized_mass",
        "flight.actuator.bandwidth",
        "flight.slosh.mass",
        "flight.delay",
    ):
        return (0.0, np.inf)
    if base in ("flight.damping_ratio", "flight.normal_force"):
        return (0.0, np.inf)
    if base == "flight.attitude_gain":
        return (0.0, np.inf)
    if base == "flight.center_of_pressure":
        assert point.aero is not None and point.modes is not None
        x = point.modes.x_m
        x0 = point.aero.center_of_pressure_m
        i = int(np.clip(np.searchsorted(x, x0, side="right") - 1, 0, x.size - 2))
        return (float(x[i]), float(x[i + 1]))
    return (-np.inf, np.inf)


def resolve(
    vehicle: LaunchVehicle, point: FrozenPoint, specs: Sequence[UncertainSpec]
) -> tuple[UncertainParameter, ...]:
    """The uncertain parameters at ``point``: keys expanded per mode, ranges in SI.

    Parameters
    ----------
    vehicle : LaunchVehicle
    point : FrozenPoint
        The frozen time (from the vehicle's schedule).
    specs : sequence of UncertainSpec

    Returns
    -------
    tuple of UncertainParameter
        One per fully indexed key, in the order given; a key named twice is an error.
    """
    out: list[UncertainParameter] = []
    for s in specs:
        for k in _expand(vehicle, point, s.key):
            if any(p.key == k for p in out):
                raise InputError(f"--uncertain {k}: named twice")
            p0 = nominal_value(vehicle, point, k)
            if s.percent is not None:
                r = abs(p0) * s.percent / 100
                if r == 0:
                    raise InputError(f"--uncertain {k}: the nominal value is 0; give a range LO:HI")
                lo, hi = p0 - r, p0 + r
            else:
                assert s.lower is not None and s.upper is not None
                lo, hi = s.lower, s.upper
            out.append(UncertainParameter(k, p0, lo, hi, KEYS[_parse_key(k)[0]], _valid(point, k)))
    if not out:
        raise InputError("--uncertain: name at least one parameter")
    return tuple(out)


def substitute(
    vehicle: LaunchVehicle, point: FrozenPoint, values: Mapping[str, float]
) -> tuple[LaunchVehicle, FrozenPoint, dict[tuple[int, int], float]]:
    """The vehicle and point with ``values`` (fully indexed keys, SI) put in directly.

    Returns the vehicle (its law changed), the point (its modes and aerodynamics
    changed), and the gyro slopes ``{(gyro, mode): slope}`` (0-based) that override
    the modal table's.
    """
    law: FlightControlLaw = vehicle.law
    modes = point.modes
    aero = point.aero
    tanks = list(point.slosh)
    rigid_mass = point.mass_kg
    slopes: dict[tuple[int, int], float] = {}
    om = None if modes is None else np.array(modes.omega_rad_s, dtype=float)
    gm = None if modes is None else np.array(modes.generalized_mass_kg, dtype=float)
    zeta = None
    if modes is not None:
        zeta = (
            np.zeros(modes.n_modes)
            if modes.damping_ratio is None
            else np.array(modes.damping_ratio, dtype=float)
        )
    for key, v in values.items():
        base, idx = _parse_key(key)
        if base == "flight.attitude_gain":
            law = replace(law, attitude_gain=(float(v),) * len(law.times_s))
        elif base == "flight.actuator.bandwidth":
            law = replace(law, actuator_bandwidth_rad_s=float(v))
        elif base == "flight.delay":
            law = replace(law, delay_s=float(v))
        elif base == "flight.slosh.mass":  # at the held total mass (module docstring)
            q = idx[0] - 1
            rigid_mass -= float(v) - tanks[q].mass_kg
            tanks[q] = replace(tanks[q], mass_kg=float(v))
        elif base == "flight.normal_force":
            assert aero is not None
            aero = replace(aero, normal_force_n_per_rad=float(v))
        elif base == "flight.center_of_pressure":
            assert aero is not None
            aero = replace(aero, center_of_pressure_m=float(v))
        elif base == "sensors.slopes":
            slopes[(idx[0] - 1, idx[1] - 1)] = float(v)
        else:
            assert om is not None and gm is not None and zeta is not None
            arr = {"flight.frequencies": om, "flight.generalized_mass": gm}.get(base, zeta)
            arr[idx[0] - 1] = float(v)
    if modes is not None:
        assert om is not None and gm is not None
        modes = ModalModel.from_arrays(
            modes.x_m,
            shapes=modes.shapes,
            slopes=modes.slopes,
            omega_rad_s=om,
            generalized_mass_kg=gm,
            damping_ratio=zeta,
            names=modes.names,
        )
    if rigid_mass <= 0:
        raise InputError("--uncertain flight.slosh: the slosh masses exceed the vehicle's mass")
    pt = replace(point, modes=modes, aero=aero, slosh=tuple(tanks), mass_kg=rigid_mass)
    return replace(vehicle, law=law), pt, slopes
