"""Exact uniform members (strings, rods, shafts, Euler-Bernoulli and Timoshenko beams).

A uniform one-dimensional member obeys a first-order field equation in ``x``,

    z' = (A0 + s^2 A2) z,      z = [d; f]  (n displacements, n force resultants),

for every Laplace variable ``s``. Its *exact* dynamic stiffness (end forces per end
displacement, no modal truncation) follows from the transfer matrix ``exp(A x)``; this
module computes it so that nothing overflows or cancels, for any ``|s|``:

* **relative coordinates.** The member rides on a rigid motion ``d_r(x) = (E0 + x E1) rho``
  of its base (a hub's translations and rotations, ``m`` amplitudes ``rho``); only the
  motion relative to it strains the member, and the rigid motion enters as the inertial
  load ``s^2 A2 [d_r; 0]``. The end forces are ``F = D(s) d + s^2 Q(s) rho``: ``Q`` is the
  exact fixed-end inertial load, and a port's dynamic mass is built from ``D`` and ``Q``
  with no ``s^2 / s^2`` cancellation, exact at ``s = 0`` too;
* **short segments, then doubling.** ``exp(A h)`` is summed as a Taylor series on a
  segment short enough that the field's largest wavenumber ``|kappa| h <= 1/2``; the
  series' products are invariant under a diagonal change of units, so every entry keeps
  its relative accuracy. Two identical segments are joined by condensing their common
  node (a Schur complement), ``log2(L/h)`` times, to the whole member. Nothing grows
  like ``e^{kappa L}``: the transfer matrix of the whole member is never formed;
* **the Wittrick-Williams count.** On the imaginary axis (``s = j omega``, real
  matrices) the number of clamped-clamped eigenvalues of the member below ``omega`` is
  ``J0(2h) = 2 J0(h) + N(P)``, ``N(P)`` the negative eigenvalues of the pivot condensed
  out, and ``J0(h) = 0`` on the short segment (its first clamped-clamped wavenumber,
  ``pi`` or more, is far above ``1/2``);
* **Kelvin-Voigt damping, exact.** With every stiffness of the member (``EI``, ``kGA``,
  ``EA``, ``GJ``) times ``1 + c s`` and the inertia unchanged, the field equation at ``s``
  is the undamped one at ``sigma^2 = s^2 / (1 + c s)`` with the force resultants times
  ``1 + c s``: ``D_c(s) = (1 + c s) D_0(sigma)``, ``Q_c(s) = Q_0(sigma)``, with no
  approximation (and the same overflow-free evaluation, ``|sigma| <= |s|`` for large
  ``|s|``). The member's clamped-clamped poles move to the roots of
  ``s^2 + c w_n^2 s + w_n^2 = 0`` (``w_n`` the undamped ones): damping ratio
  ``c w_n / 2``;
* **joined fields.** A field may be several independent ones side by side (a beam's two
  bending planes, its rod and its shaft, coupled only at their ends by a tip body): each
  block is computed on its own, in its own rigid amplitudes, and the end matrices are
  placed in the whole.

Units: SI (N, m, kg, s); ``s`` in 1/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.exceptions import InputError

__all__ = ["Field", "MemberMatrices", "member_matrices"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
Array = NDArray[Any]  # real on the axes, complex elsewhere
IntArray = NDArray[np.int64]

#: Largest ``|kappa| h`` of the short segment (18 Taylor terms then reach round-off).
SEGMENT_WAVENUMBER = 0.5
_TAYLOR_TERMS = 18


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{name} must be a positive finite number, got {value}")
    return v


def _nonnegative(name: str, value: float) -> float:
    v = float(value)
    if not (math.isfinite(v) and v >= 0):
        raise InputError(f"{name} must be a finite number >= 0, got {value}")
    return v


@dataclass(frozen=True, eq=False)
class Field:
    """A uniform member's field equation and its rigid carrier motion.

    Attributes
    ----------
    a0, a2 : ndarray, shape (2n, 2n)
        ``z' = (a0 + s^2 a2) z`` for ``z = [d; f]``; the external force at the right end
        of a piece is ``+f``, at its left end ``-f`` (so ``f`` is work-conjugate to ``d``).
    e0, e1 : ndarray, shape (n, m)
        The rigid motion of the displacements at ``x``: ``d_r(x) = (e0 + x e1) rho``.
    length_m : float
    kind : str
        What the member is (for messages).
    kelvin_voigt_s : float
        Kelvin-Voigt (stiffness-proportional) damping: every stiffness times ``1 + c s``, s
        (0: undamped). Meant for the material fields (beam, rod, shaft), not a string's
        tension.
    blocks : tuple of tuple of int
        Independent sub-fields, by their displacement indices (empty: one field); see
        :meth:`joined`.
    """

    a0: FloatArray
    a2: FloatArray
    e0: FloatArray
    e1: FloatArray
    length_m: float
    kind: str = "member"
    kelvin_voigt_s: float = 0.0
    blocks: tuple[tuple[int, ...], ...] = ()

    def __post_init__(self) -> None:
        _nonnegative("kelvin_voigt_s", self.kelvin_voigt_s)

    @property
    def n(self) -> int:
        """Displacements per end."""
        return int(self.e0.shape[0])

    @property
    def m(self) -> int:
        """Rigid amplitudes."""
        return int(self.e0.shape[1])

    # ------------------------------------------------------------ named constructors
    @classmethod
    def string(cls, tension_n: float, mass_per_length_kg_m: float, length_m: float) -> Field:
        """A taut string (a membrane blanket's out-of-plane strip): ``[v; P v']``.

        Rigid amplitudes ``[translation, rotation]``: ``v_r = a + x alpha``. The tension
        acts on the motion relative to the carrier (a boom carries it, so a rigid
        rotation of string and boom together loads neither).
        """
        p = _positive("tension_n", tension_n)
        mu = _positive("mass_per_length_kg_m", mass_per_length_kg_m)
        a0 = np.array([[0.0, 1.0 / p], [0.0, 0.0]])
        a2 = np.array([[0.0, 0.0], [mu, 0.0]])
        return cls(
            a0,
            a2,
            np.array([[1.0, 0.0]]),
            np.array([[0.0, 1.0]]),
            _positive("length_m", length_m),
            "string",
        )

    @classmethod
    def shaft(
        cls, stiffness: float, inertia_per_length: float, length_m: float, kind: str = "rod"
    ) -> Field:
        """A second-order field ``[u; K u']`` with one rigid amplitude (``u_r = a``).

        Axial rod: ``stiffness = EA`` (N), ``inertia_per_length = rho A`` (kg/m);
        torsion: ``GJ`` (N m^2) and the polar inertia per length (kg m); a membrane's twist:
        ``P w^2 / 12`` and ``sigma w^3 / 12``.
        """
        k = _positive(f"{kind} stiffness", stiffness)
        mu = _positive(f"{kind} inertia per length", inertia_per_length)
        a0 = np.array([[0.0, 1.0 / k], [0.0, 0.0]])
        a2 = np.array([[0.0, 0.0], [mu, 0.0]])
        return cls(
            a0, a2, np.array([[1.0]]), np.array([[0.0]]), _positive("length_m", length_m), kind
        )

    @classmethod
    def beam(
        cls,
        ei_n_m2: float,
        mass_per_length_kg_m: float,
        length_m: float,
        *,
        rotary_inertia_kg_m: float = 0.0,
        kga_n: float = math.inf,
    ) -> Field:
        """Bending in one plane: ``z = [v, theta, q, m]`` (deflection, section rotation,
        shear force, bending moment).

        Euler-Bernoulli with ``kga_n = inf`` (``v' = theta``), Timoshenko otherwise
        (``v' = theta + q / kGA``); ``rotary_inertia_kg_m = rho I`` adds the Rayleigh term.
        Rigid amplitudes ``[translation, rotation]``: ``v_r = a + x alpha``, ``theta_r = alpha``.
        """
        ei = _positive("ei_n_m2", ei_n_m2)
        mu = _positive("mass_per_length_kg_m", mass_per_length_kg_m)
        ri = _nonnegative("rotary_inertia_kg_m", rotary_inertia_kg_m)
        kga = float(kga_n)
        if not kga > 0:
            raise InputError(f"kga_n must be > 0 (inf: no shear flexibility), got {kga_n}")
        shear = 0.0 if math.isinf(kga) else 1.0 / kga
        a0 = np.array(
            [
                [0.0, 1.0, shear, 0.0],
                [0.0, 0.0, 0.0, 1.0 / ei],
                [0.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, -1.0, 0.0],
            ]
        )
        a2 = np.zeros((4, 4))
        a2[2, 0] = mu
        a2[3, 1] = ri
        e0 = np.array([[1.0, 0.0], [0.0, 1.0]])
        e1 = np.array([[0.0, 1.0], [0.0, 0.0]])
        return cls(
            a0, a2, e0, e1, _positive("length_m", length_m), "Timoshenko beam" if shear else "beam"
        )

    @classmethod
    def joined(
        cls, parts: list[tuple[Field, FloatArray]], kind: str, kelvin_voigt_s: float = 0.0
    ) -> Field:
        """Independent fields of one length side by side, in common rigid amplitudes.

        ``parts``: each field with its selection ``(m_k, m)`` (its own rigid amplitudes per
        common amplitude); the joined displacements are the parts' in order, the joined
        ``e0 = [e0_k sel_k]``; the ends are coupled only by what is put on them.
        """
        if not parts:
            raise InputError("a joined field needs at least one part")
        length = parts[0][0].length_m
        if any(abs(f.length_m - length) > 1e-12 * length for f, _ in parts):
            raise InputError("the joined fields must have one length")
        n = sum(f.n for f, _ in parts)
        a0, a2 = np.zeros((2 * n, 2 * n)), np.zeros((2 * n, 2 * n))
        e0s, e1s, blocks, at = [], [], [], 0
        for f, sel in parts:
            k = f.n
            ix = np.r_[at : at + k, n + at : n + at + k]
            a0[np.ix_(ix, ix)], a2[np.ix_(ix, ix)] = f.a0, f.a2
            e0s.append(f.e0 @ sel)
            e1s.append(f.e1 @ sel)
            blocks.append(tuple(range(at, at + k)))
            at += k
        return cls(
            a0, a2, np.vstack(e0s), np.vstack(e1s), length, kind, kelvin_voigt_s, tuple(blocks)
        )

    def block(self, i: int) -> tuple[Field, IntArray, IntArray]:
        """Block ``i`` as a field in the rigid amplitudes it uses; its displacement indices
        and those amplitudes' columns."""
        n = self.n
        d = np.asarray(self.blocks[i], dtype=np.int64)
        ix = np.r_[d, n + d]
        e0, e1 = self.e0[d], self.e1[d]
        cols = np.flatnonzero(np.any(e0 != 0, axis=0) | np.any(e1 != 0, axis=0))
        sub = Field(
            self.a0[np.ix_(ix, ix)],
            self.a2[np.ix_(ix, ix)],
            e0[:, cols],
            e1[:, cols],
            self.length_m,
            self.kind,
            self.kelvin_voigt_s,
        )
        return sub, d, cols

    # ------------------------------------------------------------ numerics
    def wavenumber(self, s: ComplexArray) -> FloatArray:
        """The largest ``|kappa|`` of ``A(s)`` (1/m), by the eigenvalues, batched."""
        s2 = s**2
        a = self.a0 + (s2.real if not np.any(s2.imag) else s2)[..., None, None] * self.a2
        return np.asarray(np.abs(np.linalg.eigvals(a)).max(axis=-1), dtype=float)


class MemberMatrices(NamedTuple):
    """A whole member at each ``s``: ``F = D d + s^2 Q rho`` at its two ends.

    ``d``: ``(..., 2n, 2n)`` in the end order ``[left; right]``; ``q``: ``(..., 2n, m)``;
    ``clamped_count``: the clamped-clamped eigenvalues below ``|s|`` (meaningful on the imaginary
    axis), ``(...)``; ``q_shift``: ``(..., 2n, m)``, the load's change per metre the member's
    start moves along the carrier (a piece starting at ``x0`` has ``q + x0 q_shift``).
    """

    d: Array
    q: Array
    clamped_count: IntArray
    q_shift: Array


def _segment(fld: Field, s: Array, h: float | FloatArray) -> tuple[Array, Array, Array]:
    """``D``, ``Q1``, ``Q2`` of one segment of length ``h`` at ``s`` (batched over ``s``;
    ``h`` one length or one per point).

    ``Q1 + x0 Q2`` is the fixed-end load of a segment starting at ``x0``.
    """
    n, m = fld.n, fld.m
    size = 2 * n + 2 * m
    s2: Array = s**2
    real = not np.any(s2.imag)  # the imaginary (or real) axis: every matrix is real
    s2 = s2.real if real else s2
    a = np.zeros((s.size, size, size), dtype=float if real else complex)
    a[:, : 2 * n, : 2 * n] = fld.a0 + s2[:, None, None] * fld.a2
    a2d = fld.a2[:, :n]
    a[:, : 2 * n, 2 * n : 2 * n + m] = a2d @ fld.e0
    a[:, : 2 * n, 2 * n + m :] = a2d @ fld.e1
    a[:, 2 * n + m :, 2 * n : 2 * n + m] = np.eye(m)
    a *= np.reshape(h, (-1, 1, 1))  # one length, or one per point
    eye = np.eye(size)
    t = np.broadcast_to(eye, a.shape).copy()
    for k in range(_TAYLOR_TERMS, 0, -1):  # Horner: I + A(I + A/2 (I + A/3 (...)))
        t = eye + (a @ t) * (1.0 / k)
    tdd, tdf = t[:, :n, :n], t[:, :n, n : 2 * n]
    tfd, tff = t[:, n : 2 * n, :n], t[:, n : 2 * n, n : 2 * n]
    tdp, tfp = t[:, :n, 2 * n :], t[:, n : 2 * n, 2 * n :]
    inv = _inverse(tdf)
    d = np.empty((s.size, 2 * n, 2 * n), dtype=t.dtype)
    d[:, :n, :n] = inv @ tdd
    d[:, :n, n:] = -inv
    d[:, n:, :n] = tfd - tff @ inv @ tdd
    d[:, n:, n:] = tff @ inv
    d = 0.5 * (d + np.swapaxes(d, -1, -2))
    q = np.concatenate([inv @ tdp, tfp - tff @ inv @ tdp], axis=1)  # (npts, 2n, 2m)
    return d, q[:, :, :m], q[:, :, m:]


def _inverse(p: Array) -> Array:
    """Batched inverse; 1x1 and 2x2 by formula, so an exactly singular one gives inf/nan
    for that point alone (the caller moves it off the eigenvalue)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if p.shape[-1] == 1:
            return np.asarray(1.0 / p)
        if p.shape[-1] == 2:
            det = p[..., 0, 0] * p[..., 1, 1] - p[..., 0, 1] * p[..., 1, 0]
            adj = np.empty_like(p)
            adj[..., 0, 0], adj[..., 1, 1] = p[..., 1, 1], p[..., 0, 0]
            adj[..., 0, 1], adj[..., 1, 0] = -p[..., 0, 1], -p[..., 1, 0]
            return np.asarray(adj / det[..., None, None])
    return np.asarray(np.linalg.inv(p))


def _join(d: Array, ql: Array, qr: Array, n: int) -> tuple[Array, Array, Array]:
    """Two identical pieces joined; returns ``D'``, the joined load, and the pivot."""
    daa, dab, dba, dbb = d[:, :n, :n], d[:, :n, n:], d[:, n:, :n], d[:, n:, n:]
    piv = dbb + daa
    pinv = _inverse(piv)
    out = np.empty_like(d)
    out[:, :n, :n] = daa - dab @ pinv @ dba
    out[:, :n, n:] = -dab @ pinv @ dab
    out[:, n:, :n] = -dba @ pinv @ dba
    out[:, n:, n:] = dbb - dba @ pinv @ dab
    out = 0.5 * (out + np.swapaxes(out, -1, -2))
    qm = ql[:, n:] + qr[:, :n]
    q = np.concatenate([ql[:, :n] - dab @ pinv @ qm, qr[:, n:] - dba @ pinv @ qm], axis=1)
    return out, q, piv


def _negatives(piv: Array) -> IntArray:
    """Negative eigenvalues of the (real, symmetric on the axis) pivots."""
    p = np.real(piv)
    if p.shape[-1] == 1:
        return np.asarray(p[..., 0, 0] < 0, dtype=np.int64)
    if p.shape[-1] == 2:  # det < 0: one; det > 0: none or two, by the trace
        det = p[..., 0, 0] * p[..., 1, 1] - p[..., 0, 1] * p[..., 1, 0]
        tr = p[..., 0, 0] + p[..., 1, 1]
        return np.asarray(np.where(det < 0, 1, np.where(tr < 0, 2, 0)), dtype=np.int64)
    return np.asarray((np.linalg.eigvalsh(p) < 0).sum(axis=-1), dtype=np.int64)


def _whole(fld: Field, s: Array, k: int | IntArray) -> tuple[Array, Array, IntArray]:
    """The member from ``2^k`` segments: ``D``, ``[Q, Q_shift]`` and the clamped-clamped count.

    ``k`` may differ from point to point: every point's segment and doublings are its own
    (the same arithmetic as a call with its ``k`` alone), all points in one pass.
    """
    n, m = fld.n, fld.m
    ks = np.broadcast_to(np.asarray(k, dtype=np.int64), (s.size,))
    h = fld.length_m / 2.0**ks
    d, q1, q2 = _segment(fld, s, h)
    count = np.zeros(s.size, dtype=np.int64)
    with np.errstate(invalid="ignore", over="ignore"):
        for j in range(int(ks.max(initial=0))):  # both load columns (Q1, Q2) joined in one pass
            hh = h[:, None, None]
            dn, qn, piv = _join(
                d, np.concatenate([q1, q2], -1), np.concatenate([q1 + hh * q2, q2], -1), n
            )
            act = ks > j
            if np.all(act):
                d, q1, q2 = dn, qn[..., :m], qn[..., m:]
                count = 2 * count + _negatives(piv)
                h = 2 * h
                continue
            w = act[:, None, None]
            d, q1, q2 = (
                np.where(w, dn, d),
                np.where(w, qn[..., :m], q1),
                np.where(w, qn[..., m:], q2),
            )
            count = np.where(act, 2 * count + _negatives(piv), count)
            h = np.where(act, 2 * h, h)
    return d, np.concatenate([q1, q2], -1), count


def member_matrices(fld: Field, s: ArrayLike, *, count: bool = True) -> MemberMatrices:
    """The exact end matrices of the whole member at every ``s`` (any shape).

    Parameters
    ----------
    fld : Field
    s : array_like of complex
        Laplace variable, 1/s.
    count : bool
        Compute ``clamped_count``; False lets a Kelvin-Voigt member skip it (it costs that
        member a second pass) and give zeros.

    Returns
    -------
    MemberMatrices
        ``d`` (..., 2n, 2n), ``q`` and ``q_shift`` (..., 2n, m), ``clamped_count`` (...): the
        clamped-clamped eigenvalues below ``omega`` for ``s = j omega`` of an undamped
        member; with Kelvin-Voigt damping, the member's lightly damped (``zeta < 1/sqrt 2``)
        clamped-clamped poles in the upper half-plane whose imaginary part is below ``|s|``.

    Examples
    --------
    A string's clamped-clamped modes are at ``a l omega = k pi``; two lie below 2.5 pi:

    >>> f = Field.string(100.0, 0.25, 2.0)   # a = 0.05 s/m, a l = 0.1 s
    >>> int(member_matrices(f, 1j * 2.5 * np.pi / 0.1).clamped_count)
    2
    """
    sv = np.asarray(s, dtype=complex)
    flat = sv.reshape(-1)
    n, m = fld.n, fld.m
    if not np.all(np.isfinite(flat)):
        raise InputError("s must be finite")
    if fld.blocks:
        d_all = np.zeros((flat.size, 2 * n, 2 * n), dtype=complex)
        q_all = np.zeros((flat.size, 2 * n, 2 * m), dtype=complex)
        c_all = np.zeros(flat.size, dtype=np.int64)
        real = True
        for i in range(len(fld.blocks)):
            sub, dof, cols = fld.block(i)
            mm = member_matrices(sub, flat, count=count)
            real = real and not np.iscomplexobj(mm.d)
            ix = np.r_[dof, n + dof]
            d_all[:, ix[:, None], ix[None, :]] = mm.d
            q_all[:, ix[:, None], cols[None, :]] = mm.q
            q_all[:, ix[:, None], m + cols[None, :]] = mm.q_shift
            c_all += mm.clamped_count
        if real:
            d_all, q_all = d_all.real, q_all.real
        return _shaped(d_all, q_all, c_all, sv.shape, n, m)
    c = fld.kelvin_voigt_s
    if c > 0:
        g = 1.0 + c * flat
        g = np.where(g == 0, 2.0**-40, g)  # s = -1/c: the field's essential singularity
        bare = replace(fld, kelvin_voigt_s=0.0)
        mm = member_matrices(bare, np.sqrt(flat**2 / g), count=False)
        cnt = _damped_count(bare, c, np.abs(flat)) if count else np.zeros(flat.size, np.int64)
        gg = g.reshape(sv.shape)[..., None, None]
        return MemberMatrices(mm.d * gg, mm.q, cnt.reshape(sv.shape), mm.q_shift)
    real = not np.any((flat**2).imag)
    kind = float if real else complex
    d_out = np.zeros((flat.size, 2 * n, 2 * n), dtype=kind)
    q_out = np.zeros((flat.size, 2 * n, 2 * m), dtype=kind)
    c_out = np.zeros(flat.size, dtype=np.int64)
    kappa = fld.wavenumber(flat) * fld.length_m
    doublings = np.maximum(0, np.ceil(np.log2(np.maximum(kappa, 1e-300) / SEGMENT_WAVENUMBER)))
    doublings = doublings.astype(np.int64)
    # every doubling count in one pass; a count's points are computed in real arithmetic
    # when all of them are on an axis (s^2 real), so the points are passed in two sets
    real_k = {int(k): not np.any((flat[doublings == k] ** 2).imag) for k in np.unique(doublings)}
    in_real = np.array([real_k[int(k)] for k in doublings], dtype=bool)
    for pick in (np.flatnonzero(in_real), np.flatnonzero(~in_real)):
        if not pick.size:
            continue
        d, q, cnt = _whole(fld, flat[pick], doublings[pick])
        bad = ~(np.isfinite(d).all(axis=(-1, -2)) & np.isfinite(q).all(axis=(-1, -2)))
        if np.any(bad):  # a point exactly on a sub-member's eigenvalue: step off it
            moved = flat[pick][bad] * (1 + 2.0**-40)
            d[bad], q[bad], cnt[bad] = _whole(fld, moved, doublings[pick][bad])
        d_out[pick], q_out[pick], c_out[pick] = d, q, cnt
    return _shaped(d_out, q_out, c_out, sv.shape, n, m)


def _shaped(
    d: Array, q: Array, c: IntArray, shape: tuple[int, ...], n: int, m: int
) -> MemberMatrices:
    return MemberMatrices(
        d.reshape(*shape, 2 * n, 2 * n),
        q[..., :m].reshape(*shape, 2 * n, m),
        c.reshape(shape),
        q[..., m:].reshape(*shape, 2 * n, m),
    )


def _damped_count(bare: Field, c: float, x: FloatArray) -> IntArray:
    """The lightly damped clamped-clamped poles ``s_n`` (``s^2 + c w_n^2 s + w_n^2 = 0``,
    upper half-plane, ``zeta_n = c w_n / 2 < 1/sqrt 2``) with ``Im s_n < x``, from the undamped
    member's count ``N0``.

    ``Im s_n = w_n sqrt(1 - (c w_n / 2)^2)`` rises with ``w_n`` to ``1/c`` at ``w_n = sqrt(2)/c``:
    below ``x`` lie those with ``w_n`` under ``w_lo(x)``, the small root of
    ``w^2 - c^2 w^4 / 4 = x^2``. The heavily damped ones (``-Re s_n > 1/c``) are not counted:
    a region that holds them would reach the field's essential singularity at ``s = -1/c``.
    """
    x = np.minimum(np.asarray(x, dtype=float).reshape(-1), 1.0 / c)
    w_lo = np.sqrt(2.0 / (1.0 + np.sqrt(np.maximum(1.0 - (c * x) ** 2, 0.0)))) * x
    return np.asarray(member_matrices(bare, 1j * w_lo).clamped_count, dtype=np.int64)
