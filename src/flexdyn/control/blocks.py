"""A user's own python-control block (filter, servo, sensor) as the matrices a loop needs."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.exceptions import InputError

__all__ = ["check_siso", "proper_polynomials", "siso_matrices"]

FloatArray = NDArray[np.float64]


def check_siso(system: Any, name: str, *, continuous: bool = True) -> Any:
    """``system`` itself, if it is a SISO python-control system (continuous unless allowed).

    Raises
    ------
    InputError
        Not an LTI system, not SISO, discrete-time where a continuous one is needed, or
        discrete with an unspecified sample time.
    """
    import control

    if not isinstance(system, control.LTI):
        raise InputError(
            f"{name} must be a python-control system (python-control LTI: TransferFunction "
            f"or StateSpace), got {type(system).__name__}"
        )
    if (system.ninputs, system.noutputs) != (1, 1):
        raise InputError(
            f"{name} must be SISO; it has {system.ninputs} inputs and {system.noutputs} "
            "outputs: pick one channel, e.g. sys[0, 0]"
        )
    if system.dt is True:
        raise InputError(
            f"{name} is discrete with an unspecified sample time (dt=True): give dt in s"
        )
    if continuous and system.dt not in (0, None):
        raise InputError(
            f"{name} is discrete-time (dt = {system.dt}); the loop is continuous: give its "
            "continuous equivalent (control.d2c) or model the sampling in the loop"
        )
    return system


def proper_polynomials(system: Any, name: str) -> tuple[FloatArray, FloatArray]:
    """Numerator and denominator coefficients (highest power first) of a continuous, SISO,
    proper python-control system.

    Raises
    ------
    InputError
        Not an LTI system, not SISO, discrete-time, improper, or not finite.

    Examples
    --------
    >>> import control
    >>> num, den = proper_polynomials(control.tf([2.0, 1.0], [2.0, 4.0]), "controller")
    >>> num.tolist(), den.tolist()
    ([2.0, 1.0], [2.0, 4.0])
    """
    import control

    tf = control.tf(check_siso(system, name))
    num = np.trim_zeros(np.asarray(tf.num[0][0], dtype=float), "f")
    den = np.trim_zeros(np.asarray(tf.den[0][0], dtype=float), "f")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))) or den.size == 0:
        raise InputError(f"{name} has non-finite or no coefficients")
    if num.size == 0:
        raise InputError(f"{name} is identically zero")
    if num.size > den.size:
        raise InputError(
            f"{name} must be proper (numerator degree {num.size - 1} > denominator degree "
            f"{den.size - 1})"
        )
    return num, den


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

    ss = control.ss(check_siso(system, name))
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
