"""Passive modification: a tip damper between the array tip and the hub (Garg 1979, App. A).

The damping ratio each unconstrained mode gets as the tip damper ``c'_t`` grows
from zero is found by certified continuation of the exact roots (case C), and
the damper that maximises the first mode's damping by a bounded scalar search.
Too strong a damper locks the tip to the hub and the damping falls again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.numerics.continuation import continue_roots
from flexdyn.numerics.roots import newton
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.membrane_derivative import zero_function_and_derivative
from flexdyn.structures.spacecraft import Spacecraft

__all__ = ["DamperStudy", "damper_study"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True, eq=False, repr=False)
class DamperStudy(Displayable):
    """Damping of the first unconstrained modes versus the tip damper.

    Attributes
    ----------
    damper_nms_rad : ndarray, shape (n_c,)
        Physical tip dampers ``c'_t``, N m s/rad (first value 0).
    roots : ndarray of complex, shape (n_c, n_modes)
    damping_ratio : ndarray, shape (n_c, n_modes)
    best_damper_nms_rad : float
        The damper that maximises mode 1's damping ratio; when mode 1 can be made
        critically damped (a real root, ``zeta = 1``), the smallest damper that does so, N m s/rad.
    best_damping_ratio : float
    critical : bool
        True when mode 1 reaches critical damping within the range studied.
    """

    damper_nms_rad: FloatArray
    roots: ComplexArray
    damping_ratio: FloatArray
    best_damper_nms_rad: float
    best_damping_ratio: float
    critical: bool = False

    def to_dict(self) -> dict[str, object]:
        """JSON-ready study."""
        return {
            "damper_nms_rad": self.damper_nms_rad.tolist(),
            "damping_ratio": self.damping_ratio.T.tolist(),
            "best_damper_nms_rad": self.best_damper_nms_rad,
            "best_damping_ratio": self.best_damping_ratio,
            "critical": self.critical,
        }

    def _summary(self) -> str:
        kind = "critically damped" if self.critical else f"zeta = {self.best_damping_ratio:.4g}"
        return (
            f"{self.damper_nms_rad.size} dampers; best for mode 1:"
            f" {self.best_damper_nms_rad:.4g} N m s/rad ({kind})"
        )

    def _table(self) -> dict[str, object]:
        table: dict[str, object] = {"damper_nms_rad": self.damper_nms_rad}
        for j in range(self.damping_ratio.shape[1]):
            table[f"zeta_{j + 1}"] = self.damping_ratio[:, j]
        return table


def _with_damper(sc: Spacecraft, c: float) -> Spacecraft:
    arr = sc.appendages[0][0]
    if not isinstance(arr, MembraneArray):
        raise InputError("the damper study needs a membrane array")
    return sc.replace_appendage(0, replace(arr, tip_damper_nms_rad=float(c)))


def damper_study(
    spacecraft: Spacecraft, dampers_nms_rad: ArrayLike, *, n_modes: int = 3
) -> DamperStudy:
    """Damping ratios of the first ``n_modes`` U-modes for each tip damper (other elements as given).

    Parameters
    ----------
    spacecraft : Spacecraft
        Its first appendage (a membrane array) gets the tip damper; the damper
        value already in it is ignored.
    dampers_nms_rad : array_like
        Dampers ``c'_t >= 0``, N m s/rad, ascending (0 is added).
    n_modes : int
        Number of unconstrained modes whose damping is followed.
    """
    c = np.unique(np.concatenate([[0.0], np.asarray(dampers_nms_rad, dtype=float)]))
    if np.any(c < 0):
        raise InputError("dampers must be >= 0")
    base = _with_damper(spacecraft, 0.0)
    spacing = math.pi / base.transit_time_s
    z0 = base.modes("unconstrained", n=n_modes).roots

    last: list[tuple[float, Spacecraft]] = []  # the spacecraft at the damper last asked

    def at(cc: float) -> Spacecraft:
        # Newton and the continuation ask at one damper many times: build it once per value
        if not last or last[0][0] != cc:
            last[:] = [(cc, _with_damper(spacecraft, cc))]
        return last[0][1]

    def f(z: ComplexArray, cc: float) -> ComplexArray:
        return at(cc).zero_function(z, "none")

    # the exact derivative when every appendage is a membrane array (else differences)
    exact = all(isinstance(a, MembraneArray) for a, _ in spacecraft.appendages)

    def fdf(z: ComplexArray, cc: float) -> tuple[ComplexArray, ComplexArray]:
        return zero_function_and_derivative(at(cc), z)

    res = continue_roots(f, z0, c, scale=spacing, fdf=fdf if exact else None)
    zeta = -res.roots.real / np.abs(res.roots)
    start_k = int(np.argmax(zeta[:, 0]))
    critical = bool(zeta[start_k, 0] > 1 - 1e-6)

    def zeta1(cc: float, near: complex) -> float:
        z = newton(
            lambda w: f(w, cc),
            np.array([near]),
            max_step=0.2 * spacing,
            h=1e-6 * spacing,
            fdf=(lambda w: fdf(w, cc)) if exact else None,
        )[0]
        return float(-z.real / abs(z))

    if critical:  # the smallest damper that makes mode 1 non-oscillatory (two refinements)
        k = int(np.argmax(zeta[:, 0] > 1 - 1e-6))
        lo, hi = float(c[k - 1]), float(c[k])
        zs = res.roots[k - 1]
        for _ in range(2):
            sub = np.linspace(lo, hi, 41)
            tr = continue_roots(f, zs, sub, scale=spacing, fdf=fdf if exact else None).roots
            real = np.abs(tr[:, 0].imag) <= 1e-9 * np.abs(tr[:, 0])
            j = int(np.argmax(real))
            lo, hi, zs = float(sub[j - 1]), float(sub[j]), tr[j - 1]
        best_c, best_z = hi, 1.0
    else:
        k = start_k
        lo, hi = c[max(k - 1, 0)], c[min(k + 1, c.size - 1)]
        start = res.roots[k, 0]
        if hi > lo:
            opt = minimize_scalar(
                lambda cc: -zeta1(cc, start),
                bounds=(lo, hi),
                method="bounded",
                options={"xatol": 1e-6 * max(hi, 1e-9)},
            )
            best_c, best_z = float(opt.x), float(-opt.fun)
        else:
            best_c, best_z = float(c[k]), float(zeta[k, 0])
    return DamperStudy(
        damper_nms_rad=c,
        roots=res.roots,
        damping_ratio=zeta,
        best_damper_nms_rad=best_c,
        best_damping_ratio=best_z,
        critical=critical,
    )
