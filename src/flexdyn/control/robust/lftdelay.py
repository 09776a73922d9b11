"""The launch-vehicle LFT open at its delay: closing it with a real delay's own Pade approximant.

With ``flight.delay`` uncertain, :mod:`.lft` covers the delay's change by a complex
uncertainty (``control.robust.delaycover``) for mu, and keeps the loop open at the delay
(inputs ``[w_real, alpha_w, u_a]``, outputs ``[z_real, theta, delta, u_c]``) so that a real
delay can be substituted exactly, as the directly built loop does (the Pade approximant
of the whole delay, ``LaunchPlant.state_space``'s): the destabilising delay and the
worst-case gain's parameters are real delays, not points of the cover.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from flexdyn.exceptions import InputError

__all__ = ["PADE_ORDER", "Exact", "close_at_delay", "pade_ss"]

FloatArray = NDArray[np.float64]

#: The order of the delay's Pade approximant, as ``LaunchPlant.state_space``'s default.
PADE_ORDER = 4


@dataclass(frozen=True, eq=False)
class Exact:
    """The loop open at the delay (inputs ``[w_real, alpha_w, u_a]``, outputs ``[z_real,
    theta, delta, u_c]``), for the exact substitution of a delay by its Pade approximant."""

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray
    real: NDArray[np.int_]  # the LFT's channels kept (all but the delay's)
    param: int  # the delay's parameter


def pade_ss(tau: float) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``(A, B, C, D)`` of the delay ``tau`` (s, >= 0) by its Pade approximant (1 at 0)."""
    import control

    if not (np.isfinite(tau) and tau >= 0):
        raise InputError(f"flight.delay = {tau:g} s: a delay must be >= 0")
    if tau == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    sys = control.ss(control.tf(*control.pade(tau, PADE_ORDER)))
    return tuple(np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))  # type: ignore[return-value]


def close_at_delay(
    ex: Exact, dl: FloatArray, tau: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """``(A, B, C, D)`` from the wind to ``[theta, delta]``: ``ex`` closed by the real
    channels' ``dl`` and by the Pade approximant of the delay ``tau`` (s)."""
    ap, bp, cp, dp = pade_ss(tau)
    nr, npd = dl.size, ap.shape[0]
    # inputs u = [w_real, u_a], outputs y = [z_real, u_c]; u = Dk y + Ck xk
    iu = np.r_[np.arange(nr), nr + 1]
    iy = np.r_[np.arange(nr), nr + 2]
    dk = np.zeros((nr + 1, nr + 1))
    dk[np.arange(nr), np.arange(nr)] = dl
    dk[nr, nr] = float(dp[0, 0])
    ck = np.zeros((nr + 1, npd))
    ck[nr] = cp[0]
    bk = np.zeros((npd, nr + 1))
    bk[:, nr] = bp[:, 0]
    cy, dyu, dya = ex.C[iy], ex.D[np.ix_(iy, iu)], ex.D[iy, nr]
    e = np.eye(nr + 1) - dk @ dyu
    if np.linalg.cond(e) > 1e12:
        raise InputError("the perturbed loop is not well posed (I - D Delta singular)")
    lx = np.linalg.solve(e, dk @ cy)
    lk = np.linalg.solve(e, ck)
    la = np.linalg.solve(e, dk @ dya)
    bu, ba = ex.B[:, iu], ex.B[:, nr]
    a = np.block(
        [
            [ex.A + bu @ lx, bu @ lk],
            [bk @ (cy + dyu @ lx), ap + bk @ dyu @ lk],
        ]
    )
    b = np.concatenate([ba + bu @ la, bk @ (dyu @ la + dya)])[:, None]
    co, dou, doa = ex.C[nr : nr + 2], ex.D[nr : nr + 2][:, iu], ex.D[nr : nr + 2, nr]
    c = np.hstack([co + dou @ lx, dou @ lk])
    dd = (dou @ la + doa)[:, None]
    return a, b, c, dd
