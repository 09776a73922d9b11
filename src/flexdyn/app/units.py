"""Unit parsing at the boundary: ``"19.3 m"``, ``"4.5 lbf"``, ``"0.8025 s"`` -> SI floats.

The numerical core never sees a unit; values are converted here, once, when a
file or an option is read.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import pint

from flexdyn.exceptions import InputError

__all__ = ["quantity_to_si", "registry"]


@cache
def registry() -> pint.UnitRegistry:
    """The one unit registry (a constant table of units, built on first use)."""
    return pint.UnitRegistry()


def quantity_to_si(value: Any, dimension: str, *, where: str) -> float:
    """Convert a number or a ``"value unit"`` string to a float in SI units.

    Parameters
    ----------
    value : float or str
        A bare number (taken as already in SI) or a string with a unit.
    dimension : str
        The required dimension in pint's notation, e.g. ``"[length]"``,
        ``"1/[time]"``, ``"[mass]*[length]**2"``; ``""`` for dimensionless
        (radians are dimensionless).
    where : str
        Names the file and key for error messages.

    Returns
    -------
    float
        The magnitude in SI base units (m, kg, s, N, rad).

    Raises
    ------
    InputError
        If the value is not a number, has an unknown unit, or the wrong dimension.

    Examples
    --------
    >>> round(quantity_to_si("16 ft", "[length]", where="x"), 4)
    4.8768
    >>> quantity_to_si(2.5, "[length]", where="x")
    2.5
    """
    if isinstance(value, bool):
        raise InputError(f"{where}: expected a number, got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise InputError(f"{where}: expected a number or a 'value unit' string, got {value!r}")
    ureg = registry()
    try:
        q: Any = ureg.Quantity(value)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        raise InputError(f"{where}: cannot read {value!r} as a quantity ({exc})") from exc
    want = ureg.get_dimensionality(dimension) if dimension else ureg.dimensionless.dimensionality
    if q.dimensionality != want:
        allowed = dimension or "dimensionless"
        raise InputError(
            f"{where}: {value!r} has dimension {q.dimensionality}, but {allowed} is required"
        )
    try:
        mag = q.to_base_units().magnitude
    except pint.errors.PintError as exc:  # pragma: no cover - defensive
        raise InputError(f"{where}: cannot convert {value!r} to SI ({exc})") from exc
    return float(mag)
