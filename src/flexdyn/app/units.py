"""Unit parsing at the boundary: ``"19.3 m"``, ``"4.5 lbf"``, ``"0.8025 s"`` -> SI floats.

The numerical core never sees a unit; values are converted here, once, when a
file or an option is read.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from functools import cache
from typing import Any

import numpy as np

from flexdyn.exceptions import InputError

__all__ = ["parse_stations", "quantity_to_si", "registry"]

_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d{1,3})?"
_TOKEN = re.compile(
    r"\s*(?:(?P<num>" + _NUMBER + r")|(?P<name>[A-Za-z_\u00b0\u00b5\u03bc\u03a9][A-Za-z_0-9]*)"
    r"|(?P<pow>\*\*|\^)|(?P<op>[*/])|(?P<par>[()]))"
)
_MAX_TEXT = 100


def _check_syntax(text: str, where: str) -> None:
    """Refuse anything but ``number [unit expression]`` before pint evaluates it.

    The unit expression is names, ``*``, ``/``, parentheses and powers by a small
    constant (``m^2``, ``s**-2``); exponent towers (``10**10**10``), code
    (``__import__("os")``) and stray characters never reach the parser.
    """
    bad = f"{where}: cannot read {text[:40]!r} as a quantity: write a number and a unit, e.g. '4.5 lbf'"
    if len(text) > _MAX_TEXT:
        raise InputError(f"{where}: {len(text)} characters is too long for a quantity")
    pos, tokens = 0, []
    stripped = text.strip()
    while pos < len(stripped):
        m = _TOKEN.match(stripped, pos)
        if not m or m.end() == pos:
            raise InputError(bad)
        tokens.append((m.lastgroup, m.group(m.lastgroup or "")))
        pos = m.end()
    if not tokens or tokens[0][0] != "num":
        raise InputError(bad)
    depth = 0
    for k, (kind, val) in enumerate(tokens):
        prev = tokens[k - 1][0] if k else None
        nxt_kind = tokens[k + 1][0] if k + 1 < len(tokens) else None
        if kind == "num" and k and prev != "pow" and not (val == "1" and nxt_kind == "op"):
            raise InputError(bad)  # numbers only lead, are exponents, or the 1 of "1/s"
        if kind == "pow":
            nxt = tokens[k + 1] if k + 1 < len(tokens) else (None, "")
            if prev not in ("name", "par") or nxt[0] != "num" or abs(float(nxt[1])) > 8:
                raise InputError(
                    f"{where}: {text[:40]!r}: powers must be small constants, like m^2"
                )
            after = tokens[k + 2][0] if k + 2 < len(tokens) else None
            if after == "pow":
                raise InputError(f"{where}: {text[:40]!r}: powers of powers are not allowed")
        if kind == "par":
            depth += 1 if val == "(" else -1
            if depth < 0 or depth > 3:
                raise InputError(bad)
    if depth:
        raise InputError(bad)


@cache
def registry() -> Any:
    """The one ``pint.UnitRegistry`` (a constant table of units, built on first use)."""
    import pint

    try:  # parsed definitions cached in the user's cache folder: 0.03 s instead of 0.4 s
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # no writable cache folder (or no cache support): parse every time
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

    Notes
    -----
    Only ``number [unit expression]`` is read: names, ``*``, ``/``, parentheses and
    small constant powers. An angular frequency (dimension ``1/[time]``, rad/s)
    given in Hz is converted as cycles per second: ``"0.8 Hz"`` is 5.0265 rad/s.

    Examples
    --------
    >>> round(quantity_to_si("16 ft", "[length]", where="x"), 4)
    4.8768
    >>> round(quantity_to_si("0.8 Hz", "1/[time]", where="x"), 4)
    5.0265
    >>> quantity_to_si(2.5, "[length]", where="x")
    2.5
    """
    if isinstance(value, bool):
        raise InputError(f"{where}: expected a number, got {value!r}")
    if isinstance(value, int | float):
        x = float(value)
        if not math.isfinite(x):
            raise InputError(f"{where}: {value!r} is not a finite number")
        return x
    if not isinstance(value, str):
        raise InputError(
            f"{where}: expected a number or a 'value unit' string, got {type(value).__name__}"
        )
    _check_syntax(value, where)
    import pint

    ureg = registry()
    try:
        q: Any = ureg.Quantity(value)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        first = str(exc).splitlines()[0][:80] if str(exc) else type(exc).__name__
        raise InputError(f"{where}: cannot read {value!r} as a quantity ({first})") from exc
    except Exception as exc:  # pint's parser can fail in other ways on odd input
        raise InputError(f"{where}: cannot read {value!r} as a quantity") from exc
    want = ureg.get_dimensionality(dimension) if dimension else ureg.dimensionless.dimensionality
    if q.dimensionality != want:
        allowed = dimension or "dimensionless"
        raise InputError(
            f"{where}: {value!r} has dimension {q.dimensionality}, but {allowed} is required"
        )
    try:
        mag = float(q.to_base_units().magnitude)
    except (pint.errors.PintError, TypeError, ValueError, OverflowError) as exc:
        raise InputError(f"{where}: cannot convert {value!r} to SI") from exc
    if dimension == "1/[time]" and any("hertz" in str(u) for u, _ in q.unit_items()):
        mag *= 2 * math.pi  # an angular frequency given in Hz: cycles, not radians, per second
    if not math.isfinite(mag):
        raise InputError(f"{where}: {value!r} is not a finite quantity")
    return mag


def parse_stations(
    values: Sequence[str], *, where: str, dimension: str = "[length]"
) -> tuple[float, ...]:
    """Parse CLI station options (``"19.3"``, ``"63.3ft"``) to metres (or times to seconds)."""
    what = (
        "a time must be a finite number (s"
        if dimension == "[time]"
        else "a station must be a finite number (m"
    )
    out = []
    for v in values:
        try:
            x = float(v)
        except ValueError:
            x = quantity_to_si(v, dimension, where=where)
        if not np.isfinite(x):
            raise InputError(f"{where} {v!r}: {what}, or with a unit)")
        out.append(x)
    return tuple(out)
