"""Certified modes of a hub with appendages: the Wittrick-Williams count on the 6x6 assembly.

For an undamped assembly (:class:`~flexdyn.structures.ports.assembly.PortAssembly`) the number of
natural frequencies below ``omega`` is

    J(omega) = sum_p J_p(omega) + N(-omega^2 M(j omega)),

``J_p`` the count of port ``p``'s own modes with the hub held (its constrained modes: a
member's clamped-clamped count plus the sign count of its end nodes, or a modal port's
frequencies) and ``N`` the number of negative eigenvalues of the assembled 6x6 dynamic
stiffness, i.e. the positive eigenvalues of the real symmetric dynamic mass ``M(j omega)``.
``J`` is exact and integer-valued, so bisection on it finds *every* frequency, none
missed and none doubled, to round-off: that is the certificate. The six rigid-body
modes are the count at ``0+``.

Residues come from a contour integral of the exact functions on a small circle about each
frequency (no derivative, no modal expansion): the free modes' 6x6 residues of the hub
accelerance ``M(s)^-1`` (modal gains per axis, and the hub's mode shape), and the
constrained modes' effective masses (residues of each port's ``M_p(s)``), whose sum with
the hub and the directly attached masses is the spacecraft's mass and inertia.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.structures.ports.certify import clear_multiplicity, contour_centres, split_group

__all__ = [
    "AssemblyModes",
    "assembly_count",
    "assembly_modes",
    "certified_frequencies",
    "constrained_count",
    "finite_mode_count",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.int64]

_EPS = np.finfo(float).eps
_CIRCLE = 16


def _port_count(port: Any, omega: FloatArray) -> IntArray:
    fn = getattr(port, "constrained_count", None)
    if fn is None:
        raise InputError(
            f"{type(port).__name__} has no certified count of its constrained modes: "
            "use a MembranePort, BeamPort, ModalPort, RigidPort or TwistPort"
        )
    return np.asarray(fn(omega), dtype=np.int64)


def constrained_count(assembly: Any, omega_rad_s: ArrayLike) -> IntArray:
    """Modes of the assembly with the hub held, below each ``omega``."""
    w = np.asarray(omega_rad_s, dtype=float)
    total = np.zeros(w.shape, dtype=np.int64)
    for p in assembly.placements:
        total = total + _port_count(p.port, w)
    return total


def _mass_and_count(assembly: Any, w: FloatArray) -> tuple[FloatArray, IntArray]:
    """The assembly's ``M(j omega)`` (real) and constrained count, each port evaluated once
    (a port placed twice, as the north and south arrays, is computed once)."""
    total = np.broadcast_to(assembly.hub, (*w.shape, 6, 6)).astype(float)
    count = np.zeros(w.shape, dtype=np.int64)
    done: list[tuple[Any, Any, Any]] = []
    for p in assembly.placements:
        port, phi = p.port, p.map
        seen = [(m, c) for q, m, c in done if q is port]
        if seen:
            m, c = seen[0]
        else:
            both = getattr(port, "mass_and_count", None)
            if both is not None:
                m, c = both(w)
            else:
                m, c = port.dynamic_mass(1j * w), _port_count(port, w)
            done.append((port, m, c))
        total = total + np.einsum("ia,...ij,jb->...ab", phi, np.real(m), phi)
        count = count + c
    return total, count


def _free_state(assembly: Any, w: FloatArray) -> tuple[IntArray, IntArray, FloatArray]:
    """The free count, the constrained count and the ascending eigenvalues of ``M(j w)``."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        m, con = _mass_and_count(assembly, w)
        bad = ~np.isfinite(m).all(axis=(-1, -2))
        if np.any(bad):  # exactly on a port's pole: step off it (the count is flat there)
            w = np.where(bad, w * (1 + 2.0**-40), w)
            m, con = _mass_and_count(assembly, w)
    m = 0.5 * (m + np.swapaxes(m, -1, -2))
    lam = np.asarray(np.linalg.eigvalsh(m), dtype=float)
    return np.asarray(con + (lam > 0).sum(axis=-1), dtype=np.int64), con, lam


def assembly_count(assembly: Any, omega_rad_s: ArrayLike) -> IntArray:
    """Natural frequencies of the free assembly below each ``omega`` (rigid modes included)."""
    return _free_state(assembly, np.asarray(omega_rad_s, dtype=float))[0]


def finite_mode_count(assembly: Any) -> int | None:
    """How many elastic modes an assembly of modal and rigid ports has (``None``: infinitely
    many, some port is a continuum)."""
    from flexdyn.structures.ports.assembly import ModalPort, RigidPort

    total = 0
    for p in assembly.placements:
        if isinstance(p.port, RigidPort):
            continue
        if not isinstance(p.port, ModalPort):
            return None
        total += int(p.port.omega_rad_s.size)
    return total


def _upper_bound(count: Callable[[FloatArray], IntArray], n_last: int, hint: float) -> float:
    """A frequency with at least ``n_last`` eigenvalues below it: ``hint``, doubled (eight
    doublings counted in one call)."""
    hi = float(hint)
    for _ in range(25):
        tries = hi * 2.0 ** np.arange(8)
        enough = np.flatnonzero(np.asarray(count(tries)) >= n_last)
        if enough.size:
            return float(tries[enough[0]])
        hi = float(tries[-1] * 2.0)
    raise InputError(f"fewer than {n_last} modes below {hi:.3g} rad/s")


def certified_frequencies(
    count: Callable[[FloatArray], IntArray],
    n_first: int,
    n_last: int,
    omega_hint: float,
) -> FloatArray:
    """The ``n_first``-th to ``n_last - 1``-th eigenvalues (0-based) of a counting function.

    ``count(omega)`` is the number of eigenvalues below ``omega`` (vectorised). Each is
    bracketed by bisection on the count to ``4 eps`` relative; ``omega_hint`` sets the
    first upper bound tried (doubled until it holds enough).
    """
    k = np.arange(n_first, n_last)
    if k.size == 0:
        return np.zeros(0)
    hi = _upper_bound(count, n_last, omega_hint)
    lo = np.zeros(k.size)
    up = np.full(k.size, hi)
    for _ in range(1100):
        open_ = up - lo > 4 * _EPS * up
        if not np.any(open_):
            break
        mid = 0.5 * (lo + up)
        c = np.asarray(count(mid[open_]))
        above = c > k[open_]
        idx = np.flatnonzero(open_)
        up[idx[above]] = mid[open_][above]
        lo[idx[~above]] = mid[open_][~above]
    return 0.5 * (lo + up)


def _free_frequencies(
    assembly: Any, n_first: int, n_last: int, hint: float
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Free modes ``n_first .. n_last - 1`` and whether each was certified.

    Bisection on the count until each bracket holds one mode and no pole, then the
    Illinois method on the eigenvalue of ``M`` that crosses zero in it (the ``p``-th from
    the top, ``p`` the positive ones at the bracket's low end: continuous, and zero only at
    the mode), with a bisection step whenever a step fails to halve the bracket. Every
    search stops on the bracket's width (or an exact zero), never on the step, and a mode
    is certified only when the count at its bracket's ends jumps past it.
    """
    k = np.arange(n_first, n_last)
    if k.size == 0:
        return np.zeros(0), np.zeros(0, dtype=bool)
    hi = _upper_bound(partial(assembly_count, assembly), n_last, hint)
    # one batch on a grid of ~4 points per mode brackets most modes at once
    grid = np.linspace(0.0, hi, 4 * n_last + 2)[1:]
    n_g, c_g, _ = _free_state(assembly, grid)
    n_g, c_g = np.maximum.accumulate(n_g), np.maximum.accumulate(c_g)  # counts never fall
    first_above = np.searchsorted(n_g, k, side="right")  # the first grid point with n > k
    lo = np.where(first_above > 0, grid[np.maximum(first_above - 1, 0)], 0.0)
    up = grid[first_above]
    below = np.maximum(first_above - 1, 0)
    has_lo = first_above > 0
    n_lo = np.where(has_lo, n_g[below], 0)
    c_lo = np.where(has_lo, c_g[below], 0)
    n_up, c_up = n_g[first_above], c_g[first_above]
    tol = 4 * _EPS
    for _ in range(1100):
        ready = (n_lo == k) & (n_up == k + 1) & (c_lo == c_up) & (lo > 0)
        open_ = (up - lo > tol * up) & ~ready
        if not np.any(open_):
            break
        idx = np.flatnonzero(open_)
        mid = 0.5 * (lo[idx] + up[idx])
        n_mid, c_mid, _ = _free_state(assembly, mid)
        above = n_mid > k[idx]
        a, b = idx[above], idx[~above]
        up[a], n_up[a], c_up[a] = mid[above], n_mid[above], c_mid[above]
        lo[b], n_lo[b], c_lo[b] = mid[~above], n_mid[~above], c_mid[~above]
    ready = (n_lo == k) & (n_up == k + 1) & (c_lo == c_up) & (lo > 0)
    # the crossing eigenvalue: index 5 - p in ascending order, p = n_lo - c_lo positive ones
    col = np.clip(5 - (n_lo - c_lo), 0, 5)
    idx = np.flatnonzero(ready & (up - lo > tol * up))
    g_lo = np.full(k.size, -1.0)
    g_up = np.full(k.size, 1.0)
    if idx.size:
        _, _, lam_lo = _free_state(assembly, lo[idx])
        _, _, lam_up = _free_state(assembly, up[idx])
        g_lo[idx] = np.minimum(lam_lo[np.arange(idx.size), col[idx]], 0.0)
        g_up[idx] = lam_up[np.arange(idx.size), col[idx]]
    side = np.zeros(k.size, np.int64)
    width = up - lo
    exact = np.zeros(k.size, dtype=bool)
    for it in range(400):
        idx = idx[(up[idx] - lo[idx] > tol * up[idx]) & ~exact[idx]]
        if not idx.size:
            break
        halve = (up[idx] - lo[idx]) > 0.5 * width[idx]  # the last two steps did not halve it
        width[idx] = np.where(it % 2 == 0, up[idx] - lo[idx], width[idx])
        xn = (lo[idx] * g_up[idx] - up[idx] * g_lo[idx]) / (g_up[idx] - g_lo[idx])
        xn = np.where(halve & (it % 2 == 1) | ~np.isfinite(xn), 0.5 * (lo[idx] + up[idx]), xn)
        xn = np.clip(xn, lo[idx], up[idx])
        n_n, c_n, lam = _free_state(assembly, xn)
        gn = lam[np.arange(idx.size), col[idx]]
        # the count decides the side (the eigenvalue only interpolates)
        left = (n_n == k[idx]) & (c_n == c_lo[idx])
        right = (n_n == k[idx] + 1) & (c_n == c_up[idx])
        hit = (gn == 0) & ~left & ~right
        exact[idx[hit]] = True
        lo[idx[hit]] = up[idx[hit]] = xn[hit]
        gn = np.where(left, np.minimum(gn, -np.finfo(float).tiny), np.maximum(gn, 0.0))
        a, b = idx[left], idx[right]
        lo[a], g_lo[a] = xn[left], gn[left]
        up[b], g_up[b] = xn[right], gn[right]
        g_up[a[side[a] == 1]] *= 0.5  # Illinois: the end kept twice is halved
        g_lo[b[side[b] == -1]] *= 0.5
        side[a], side[b] = 1, -1
        lost = ~(left | right | hit)  # a count neither side of the mode: not certifiable here
        exact[idx[lost]] = False
        idx = idx[~lost]
    ok = (n_lo <= k) & (n_up > k) & ((up - lo <= tol * up) | exact)
    return 0.5 * (lo + up), ok


def _circle_residue(
    func: Callable[[ComplexArray], ComplexArray], centre: FloatArray, radius: FloatArray
) -> ComplexArray:
    """``(1 / 2 pi j) oint func ds`` on circles about ``j centre`` (trapezoid: spectral)."""
    theta = 2 * np.pi * (np.arange(_CIRCLE) + 0.5) / _CIRCLE
    ring = radius[:, None] * np.exp(1j * theta)[None, :]
    vals = func(1j * centre[:, None] + ring)  # (k, N, 6, 6)
    return np.asarray((vals * ring[..., None, None]).mean(axis=1))


def runs(omega: FloatArray, rel: float) -> list[NDArray[np.int64]]:
    """Indices of the runs of ascending frequencies each within ``rel`` of the one before."""
    out: list[list[int]] = []
    for i, w in enumerate(omega):
        if out and abs(w - omega[out[-1][-1]]) <= rel * w:
            out[-1].append(i)
        else:
            out.append([i])
    return [np.asarray(g, dtype=np.int64) for g in out]


def _groups(omega: FloatArray) -> tuple[list[NDArray[np.int64]], FloatArray, FloatArray]:
    """Coincident frequencies (within 1e-9 relative) grouped; each group's centre and the
    radius of its circle: a tenth of the distance to the nearest other group (or zero), so
    that 16 trapezoid points give the residue to ``0.1^16``."""
    out = runs(omega, 1e-9)
    centre = np.array([omega[g].mean() for g in out]) if out else np.zeros(0)
    radius = np.empty(centre.size)
    for i, c in enumerate(centre):
        others = np.abs(np.delete(centre, i) - c)
        radius[i] = 0.1 * min(others.min() if others.size else np.inf, c)
    return out, centre, radius


@dataclass(frozen=True, eq=False)
class AssemblyModes(Displayable):
    """Certified modes of an assembly.

    Parameters
    ----------
    total_mass : ndarray, shape (6, 6)
        The whole spacecraft's rigid spatial inertia at the hub's reference (kg, kg m, kg m^2).
    hub_mass : ndarray, shape (6, 6)
        The hub's own spatial inertia at the same point (kg, kg m, kg m^2).

    Attributes
    ----------
    kind : {"free", "constrained"}
        Free: the spacecraft's own modes (the zeros of ``det M(s)``, the report's U-modes);
        constrained: the hub held (the poles of ``M(s)``, C-modes).
    omega_rad_s : ndarray, shape (n,)
        Natural frequencies, ascending (rigid-body modes excluded), rad/s.
    count_check : ndarray of int, shape (n,)
        The WW count just above each frequency minus the count just below: the multiplicity.
    residues : ndarray, shape (n, 6, 6)
        Free: ``R = lim (s^2 + omega^2) M(s)^-1`` (1/(kg s^2) ...; :attr:`gains` is
        ``-R / omega^2``); per coincident group the group's sum is on its first member,
        zeros on the others.
        Constrained: the effective masses ``lim (s^2 + omega^2) M(s) / omega^2`` in hub axes
        at the hub's reference (kg, kg m, kg m^2); coincident modes of different ports
        (identical arrays) each carry their own port's share.
    port : ndarray of int, shape (n,)
        Constrained modes: which placement each belongs to (-1 for free modes).
    converged : ndarray of bool, shape (n,), or None
        Each search ended on its bracket's width (or an exact zero); None: all did.
    group : ndarray of int, shape (n,), or None
        Coincident modes (within 1e-9) share a group number; None: none coincide.
    """

    kind: Literal["free", "constrained"]
    omega_rad_s: FloatArray
    count_check: IntArray
    residues: FloatArray
    port: IntArray
    total_mass: FloatArray
    hub_mass: FloatArray
    converged: NDArray[np.bool_] | None = None
    group: IntArray | None = None

    @property
    def frequency_hz(self) -> FloatArray:
        """Natural frequencies, Hz."""
        return np.asarray(self.omega_rad_s / (2 * np.pi))

    @property
    def certified(self) -> NDArray[np.bool_]:
        """Each frequency's search ended on its bracket's width and the exact count jumps
        across it (read clear of the mode and of any pole that coincides with it)."""
        ok = np.asarray(self.count_check >= 1)
        return ok if self.converged is None else ok & np.asarray(self.converged, dtype=bool)

    @property
    def degenerate(self) -> NDArray[np.bool_]:
        """Modes of a coincident group (a double pair, identical arrays): their residues are
        split by a basis aligned with the axes (one of many: any rotation of the pair's
        shapes within the group is as right)."""
        if self.group is None:
            return np.zeros(self.omega_rad_s.size, dtype=bool)
        g = np.asarray(self.group)
        return np.asarray(np.bincount(g, minlength=g.max(initial=-1) + 1)[g] > 1)

    def require_certified(self, what: str = "") -> AssemblyModes:
        """Itself, or an :class:`~flexdyn.exceptions.InputError` naming the first mode
        that is not certified (and the way to take it anyway).

        Parameters
        ----------
        what : str
            What needs the certified modes, named in the error (e.g. ``"the fit"``).
        """
        bad = np.flatnonzero(~self.certified)
        if bad.size:
            k = int(bad[0])
            raise InputError(
                f"{self.kind} mode {k + 1} ({self.omega_rad_s[k] / (2 * np.pi):.6g} Hz){what} "
                f"could not be certified (count jump {int(self.count_check[k])}, search "
                f"{'converged' if self.converged is None or self.converged[k] else 'stalled'})"
                f"{'' if bad.size == 1 else f' nor {bad.size - 1} more'}; ask fewer modes, "
                "or for uncertified results explicitly (--uncertified)"
            )
        return self

    def head(self, n: int) -> AssemblyModes:
        """The first ``n`` modes (a group cut by ``n`` keeps its split shares).

        Parameters
        ----------
        n : int
            Number of modes kept, from the lowest.
        """
        cut = slice(0, int(n))
        return AssemblyModes(
            self.kind,
            self.omega_rad_s[cut],
            self.count_check[cut],
            self.residues[cut],
            self.port[cut],
            self.total_mass,
            self.hub_mass,
            None if self.converged is None else self.converged[cut],
            None if self.group is None else self.group[cut],
        )

    @property
    def gains(self) -> FloatArray:
        """Free modes: ``phi phi^T = -R / omega^2``, the hub's mass-normalised mode shape
        (outer product; 1/kg, 1/(kg m), 1/(kg m^2)): ``M^-1 = ... + sum phi phi^T s^2 /
        (s^2 + omega^2)``."""
        if self.kind != "free":
            raise InputError("constrained modes have effective masses (residues), not gains")
        return np.asarray(-self.residues / self.omega_rad_s[:, None, None] ** 2)

    @property
    def modal_gains(self) -> FloatArray:
        """Free modes: the gains per axis (the diagonal of :attr:`gains`), ``(n, 6)``."""
        return np.asarray(np.diagonal(self.gains, axis1=1, axis2=2))

    @property
    def hub_shapes(self) -> FloatArray:
        """Free modes: the hub's six motions per unit modal mass (``gains = phi phi^T``)."""
        out = np.zeros((self.omega_rad_s.size, 6))
        for i, g in enumerate(self.gains):
            lam, vec = np.linalg.eigh(0.5 * (g + g.T))
            v = vec[:, -1] * np.sqrt(max(lam[-1], 0.0))
            out[i] = v * (1.0 if v[np.argmax(np.abs(v))] >= 0 else -1.0)
        return out

    @property
    def effective_mass(self) -> FloatArray:
        """Constrained modes: the effective mass per mode and axis (diagonal of the residues)."""
        if self.kind != "constrained":
            raise InputError("free modes have modal gains (modal_gains), not effective masses")
        return np.asarray(np.diagonal(self.residues, axis1=1, axis2=2))

    @property
    def effective_mass_residual(self) -> FloatArray:
        """Constrained modes: the 6 axes' total minus the hub and every kept mode.

        What is left is the directly attached mass (moving with the hub at any frequency)
        plus the modes not kept; with all modes it tends to the direct mass alone.
        """
        return np.asarray(np.diagonal(self.total_mass - self.hub_mass - self.residues.sum(axis=0)))

    def _summary(self) -> str:
        w = ", ".join(f"{v:.4g}" for v in self.omega_rad_s[:4])
        more = ", ..." if self.omega_rad_s.size > 4 else ""
        return f"{self.omega_rad_s.size} {self.kind} modes, omega = {w}{more} rad/s"

    def _table(self) -> dict[str, Any]:
        return {
            "mode": np.arange(1, self.omega_rad_s.size + 1),
            "omega_rad_s": self.omega_rad_s,
            "freq_hz": self.omega_rad_s / (2 * np.pi),
        }

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: the kind and the frequencies."""
        return {"kind": self.kind, "omega_rad_s": self.omega_rad_s.tolist()}


def _hub_scale(assembly: Any) -> float:
    scales = [float(getattr(p.port, "time_scale_s", 0.0) or 0.0) for p in assembly.placements]
    scales = [s for s in scales if s > 0]
    return min(scales) if scales else 1.0


def assembly_modes(
    assembly: Any,
    n_modes: int,
    *,
    kind: Literal["free", "constrained"] = "free",
    residues: bool = True,
) -> AssemblyModes:
    """The lowest ``n_modes`` certified natural frequencies of an undamped assembly.

    Parameters
    ----------
    assembly : PortAssembly
        Every port must be undamped and give its constrained count (membrane, beam, modal,
        rigid or twist ports; a twist port's is certified by the argument principle).
    n_modes : int
        Elastic modes wanted (the six rigid-body modes of the free assembly are not counted).
    kind : {"free", "constrained"}
        The free spacecraft, or the hub held.
    residues : bool
        Also the gains (free) or effective masses (constrained); ``False``: frequencies only.

    Returns
    -------
    AssemblyModes
    """
    if not (isinstance(n_modes, int | np.integer) and n_modes >= 0):
        raise InputError(f"n_modes must be a whole number >= 0, got {n_modes!r}")
    for p in assembly.placements:
        if not getattr(p.port, "undamped", True):
            raise InputError(
                f"placement {p.name or type(p.port).__name__}: damped ports have complex "
                "modes; the Wittrick-Williams count needs an undamped assembly (damped: "
                "flexdyn.damped_modes)"
            )
    finite = finite_mode_count(assembly)
    if finite is not None and n_modes > finite:
        raise InputError(
            f"the assembly has {finite} elastic modes (modal ports only); asked {n_modes}"
        )
    hint = np.pi / _hub_scale(assembly)
    total = assembly.rigid_mass
    # one mode more than asked: the last one's circle must stay clear of the next (defect 3)
    # (and the last asked mode's whole coincident group): more modes until one is apart
    if kind not in ("free", "constrained"):
        raise InputError(f"kind must be 'free' or 'constrained', got {kind!r}")
    count: Callable[[FloatArray], IntArray] = partial(
        assembly_count if kind == "free" else constrained_count, assembly
    )
    base = int(assembly_count(assembly, np.array([1e-9 * hint]))[0]) if kind == "free" else 0
    extra, tried = 1, -1
    while True:
        extra = extra if finite is None else min(extra, finite - n_modes)
        if extra == tried:  # no more modes to be had (a finite assembly's top group)
            break
        tried = extra
        if kind == "free":
            omega, conv = _free_frequencies(assembly, base, base + n_modes + extra, hint)
        else:
            omega = certified_frequencies(count, 0, n_modes + extra, hint)
            conv = np.ones(omega.size, dtype=bool)
        last = omega[n_modes - 1] if n_modes else 0.0
        if extra == 0 or n_modes == 0 or abs(omega[-1] - last) > 1e-9 * omega[-1]:
            break
        extra *= 4
    groups, centre, rad = _groups(omega)
    if kind == "constrained":  # the bisection on a flickering count: the circle's centre
        centre, _ = contour_centres(assembly.dynamic_mass, centre, rad)
        groups, centre, rad = _regroup(groups, centre, omega)
    n_g = np.array([g.size for g in groups], dtype=np.int64)
    mult = clear_multiplicity(count, centre, rad)
    check = np.repeat(np.where(mult == n_g, mult, np.minimum(mult, 0)), n_g)
    omega = np.repeat(centre, n_g)
    group = np.repeat(np.arange(len(groups)), n_g)
    resid = np.zeros((omega.size, 6, 6))
    owner = np.full(omega.size, -1, dtype=np.int64)
    if kind == "free" and residues and omega.size:

        def acc(s: ComplexArray) -> ComplexArray:
            return np.asarray(np.linalg.inv(assembly.dynamic_mass(s)))

        res = (_circle_residue(acc, centre, rad) * (2j * centre)[:, None, None]).real
        for g, r in zip(groups, res, strict=True):  # a group's sum split along the axes
            resid[g] = split_group(r, g.size)
    filled = np.zeros(len(groups), dtype=np.int64)  # members of each group given out so far
    for ip, p in enumerate(assembly.placements if residues and kind == "constrained" else ()):
        own = clear_multiplicity(partial(_port_count, p.port), centre, rad)
        mine = np.flatnonzero(own > 0)
        if not mine.size:
            continue
        res = _circle_residue(p.dynamic_mass, centre[mine], rad[mine])
        meff = (2j * res / centre[mine][:, None, None]).real
        for gi, m_eff, m_own in zip(mine, meff, own[mine], strict=True):
            members = groups[gi][filled[gi] : filled[gi] + int(m_own)]
            if members.size:  # this port's share of a coincident group: on its own members
                owner[members] = ip
                resid[members] = split_group(m_eff, members.size)
            filled[gi] += int(m_own)
    keep = slice(0, n_modes)
    return AssemblyModes(
        kind,
        omega[keep],
        check[keep],
        resid[keep],
        owner[keep],
        total,
        assembly.hub,
        conv[keep],
        group[keep],
    )


def _regroup(
    groups: list[NDArray[np.int64]], centre: FloatArray, omega: FloatArray
) -> tuple[list[NDArray[np.int64]], FloatArray, FloatArray]:
    """The circles' radii again about the refined centres (the groups are unchanged)."""
    radius = np.empty(centre.size)
    for i, c in enumerate(centre):
        others = np.abs(np.delete(centre, i) - c)
        radius[i] = 0.1 * min(others.min() if others.size else np.inf, c)
    return groups, centre, radius
