"""Damped modes of a hub with appendages: continuation from the certified undamped modes,
then the argument principle on the assembly's determinant.

With dampers the modes leave the imaginary axis and the Wittrick-Williams count no longer
applies. They are the zeros of

    F(s) = det M(s) * prod_p Delta_p(s)

(free; ``prod_p Delta_p`` alone with the hub held), ``M`` the assembly's 6x6 dynamic mass
and ``Delta_p`` each port's pole function (the determinant of its end system, zero at its
constrained modes, so that ``F`` is the determinant of the whole spacecraft's dynamic
stiffness over the hub and the members' ends). ``F``'s only poles are the members' own
clamped-clamped modes, on the imaginary axis for undamped members (the dampers sit at
their ends), at ``s^2 + c w_n^2 s + w_n^2 = 0`` for Kelvin-Voigt members, and their number
below any frequency is known exactly. The modes are
followed from the undamped ones (dampers scaled by ``t = 0 .. 1``, Newton on ``F`` at each
step) and the set is certified by the argument principle: the winding of ``F`` round a
region plus the members' poles inside it must equal the modes found there.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from flexdyn.display import Displayable
from flexdyn.exceptions import ConvergenceError, InputError
from flexdyn.numerics.contour import Rectangle, argument_count
from flexdyn.numerics.roots import newton
from flexdyn.numerics.simultaneous import newton_simultaneous
from flexdyn.structures.ports.modes import assembly_modes, runs

__all__ = ["DampedModes", "adaptive", "damped_modes", "determinant", "determinant_and_derivative"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True)
class DampedModes(Displayable):
    """Damped modes of an assembly (the upper half-plane roots ``s = -zeta w + j w_d``).

    Attributes
    ----------
    kind : {"free", "constrained"}
    roots : ndarray of complex, shape (n,)
    certified : bool
        The argument-principle count in ``region`` equals the roots found there.
    expected : int
        That count (``-1`` if the contour could not be certified).
    region : Rectangle
    """

    kind: Literal["free", "constrained"]
    roots: ComplexArray
    certified: bool
    expected: int
    region: Rectangle

    @property
    def omega_rad_s(self) -> FloatArray:
        """Undamped natural frequencies ``|s|``, rad/s."""
        return np.asarray(np.abs(self.roots))

    @property
    def frequency_hz(self) -> FloatArray:
        """Undamped natural frequencies ``|s| / (2 pi)``, Hz."""
        return np.asarray(self.omega_rad_s / (2 * np.pi))

    @property
    def damping_ratio(self) -> FloatArray:
        """Damping ratios ``-Re s / |s|`` (dimensionless)."""
        return np.asarray(-self.roots.real / np.abs(self.roots))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready modes: kind, roots (``[re, im]``, rad/s), frequencies (Hz), damping ratios, certification and the expected count."""
        return {
            "kind": self.kind,
            "roots": [[float(z.real), float(z.imag)] for z in self.roots],
            "frequency_hz": [float(f) for f in self.frequency_hz],
            "damping_ratio": [float(z) for z in self.damping_ratio],
            "certified": self.certified,
            "expected": self.expected,
        }

    def _summary(self) -> str:
        ok = "certified" if self.certified else "NOT certified"
        return (
            f"{self.roots.size} damped {self.kind} modes of {self.expected} expected ({ok}), "
            f"|s| = {', '.join(f'{abs(r):.4g}' for r in self.roots[:4])} rad/s"
        )

    def _table(self) -> dict[str, object]:
        r = np.asarray(self.roots)
        return {
            "root": r,
            "omega_rad_s": np.abs(r),
            "damping_ratio": np.where(np.abs(r) > 0, -r.real / np.maximum(np.abs(r), 1e-300), 0.0),
        }


def determinant(assembly: Any, s: Any, kind: str = "free") -> tuple[ComplexArray, Any]:
    """``F(s)`` and the count of its poles (members' clamped-clamped modes) below ``|s|``."""
    sv = np.asarray(s, dtype=complex)
    value = np.ones(sv.shape, dtype=complex)
    poles = np.zeros(sv.shape, dtype=np.int64)
    for p in assembly.placements:
        fn = getattr(p.port, "pole_function", None)
        if fn is None:
            raise InputError(f"{type(p.port).__name__} has no pole function for damped modes")
        d, c = fn(sv)
        value, poles = value * d, poles + c
    if kind == "free":
        with np.errstate(all="ignore"):
            value = value * np.linalg.det(assembly.dynamic_mass(sv))
    return value, poles


def determinant_and_derivative(
    assembly: Any, s: Any, kind: str = "free"
) -> tuple[ComplexArray, ComplexArray] | None:
    """``F(s)`` and ``dF/ds`` in one evaluation, the derivative exact (forward
    differentiation of the members, ``flexdyn.structures.ports.derivative``; each
    distinct member computed once for its pole function and its dynamic mass); None when
    a port's pole function has no closed-form derivative (the caller differences)."""
    from flexdyn.structures.ports.derivative import (
        _Memo,
        assembly_mass_and_derivative,
        det_and_derivative,
        pole_function_and_derivative,
    )

    sv = np.asarray(s, dtype=complex)
    memo = _Memo()
    value = np.ones(sv.shape, dtype=complex)
    dvalue = np.zeros(sv.shape, dtype=complex)
    for p in assembly.placements:
        if getattr(p.port, "pole_function", None) is None:
            raise InputError(f"{type(p.port).__name__} has no pole function for damped modes")
        d, dd, _ = pole_function_and_derivative(p.port, sv, memo)
        if dd is None:
            return None
        value, dvalue = value * d, dvalue * d + value * dd
    if kind == "free":
        with np.errstate(all="ignore"):
            m, dm = assembly_mass_and_derivative(assembly, sv, memo)
            det, ddet = det_and_derivative(m, dm)
            value, dvalue = value * det, dvalue * det + value * ddet
    return value, dvalue


def _exact(assembly: Any, kind: str) -> Any:
    """``z -> (F, F')`` for ``assembly`` when every port has a closed-form derivative."""
    probe = determinant_and_derivative(assembly, np.array([1j]), kind)
    if probe is None:
        return None
    return lambda z: determinant_and_derivative(assembly, z, kind)


def damped_modes(
    assembly: Any,
    n_modes: int,
    *,
    kind: Literal["free", "constrained"] = "free",
    steps: int = 6,
    derivative: Literal["exact", "difference"] = "exact",
) -> DampedModes:
    """The lowest ``n_modes`` damped modes, continued from the undamped ones and certified.

    Parameters
    ----------
    assembly : PortAssembly
        Dampers at the members' ends (membrane ports) and modal damping (modal ports).
    n_modes : int
        Modes wanted (the free assembly's rigid-body modes not counted).
    kind : {"free", "constrained"}
    steps : int
        Continuation steps in the damping scale ``t`` to start with (a step that fails is
        retried at half the length).
    derivative : {"exact", "difference"}
        ``F'`` for Newton and the argument principle: by forward differentiation of the
        members (one evaluation gives ``F`` and ``F'``), or by the fourth-order complex
        difference (four more evaluations; the reference the tests compare against). The
        certification rule is the same.

    Returns
    -------
    DampedModes
        ``certified`` when the argument principle's count in the region (up to midway
        between the ``n``-th and the next undamped frequency) equals the roots found.

    Examples
    --------
    A modal appendage with 2 % damping on a hub: its mode, stiffened by the hub's motion
    (the state space's eigenvalue ``-0.040930 + 2.022708j``):

    >>> import numpy as np
    >>> from flexdyn import ModalPort, Placement, PortAssembly, spatial_inertia
    >>> port = ModalPort(spatial_inertia(1.0, [1.0, 0, 0], np.eye(3) * 0.1),
    ...                  [[0.5, 0, 0, 0, 0, 0]], [1.0], [2.0], [0.02])
    >>> sc = PortAssembly(spatial_inertia(10.0, [0, 0, 0], np.eye(3)), (Placement(port),))
    >>> m = damped_modes(sc, 1)
    >>> m.certified, complex(np.round(m.roots[0], 6))
    (True, (-0.04093+2.022708j))
    """
    if not (isinstance(n_modes, int | np.integer) and n_modes >= 1):
        raise InputError(f"n_modes must be a whole number >= 1, got {n_modes!r}")
    if kind not in ("free", "constrained"):
        raise InputError(f"kind must be 'free' or 'constrained', got {kind!r}")
    if derivative not in ("exact", "difference"):
        raise InputError(f"derivative must be 'exact' or 'difference', got {derivative!r}")
    exact = derivative == "exact"
    if kind == "constrained":
        return _constrained(assembly, int(n_modes), int(steps), exact)
    bare = assembly.scaled_damping(0.0)
    start = assembly_modes(bare, _wanted(assembly, int(n_modes)), residues=False).omega_rad_s
    fdf = _exact(assembly, "free") if exact else None
    roots = _continue(
        lambda a, z: determinant(a, z, "free")[0],
        assembly,
        start[:n_modes],
        int(steps),
        (lambda a, z: determinant_and_derivative(a, z, "free")) if fdf is not None else None,
    )
    top = _top(start, int(n_modes))
    return _certify(
        "free",
        roots,
        top,
        float(start[0]),
        lambda z: determinant(assembly, z, "free"),
        fdf,
        _pole_depth(assembly, top),
    )


def adaptive(advance: Any, state: Any, steps: int, what: str) -> Any:
    """Carry ``state`` from ``t = 0`` to ``1`` by ``advance(state, t) -> state``, in
    ``steps`` steps to begin with; a step whose ``advance`` raises ``ConvergenceError`` is
    retried at half the length (down to 1e-4), a good one lets the next grow."""
    t_now, dt = 0.0, 1.0 / max(steps, 1)
    while t_now < 1.0:
        t_next = min(1.0, t_now + dt)
        try:
            state = advance(state, t_next)
        except ConvergenceError:
            dt /= 2
            if dt < 1e-4:
                raise ConvergenceError(
                    f"{what}: the continuation could not pass t = {t_now:.4g}"
                ) from None
            continue
        t_now, dt = t_next, min(2 * dt, 0.5)
    return state


def _continue(
    func: Any, system: Any, w0: FloatArray, steps: int, funcd: Any = None
) -> ComplexArray:
    """Roots of ``func(system scaled by t, s)`` followed from ``j w0`` (t = 0) to t = 1:
    Newton for a lone root; for a close group, Newton on each with the group's roots
    already found divided out (deflation), so that no two starts land on one root. A step
    that fails (or merges two roots) is retried at half the length. ``funcd(system, s)``,
    when given, returns the value and the exact derivative in one evaluation."""
    scale = float(w0[0])
    groups = _clusters(w0)
    seen: list[tuple[float, ComplexArray]] = [(0.0, 1j * w0.astype(complex))]

    def advance(roots: ComplexArray, t: float) -> ComplexArray:
        at = None
        if funcd is not None and len(seen) > 1:  # the last two steps' secant predicts
            (t0, r0), (t1, r1) = seen[-2], seen[-1]
            at = r1 + (r1 - r0) * ((t - t1) / (t1 - t0))
        new = _step(func, system.scaled_damping(t), roots, groups, scale, funcd, at)
        lone = np.array([g[0] for g in groups if g.size == 1], dtype=np.int64)
        # a lone root that lands on another one jumped (the floor-free gaps: _gaps(., 0))
        if new.size > 1 and lone.size and np.any(_gaps(new, 0.0)[lone] < 1e-6 * scale):
            raise ConvergenceError("two roots merged")
        seen.append((t, new))
        return new

    near = ", ".join(f"{w:.5g}" for w in w0[:4])
    what = f"damped modes (near {near} rad/s ...; too heavy a kelvin_voigt or damper?)"
    roots = adaptive(advance, 1j * w0.astype(complex), steps, what)
    roots = np.where(roots.imag < 0, roots.conj(), roots)
    return roots[np.argsort(np.abs(roots))]


def _step(
    func: Any,
    sys_t: Any,
    start: ComplexArray,
    groups: list[NDArray[np.int64]],
    scale: float,
    funcd: Any = None,
    at: Any = None,
) -> ComplexArray:
    """One continuation step: every root from its ``start`` at the new damping scale (with
    ``funcd``, the iteration begins at ``at`` when given: a predictor)."""

    def f(z: ComplexArray) -> ComplexArray:
        return np.asarray(func(sys_t, z))

    if funcd is not None:
        return _step_batched(lambda z: funcd(sys_t, z), start, groups, scale, at)
    roots = start.copy()
    gap = _gaps(start, scale)
    lone = np.array([g[0] for g in groups if g.size == 1], dtype=np.int64)
    if lone.size:
        roots[lone] = newton(
            f,
            start[lone],
            max_step=0.3 * gap[lone],
            h=1e-6 * gap[lone],
            tol=1e-12,
            max_iter=60,
        )
    for g in (g for g in groups if g.size > 1):  # Newton with the found ones deflated
        done: list[complex] = []
        spread = float(np.abs(start[g] - start[g].mean()).max()) + 1e-6 * scale
        reach = float(np.min(np.abs(np.delete(start, g) - start[g].mean()), initial=scale))
        for i in g:

            def deflated(z: ComplexArray, done: list[complex] = done) -> ComplexArray:
                out = f(z)
                for r in done:
                    out = out / (z - r)
                return np.asarray(out)

            z = newton(
                deflated,
                start[i : i + 1],
                max_step=0.3 * max(reach, spread),
                h=1e-3 * spread,
                tol=1e-12,
                max_iter=120,
            )
            roots[i] = z[0]
            done.append(complex(z[0]))
    return roots


def _step_batched(
    fdf: Any, start: ComplexArray, groups: list[NDArray[np.int64]], scale: float, at: Any = None
) -> ComplexArray:
    """:func:`_step` with ``F`` and ``F'`` from one evaluation, every root of every group in
    one simultaneous Newton (Ehrlich-Aberth: each root with its group's other iterates
    divided out, :func:`flexdyn.numerics.simultaneous.newton_simultaneous`), one evaluation
    per iteration for all; the step caps of :func:`_step`, from ``start``. ``at``: where the
    iteration begins (a predictor; default ``start``)."""
    gap = _gaps(start, scale)
    cap = np.empty(start.size)
    label = np.empty(start.size, dtype=np.int64)
    for k, g in enumerate(groups):
        label[g] = k
        if g.size == 1:
            cap[g] = 0.3 * gap[g]
        else:
            spread = float(np.abs(start[g] - start[g].mean()).max()) + 1e-6 * scale
            reach = float(np.min(np.abs(np.delete(start, g) - start[g].mean()), initial=scale))
            cap[g] = 0.3 * max(reach, spread)
    return newton_simultaneous(
        fdf, start if at is None else at, label, tol=1e-12, max_iter=120, max_step=cap
    )


def _certify(
    kind: Literal["free", "constrained"],
    roots: ComplexArray,
    top: float,
    scale: float,
    func: Any,
    fdf: Any = None,
    poles_depth: float = 0.0,
) -> DampedModes:
    depth = max(1.5 * float(np.max(-roots.real, initial=0.0)), 0.05 * scale, 1.5 * poles_depth)
    region = Rectangle(-depth, 0.05 * scale, 1e-9 * scale, top)
    try:
        poles = int(func(np.array([1j * top]))[1][0]) - int(
            func(np.array([1j * region.im_min]))[1][0]
        )
        expected = argument_count(lambda z: func(z)[0], region, fdf=fdf) + poles
    except ConvergenceError:
        expected = -1
    distinct = roots.size < 2 or bool(np.all(_gaps(roots, 0.0) > 1e-9 * scale))  # raw gaps
    found = int(np.sum(region.contains(roots)))
    ok = bool(expected == found == roots.size and np.all(distinct))
    return DampedModes(kind, roots, ok, expected, region)


def _constrained(assembly: Any, n_modes: int, steps: int, exact: bool = False) -> DampedModes:
    """Each port (each member of it) on its own: its modes are the zeros of its own end
    system, continued and certified one member at a time, then merged."""
    from flexdyn.structures.ports.beam_membrane import _Assembled
    from flexdyn.structures.ports.derivative import pole_function_and_derivative

    bare = assembly.scaled_damping(0.0)
    start = assembly_modes(
        bare, _wanted(assembly, n_modes), kind="constrained", residues=False
    ).omega_rad_s
    top = _top(start, n_modes)
    scale = float(start[0])
    roots: list[ComplexArray] = []
    ok, expected = True, 0
    for p in assembly.placements:
        port = p.port
        if isinstance(port, _Assembled):
            for fp, _ in port._parts()[0]:
                w0 = _below(fp.scaled_damping(0.0).constrained_count, top)
                if not w0.size:
                    continue
                funcd = fdf = None
                if exact and pole_function_and_derivative(fp, np.array([1j]))[1] is not None:
                    funcd = _member_pole
                    fdf = partial(_member_pole, fp)
                r = _continue(lambda a, z: a.pole_function(z)[0], fp, w0, steps, funcd)
                part = _certify(
                    "constrained", r, top, scale, fp.pole_function, fdf, fp.pole_depth(top)
                )
                ok, expected = ok and part.certified, expected + part.expected
                roots.append(part.roots)
        elif hasattr(port, "pole_function") and hasattr(port, "damping_ratio"):  # modal
            w, z = port.omega_rad_s, port.damping_ratio
            keep = w * np.sqrt(np.maximum(1 - z**2, 0)) < top
            roots.append((-z * w + 1j * w * np.sqrt(np.maximum(1 - z**2, 0)))[keep])
            expected += int(keep.sum())
        elif not hasattr(port, "matrix"):  # a twist port: its appendage's own certified modes
            ms = port._single().modes("constrained", omega_max_rad_s=top)
            ok, expected = ok and ms.certified, expected + ms.roots.size
            roots.append(np.asarray(ms.roots))
    allr = np.concatenate(roots) if roots else np.zeros(0, dtype=complex)
    allr = allr[np.argsort(np.abs(allr))][:n_modes]
    depth = max(1.5 * float(np.max(-allr.real, initial=0.0)), 0.05 * scale)
    region = Rectangle(-depth, 0.05 * scale, 1e-9 * scale, top)
    return DampedModes("constrained", allr, bool(ok and allr.size == n_modes), expected, region)


def _member_pole(member: Any, z: ComplexArray) -> tuple[ComplexArray, ComplexArray]:
    """A field port's pole function and its exact derivative."""
    from flexdyn.structures.ports.derivative import pole_function_and_derivative

    v, dv, _ = pole_function_and_derivative(member, z)
    if dv is None:  # pragma: no cover - checked by the caller
        raise InputError("no closed-form derivative of this member's pole function")
    return v, dv


def _pole_depth(assembly: Any, top: float) -> float:
    """How deep the members' own damped poles below ``top`` reach (Kelvin-Voigt members:
    their poles leave the axis; the region must hold them), rad/s."""
    from flexdyn.structures.ports.beam_membrane import _Assembled

    depth = 0.0
    for p in assembly.placements:
        if isinstance(p.port, _Assembled):
            for fp, _ in p.port._parts()[0]:
                depth = max(depth, fp.pole_depth(top))
    return depth


def _wanted(assembly: Any, n_modes: int) -> int:
    """``n_modes + 1`` undamped modes (the next one bounds the region), or all there are."""
    from flexdyn.structures.ports.modes import finite_mode_count

    finite = finite_mode_count(assembly)
    return n_modes + 1 if finite is None else min(n_modes + 1, finite)


def _top(start: FloatArray, n_modes: int) -> float:
    """Midway between the ``n``-th undamped frequency and the next (twice it if none)."""
    if start.size > n_modes:
        return float(0.5 * (start[n_modes - 1] + start[n_modes]))
    return float(2.0 * start[n_modes - 1])


def _below(count: Any, top: float) -> FloatArray:
    """The undamped frequencies below ``top`` of a counting function."""
    from flexdyn.structures.ports.modes import certified_frequencies

    n = int(count(np.array([top]))[0])
    return certified_frequencies(count, 0, n, top) if n else np.zeros(0)


def _clusters(w: FloatArray) -> list[NDArray[np.int64]]:
    """Runs of frequencies within 2 % of each other: followed together (a close pair's two
    Newton starts could fall on one root)."""
    return runs(w, 2e-2)


def _gaps(z: ComplexArray, scale: float) -> FloatArray:
    if z.size < 2:
        return np.full(z.size, 0.5 * scale)
    d = np.where(np.eye(z.size, dtype=bool), np.inf, np.abs(z[:, None] - z[None, :]))
    return np.maximum(np.min(d, axis=1), 1e-6 * scale)
