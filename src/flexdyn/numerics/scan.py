"""The first point of a scan where a predicate turns true, refined by bisection.

Stability along a ray of parameters (``t u``, ``t`` growing from 0) is judged this way: a
scan of increasing ``t`` finds the first unstable point, and the bracket it leaves with the
previous (stable) point is halved. A window narrower than the scan's spacing can be missed;
callers that need a guarantee use a count (e.g. the argument principle) instead.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

__all__ = ["first_true"]


def first_true(pred: Callable[[float], bool], ts: Iterable[float], halvings: int) -> float:
    """The first ``t`` of the increasing scan ``ts`` where ``pred`` holds, refined.

    Parameters
    ----------
    pred : callable
        ``pred(t)``, true past the change; ``t`` dimensionless (a scaling).
    ts : iterable of float
        The scan, increasing, dimensionless; the bracket of its first point is ``[0, t]``.
    halvings : int
        Bisections of the bracket ``[previous, first true]``.

    Returns
    -------
    float
        The bracket's upper end after the halvings (``pred`` true there); inf when ``pred``
        holds at no point of the scan.

    Examples
    --------
    >>> round(first_true(lambda t: t > 0.3, [0.25, 0.5, 0.75], 20), 6)
    0.3
    """
    prev = 0.0
    for t in ts:
        t = float(t)
        if pred(t):
            lo, hi = prev, t
            for _ in range(halvings):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if pred(mid) else (mid, hi)
            return hi
        prev = t
    return float("inf")
