"""A user's own python-control block (filter, servo, sensor) as the matrices a loop needs."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.exceptions import InputError

__all__ = ["siso_matrices"]

FloatArray = NDArray[np.float64]


def siso_matrices(system: Any, name: str) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(A, B, C)`` of a continuous, SISO, strictly proper python-control system.

    Parameters
    ----------
    system : control.TransferFunction or control.StateSpace
    name : str
        What the block is, for the messages ("filter", "servo").

    Returns
    -------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n,)
    C : ndarray, shape (n,)

    Raises
    ------
    InputError
        Not an LTI system, not SISO, discrete-time, not strictly proper (a block with
        direct feedthrough would make the loop algebraic), of order 0, or not finite.

    Examples
    --------
    >>> import control
    >>> a, b, c = siso_matrices(control.tf([2.0], [1.0, 2.0]), "servo")
    >>> float(c @ np.linalg.solve(-a, b))  # DC gain
    1.0
    """
    import control

    if not isinstance(system, control.LTI):
        raise InputError(f"{name} must be a python-control system, got {type(system).__name__}")
    if (system.ninputs, system.noutputs) != (1, 1):
        raise InputError(
            f"{name} must be SISO; it has {system.ninputs} inputs and {system.noutputs} outputs"
        )
    if system.dt not in (0, None):
        raise InputError(
            f"{name} is discrete-time (dt = {system.dt}); the pitch loop is continuous: give its "
            "continuous equivalent (control.d2c) or model the sampling in the loop"
        )
    ss = control.ss(system)
    a, b, c, d = (np.asarray(m, dtype=float) for m in (ss.A, ss.B, ss.C, ss.D))
    if a.shape[0] == 0:
        raise InputError(
            f"{name} has no dynamics (order 0): a static gain belongs in the loop gain"
        )
    if not all(np.all(np.isfinite(m)) for m in (a, b, c, d)):
        raise InputError(f"{name} has non-finite coefficients")
    if np.any(d != 0):
        raise InputError(
            f"{name} must be strictly proper (no direct feedthrough, D = 0); got D = {float(d.ravel()[0]):g}"
        )
    return a, b[:, 0], c[0]
