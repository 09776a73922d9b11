"""Exact ``d/ds`` of the members' end matrices, the ports' dynamic mass and pole functions,
and the assembly's dynamic mass: forward differentiation of the same arithmetic.

Every member's field matrix depends on ``s`` through ``sigma = s^2`` alone
(``A(s) = A0 + s^2 A2``, see :mod:`flexdyn.structures.ports.member`), and only in its
top-left block, so ``dA/dsigma = A2`` is constant. The short segment's Taylor series, its
condensation to end matrices and the ``log2(L/h)`` doublings are differentiated step by
step (the product rule on each product, ``d(P^-1) = -P^-1 dP P^-1`` on each pivot), in the
same real arithmetic on the axes; ``d/ds = 2 s d/dsigma`` at the end. One pass gives the
value and the derivative for about three times the value's work, where the fourth-order
difference costs four more values (and is good to about 1e-10 relative, against round-off
here). The field ports' end systems, their solutions and the placements' congruences are
then differentiated the same way, and ``d det Z = det Z tr(Z^-1 dZ)``.

Identical members (the two arrays of a symmetric spacecraft) are evaluated once per call.
A port or member this module does not know (a member whose field is not of the form
above) falls back to the port's own ``dynamic_mass_derivative`` (a difference): never a
wrong derivative, at worst the old cost.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.structures.ports.beam_membrane import FieldPort, _Assembled
from flexdyn.structures.ports.member import (
    _TAYLOR_TERMS,
    SEGMENT_WAVENUMBER,
    Field,
    _inverse,
    _negatives,
)

__all__ = [
    "assembly_mass_and_derivative",
    "det_and_derivative",
    "member_matrices_and_derivative",
    "pole_function_and_derivative",
    "port_mass_and_derivative",
]

ComplexArray = NDArray[np.complex128]
Array = NDArray[Any]
IntArray = NDArray[np.int64]

# the forms this module differentiates; anything else takes the port's own derivative: a
# Kelvin-Voigt member (its field depends on s through s^2 / (1 + c s)), a joined member
# (blocks evaluated apart), a tip body off the tip, or fields this module does not know
_FIELD = {"a0", "a2", "e0", "e1", "length_m", "kind", "kelvin_voigt_s", "blocks"}
_PORT = {"member", "base", "tip", "coupling", "body"}
_END = {"mass", "spring", "damper"}


def _known(fp: Any) -> bool:
    return (
        isinstance(fp, FieldPort)
        and {f.name for f in dataclasses.fields(FieldPort)} == _PORT
        and {f.name for f in dataclasses.fields(Field)} == _FIELD
        and {f.name for f in dataclasses.fields(type(fp.base))} == _END
        and fp.body is None
        and fp.member.kelvin_voigt_s == 0.0
        and not fp.member.blocks
    )


def _segment(fld: Field, s2: Array, h: float | Array) -> tuple[Array, ...]:
    """:func:`member._segment` and its derivatives in ``sigma = s^2``: ``D, Q1, Q2`` then
    ``dD, dQ1, dQ2``."""
    n, m = fld.n, fld.m
    size = 2 * n + 2 * m
    kind = s2.dtype
    a = np.zeros((s2.size, size, size), dtype=kind)
    a[:, : 2 * n, : 2 * n] = fld.a0 + s2[:, None, None] * fld.a2
    a2d = fld.a2[:, :n]
    a[:, : 2 * n, 2 * n : 2 * n + m] = a2d @ fld.e0
    a[:, : 2 * n, 2 * n + m :] = a2d @ fld.e1
    a[:, 2 * n + m :, 2 * n : 2 * n + m] = np.eye(m)
    hv = np.reshape(h, (-1, 1, 1))  # one length, or one per point
    a *= hv
    da = np.zeros((hv.shape[0], size, size))
    da[:, : 2 * n, : 2 * n] = hv * fld.a2
    if hv.shape[0] == 1:
        da = da[0]
    eye = np.eye(size)
    t = np.broadcast_to(eye, a.shape).astype(kind)
    dt = np.zeros(a.shape, dtype=kind)
    for k in range(_TAYLOR_TERMS, 0, -1):  # t = I + A t / k  and  dt = (dA t + A dt) / k
        dt = (da @ t + a @ dt) * (1.0 / k)
        t = eye + (a @ t) * (1.0 / k)
    dn, fn = slice(0, n), slice(n, 2 * n)
    tdd, tdf, tfd, tff = t[:, dn, dn], t[:, dn, fn], t[:, fn, dn], t[:, fn, fn]
    tdp, tfp = t[:, dn, 2 * n :], t[:, fn, 2 * n :]
    xdd, xdf, xfd, xff = dt[:, dn, dn], dt[:, dn, fn], dt[:, fn, dn], dt[:, fn, fn]
    xdp, xfp = dt[:, dn, 2 * n :], dt[:, fn, 2 * n :]
    inv = _inverse(tdf)
    xinv = -inv @ xdf @ inv
    d11 = inv @ tdd
    x11 = xinv @ tdd + inv @ xdd
    d = np.empty((s2.size, 2 * n, 2 * n), dtype=t.dtype)
    x = np.empty_like(d)
    d[:, :n, :n], x[:, :n, :n] = d11, x11
    d[:, :n, n:], x[:, :n, n:] = -inv, -xinv
    d[:, n:, :n] = tfd - tff @ d11
    x[:, n:, :n] = xfd - xff @ d11 - tff @ x11
    d[:, n:, n:] = tff @ inv
    x[:, n:, n:] = xff @ inv + tff @ xinv
    d = 0.5 * (d + np.swapaxes(d, -1, -2))
    x = 0.5 * (x + np.swapaxes(x, -1, -2))
    q1 = inv @ tdp
    x1 = xinv @ tdp + inv @ xdp
    q = np.concatenate([q1, tfp - tff @ q1], axis=1)
    xq = np.concatenate([x1, xfp - xff @ q1 - tff @ x1], axis=1)
    return d, q[:, :, :m], q[:, :, m:], x, xq[:, :, :m], xq[:, :, m:]


def _join(
    d: Array, ql: Array, qr: Array, x: Array, xl: Array, xr: Array, n: int
) -> tuple[Array, ...]:
    """:func:`member._join` and its derivatives (``x*`` the derivatives of ``d, ql, qr``)."""
    daa, dab, dba, dbb = d[:, :n, :n], d[:, :n, n:], d[:, n:, :n], d[:, n:, n:]
    xaa, xab, xba, xbb = x[:, :n, :n], x[:, :n, n:], x[:, n:, :n], x[:, n:, n:]
    piv = dbb + daa
    pinv = _inverse(piv)
    xp = -pinv @ (xbb + xaa) @ pinv
    ab, ba = dab @ pinv, dba @ pinv  # and their derivatives
    xab_ = xab @ pinv + dab @ xp
    xba_ = xba @ pinv + dba @ xp
    out = np.empty_like(d)
    xo = np.empty_like(x)
    out[:, :n, :n], xo[:, :n, :n] = daa - ab @ dba, xaa - xab_ @ dba - ab @ xba
    out[:, :n, n:], xo[:, :n, n:] = -ab @ dab, -xab_ @ dab - ab @ xab
    out[:, n:, :n], xo[:, n:, :n] = -ba @ dba, -xba_ @ dba - ba @ xba
    out[:, n:, n:], xo[:, n:, n:] = dbb - ba @ dab, xbb - xba_ @ dab - ba @ xab
    out = 0.5 * (out + np.swapaxes(out, -1, -2))
    xo = 0.5 * (xo + np.swapaxes(xo, -1, -2))
    qm = ql[:, n:] + qr[:, :n]
    xm = xl[:, n:] + xr[:, :n]
    q = np.concatenate([ql[:, :n] - ab @ qm, qr[:, n:] - ba @ qm], axis=1)
    xq = np.concatenate([xl[:, :n] - xab_ @ qm - ab @ xm, xr[:, n:] - xba_ @ qm - ba @ xm], axis=1)
    return out, q, piv, xo, xq


def _whole(fld: Field, s2: Array, k: int | IntArray) -> tuple[Array, ...]:
    """:func:`member._whole` with the derivatives in ``sigma`` (``k`` one count, or one per
    point: each point's own arithmetic, all in one pass)."""
    n, m = fld.n, fld.m
    ks = np.broadcast_to(np.asarray(k, dtype=np.int64), (s2.size,))
    h = fld.length_m / 2.0**ks
    d, q1, q2, x, x1, x2 = _segment(fld, s2, h)
    count = np.zeros(s2.size, dtype=np.int64)
    with np.errstate(invalid="ignore", over="ignore"):
        for j in range(int(ks.max(initial=0))):
            hh = h[:, None, None]
            out = _join(
                d,
                np.concatenate([q1, q2], -1),
                np.concatenate([q1 + hh * q2, q2], -1),
                x,
                np.concatenate([x1, x2], -1),
                np.concatenate([x1 + hh * x2, x2], -1),
                n,
            )
            dn, qn, piv, xo, xn = out
            act = ks > j
            new = (dn, qn[..., :m], qn[..., m:], xo, xn[..., :m], xn[..., m:])
            if np.all(act):
                d, q1, q2, x, x1, x2 = new
                count = 2 * count + _negatives(piv)
                h = 2 * h
                continue
            w = act[:, None, None]
            old = (d, q1, q2, x, x1, x2)
            d, q1, q2, x, x1, x2 = (np.where(w, a, b) for a, b in zip(new, old, strict=True))
            count = np.where(act, 2 * count + _negatives(piv), count)
            h = np.where(act, 2 * h, h)
    return d, q1, count, x, x1


def member_matrices_and_derivative(
    fld: Field, s: ArrayLike
) -> tuple[Array, Array, IntArray, ComplexArray, ComplexArray]:
    """The whole member's ``D``, ``Q`` and clamped-clamped count at every ``s`` (as
    :func:`~flexdyn.structures.ports.member.member_matrices`) and ``dD/ds``, ``dQ/ds``.

    Parameters
    ----------
    fld : Field
        The member.
    s : array_like of complex
        Laplace variable, 1/s, any shape.

    Returns
    -------
    d, q, count, dd, dq
        ``d`` (..., 2n, 2n), ``q`` (..., 2n, m), ``count`` (...), and the derivatives of
        ``d`` and ``q`` with respect to ``s`` (s and s^3 ... per the matrices' units).

    Examples
    --------
    A string's end stiffness against a central difference:

    >>> f = Field.string(100.0, 0.25, 2.0)
    >>> s, h = np.array([0.3 + 20j]), 1e-5
    >>> _, _, _, dd, _ = member_matrices_and_derivative(f, s)
    >>> from flexdyn.structures.ports.member import member_matrices
    >>> ref = (member_matrices(f, s + h).d - member_matrices(f, s - h).d) / (2 * h)
    >>> bool(np.allclose(dd, ref, rtol=1e-7))
    True
    """
    sv = np.asarray(s, dtype=complex)
    flat = sv.reshape(-1)
    n, m = fld.n, fld.m
    s2 = flat**2
    real = not np.any(s2.imag)
    s2 = s2.real if real else s2
    kind = float if real else complex
    d_out = np.zeros((flat.size, 2 * n, 2 * n), dtype=kind)
    q_out = np.zeros((flat.size, 2 * n, m), dtype=kind)
    x_out = np.zeros_like(d_out)
    xq_out = np.zeros_like(q_out)
    c_out = np.zeros(flat.size, dtype=np.int64)
    kappa = fld.wavenumber(flat) * fld.length_m
    doublings = np.maximum(0, np.ceil(np.log2(np.maximum(kappa, 1e-300) / SEGMENT_WAVENUMBER)))
    doublings = doublings.astype(np.int64)
    if flat.size:  # every doubling count in one pass
        d, q, count, x, xq = _whole(fld, s2, doublings)
        bad = ~(np.isfinite(d).all(axis=(-1, -2)) & np.isfinite(q).all(axis=(-1, -2)))
        bad |= ~(np.isfinite(x).all(axis=(-1, -2)) & np.isfinite(xq).all(axis=(-1, -2)))
        if np.any(bad):  # exactly on a sub-member's eigenvalue: step off it (as member.py)
            moved = (flat[bad] * (1 + 2.0**-40)) ** 2
            moved = moved.real if real else moved
            d[bad], q[bad], count[bad], x[bad], xq[bad] = _whole(fld, moved, doublings[bad])
        d_out, q_out, c_out, x_out, xq_out = d, q, count, x, xq
    two_s = 2 * flat[:, None, None]
    return (
        d_out.reshape(*sv.shape, 2 * n, 2 * n),
        q_out.reshape(*sv.shape, 2 * n, m),
        c_out.reshape(sv.shape),
        (two_s * x_out).reshape(*sv.shape, 2 * n, 2 * n),
        (two_s * xq_out).reshape(*sv.shape, 2 * n, m),
    )


def det_and_derivative(m: ArrayLike, dm: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
    """``det M`` and ``d det M = sum_k det(M with column k replaced by dM's)``, batched.

    The column form is the adjugate's, well conditioned at a zero of ``det M`` (where
    ``det M tr(M^-1 dM)`` would multiply round-off by ``cond M``).

    Parameters
    ----------
    m, dm : array_like, shape (..., k, k)
        A matrix function's value and derivative (any units).

    Returns
    -------
    det, ddet : ndarray of complex, shape (...)

    Examples
    --------
    >>> m = np.array([[2.0, 1.0], [1.0, 3.0]]); dm = np.array([[1.0, 0.0], [0.0, 0.0]])
    >>> tuple(float(v.real) for v in det_and_derivative(m, dm))  # d/dt det [[2+t,1],[1,3]] = 3
    (5.0, 3.0)
    """
    mv, dv = np.asarray(m), np.asarray(dm)
    k = mv.shape[-1]
    det = np.asarray(np.linalg.det(mv), dtype=complex) if k else np.ones(mv.shape[:-2], complex)
    if k == 0:
        return det, np.zeros(det.shape, dtype=complex)
    cols = np.broadcast_to(mv, (k, *mv.shape)).copy()  # (k, ..., k, k)
    for j in range(k):
        cols[j, ..., :, j] = dv[..., :, j]
    return det, np.asarray(np.linalg.det(cols).sum(axis=0), dtype=complex)


def _key(fp: FieldPort) -> tuple[Any, ...]:
    """Equal for two field ports that are the same member with the same ends (kept on the
    port after the first call: it is immutable)."""
    key = fp.__dict__.get("_derivative_key")
    if key is None:
        f, lay = fp.member, fp._layout
        key = (
            *(a.tobytes() for a in (f.a0, f.a2, f.e0, f.e1)),
            f.length_m,
            *(np.asarray(lay[k]).tobytes() for k in ("mass", "spring", "damper", "coupling")),
            tuple(np.isinf(fp.base.arrays(f.n)[1])) + tuple(np.isinf(fp.tip.arrays(f.n)[1])),
        )
        object.__setattr__(fp, "_derivative_key", key)
    return key


class _Memo:
    """Per-call results of identical field ports at one ``s`` array."""

    def __init__(self) -> None:
        self.mm: dict[tuple[Any, ...], tuple[Any, ...]] = {}
        self.mass: dict[tuple[Any, ...], tuple[ComplexArray, ComplexArray]] = {}
        self.pole: dict[tuple[Any, ...], tuple[ComplexArray, ComplexArray, IntArray]] = {}

    def members(self, fp: FieldPort, s: ComplexArray) -> tuple[Any, ...]:
        key = _key(fp)
        if key not in self.mm:
            self.mm[key] = member_matrices_and_derivative(fp.member, s)
        return self.mm[key]


def _nodal(fp: FieldPort, mm: tuple[Any, ...], s: ComplexArray) -> tuple[Array, Array]:
    """The end system (:meth:`FieldPort._nodal`) over the free end displacements and its
    derivative."""
    lay = fp._layout
    f = lay["free"]
    d, dd = mm[0], mm[3]
    sv = s[..., None]
    z = (d[..., f[:, None], f[None, :]] + lay["coupling"][np.ix_(f, f)]) + np.eye(f.size) * (
        sv**2 * lay["mass"][f] + sv * lay["damper"][f] + lay["spring"][f]
    )[..., None, :]
    dz = (
        dd[..., f[:, None], f[None, :]]
        + np.eye(f.size) * (2 * sv * lay["mass"][f] + lay["damper"][f])[..., None, :]
    )
    return z, dz


def _field_mass(
    fp: FieldPort, s: ComplexArray, memo: _Memo
) -> tuple[ComplexArray, ComplexArray] | None:
    """:meth:`FieldPort.dynamic_mass` and its derivative; None where an end system is
    singular at some ``s`` (the caller takes the port's own path)."""
    key = _key(fp)
    if key in memo.mass:
        return memo.mass[key]
    lay = fp._layout
    mm = memo.members(fp, s)
    d, q, _, dd, dq = mm
    c, f = lay["clamped"], lay["free"]
    e, lumped, k, cd, kc = lay["e"], lay["mass"], lay["spring"], lay["damper"], lay["coupling"]
    sv = s[..., None]
    z, dz = _nodal(fp, mm, s)
    rhs = -(q[..., f, :] + (lumped[f, None] * e[f]))
    drhs = -dq[..., f, :]
    if f.size:
        try:
            sol = np.linalg.solve(z, rhs)
            dsol = np.linalg.solve(z, drhs - dz @ sol)
        except np.linalg.LinAlgError:
            return None
        if not (np.all(np.isfinite(sol)) and np.all(np.isfinite(dsol))):
            return None
    else:
        sol = np.zeros((*s.shape, 0, e.shape[1]), dtype=complex)
        dsol = sol
    w = k[f] + sv * cd[f]
    out = -np.einsum("fa,...f,...fb->...ab", e[f], w, sol)
    dout = -np.einsum("fa,f,...fb->...ab", e[f], cd[f], sol) - np.einsum(
        "fa,...f,...fb->...ab", e[f], w, dsol
    )
    if c.size:
        kcf = d[..., c[:, None], f[None, :]] + kc[np.ix_(c, f)]
        react = kcf @ sol + q[..., c, :] + lumped[c, None] * e[c]
        dreact = dd[..., c[:, None], f[None, :]] @ sol + kcf @ dsol + dq[..., c, :]
        out = out + np.einsum("ca,...cb->...ab", e[c], react)
        dout = dout + np.einsum("ca,...cb->...ab", e[c], dreact)
    memo.mass[key] = (np.asarray(out, dtype=complex), np.asarray(dout, dtype=complex))
    return memo.mass[key]


def port_mass_and_derivative(
    port: Any, s: ArrayLike, memo: _Memo | None = None
) -> tuple[ComplexArray, ComplexArray]:
    """A port's ``M(s)`` and ``dM/ds`` (port axes, kg and kg s blocks ...).

    Exact for beam and membrane ports (forward differentiation, identical members once);
    any other port's own ``dynamic_mass`` and ``dynamic_mass_derivative``.

    Parameters
    ----------
    port : Port
        A beam, membrane, modal, rigid or twist port.
    s : array_like of complex
        Laplace variable, rad/s, any shape.
    memo : optional
        Shared between the calls of one evaluation (identical members computed once).
    """
    sv = np.asarray(s, dtype=complex)
    memo = memo if memo is not None else _Memo()
    if isinstance(port, _Assembled):
        parts, rigid = port._parts()
        if all(_known(fp) for fp, _ in parts):
            out = np.broadcast_to(rigid.astype(complex), (*sv.shape, 6, 6)).copy()
            dout = np.zeros_like(out)
            for fp, sel in parts:
                got = _field_mass(fp, sv, memo)
                if got is None:
                    break
                out = out + np.einsum("ai,...ab,bj->...ij", sel, got[0], sel)
                dout = dout + np.einsum("ai,...ab,bj->...ij", sel, got[1], sel)
            else:
                return out, dout
    return (
        np.asarray(port.dynamic_mass(sv), dtype=complex),
        np.asarray(port.dynamic_mass_derivative(sv), dtype=complex),
    )


def assembly_mass_and_derivative(
    assembly: Any, s: ArrayLike, memo: _Memo | None = None
) -> tuple[ComplexArray, ComplexArray]:
    """The assembly's 6x6 ``M(s)`` at the hub's reference point and ``dM/ds``.

    Parameters
    ----------
    assembly : PortAssembly
        The hub and its placed appendages.
    s : array_like of complex
        Laplace variable, rad/s, any shape.
    memo : optional
        Shared between the calls of one evaluation.

    Returns
    -------
    m, dm : ndarray of complex, shape ``s.shape + (6, 6)``
        kg, kg m, kg m^2 blocks; their derivatives per (rad/s).
    """
    sv = np.asarray(s, dtype=complex)
    memo = memo if memo is not None else _Memo()
    total = np.broadcast_to(np.asarray(assembly.hub, float).astype(complex), (*sv.shape, 6, 6))
    total = total.copy()
    dtotal = np.zeros_like(total)
    for p in assembly.placements:
        m, dm = port_mass_and_derivative(p.port, sv, memo)
        phi = p.map
        total = total + np.einsum("ia,...ij,jb->...ab", phi, m, phi)
        dtotal = dtotal + np.einsum("ia,...ij,jb->...ab", phi, dm, phi)
    return total, dtotal


def pole_function_and_derivative(
    port: Any, s: ArrayLike, memo: _Memo | None = None
) -> tuple[ComplexArray, ComplexArray | None, IntArray]:
    """A port's pole function ``Delta(s)`` (zero at its constrained modes), ``dDelta/ds``
    (None when not known in closed form) and its poles' count below ``|s|``.

    Parameters
    ----------
    port : Port
        A port with a ``pole_function``.
    s : array_like of complex
        Laplace variable, rad/s, any shape.
    memo : optional
        Shared between the calls of one evaluation.
    """
    sv = np.asarray(s, dtype=complex)
    memo = memo if memo is not None else _Memo()
    if _known(port):  # a single member with its ends
        z, dz = _nodal(port, memo.members(port, sv), sv)
        det1, ddet1 = det_and_derivative(z, dz)
        return det1, ddet1, np.asarray(memo.members(port, sv)[2], dtype=np.int64)
    if isinstance(port, _Assembled):
        parts, _ = port._parts()
        if all(_known(fp) for fp, _ in parts):
            det = np.ones(sv.shape, dtype=complex)
            ddet = np.zeros(sv.shape, dtype=complex)
            count = np.zeros(sv.shape, dtype=np.int64)
            for fp, _ in parts:
                key = _key(fp)
                if key not in memo.pole:
                    mm = memo.members(fp, sv)
                    z, dz = _nodal(fp, mm, sv)
                    memo.pole[key] = (*det_and_derivative(z, dz), mm[2])
                d, dd, c = memo.pole[key]
                ddet, det = ddet * d + det * dd, det * d
                count = count + c
            return det, ddet, np.asarray(count, dtype=np.int64)
    d, c = port.pole_function(sv)
    if hasattr(port, "matrix") and not hasattr(port, "appendage"):  # a rigid body: 1
        return np.asarray(d), np.zeros(sv.shape, dtype=complex), np.asarray(c)
    if hasattr(port, "damping_ratio") and hasattr(port, "omega_rad_s"):  # a modal port
        w, z = port.omega_rad_s, port.damping_ratio
        f = (sv[..., None] ** 2 + 2 * z * w * sv[..., None] + w**2) / w**2
        df = (2 * sv[..., None] + 2 * z * w) / w**2
        with np.errstate(all="ignore"):
            return np.asarray(d), np.asarray(d * np.sum(df / f, axis=-1)), np.asarray(c)
    return np.asarray(d), None, np.asarray(c)
