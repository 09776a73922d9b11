"""Hierarchical (p-version) beam elements: accuracy bought with polynomial order, not mesh size.

Each element carries the cubic-Hermite functions of its two nodes (``w``, ``theta``) and
``order - 3`` interior *bubbles* ``b_n`` (``n = 2 .. order - 2``) whose second derivative
is the Legendre polynomial ``P_n`` of the element coordinate ``xi in [-1, 1]``:

    b_n(xi) = int_{-1}^{xi} int_{-1}^{t} P_n(s) ds dt,

which vanish with their slope at both ends (``int P_n = int s P_n = 0`` for ``n >= 2``).
For a uniform element the bending stiffness is then block diagonal: the Hermite curvature
is linear and orthogonal to every ``P_n``, and the bubbles are orthogonal among themselves
(``int P_n P_m = 2 delta_nm / (2n + 1)``). The discretisation error of a smooth mode falls
exponentially with the order.

Round-off: the cubic element's low modes lose ``~24 eps / (beta h)^4`` because their strain
energy is a fourth difference of nodal values over short elements; here the elements are
long (a few per vehicle), so that loss is ``~eps / (beta h)^4`` with ``beta h`` of order 1.
The modes come from the rigid-deflated flexibility, ``P K_s^{-1} P^T M`` with ``K_s`` the
stiffness on a statically determinate support, factored after a diagonal scaling (the
scaled matrix is well conditioned, so its Cholesky factor keeps the low eigenvalues to
relative accuracy; a plain ``eigh(K, M)`` would lose ``eps lambda_max / lambda_1`` to the
high bubble frequencies). Ten modes of a free-free beam to ~1e-13 with ~100 unknowns.

Euler-Bernoulli with optional rotary inertia (Rayleigh); shear flexibility is the
two-node Timoshenko element's job (:mod:`flexdyn.structures.beam_elements`).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.polynomial import legendre
from numpy.typing import NDArray

from flexdyn.exceptions import ConvergenceError, InputError
from flexdyn.structures.beam_modes import BeamModes

if TYPE_CHECKING:
    from flexdyn.structures.beam import Beam

__all__ = ["MAX_ORDER", "bubble_shapes", "hierarchical_matrices", "hierarchical_modes"]

FloatArray = NDArray[np.float64]

#: Highest polynomial order of an element (its bubbles are Legendre-based: well conditioned).
MAX_ORDER = 40


@lru_cache(maxsize=64)
def _bubble_series(order: int) -> tuple[FloatArray, ...]:
    """Legendre-series coefficients of ``b_n`` (``n = 2 .. order - 2``) on ``xi in [-1, 1]``."""
    out = []
    for n in range(2, order - 1):
        c = np.zeros(n + 1)
        c[n] = 1.0
        out.append(np.asarray(legendre.legint(c, m=2, lbnd=-1), dtype=float))
    return tuple(out)


def bubble_shapes(
    xi01: FloatArray, length: FloatArray, order: int
) -> tuple[FloatArray, FloatArray]:
    """Bubble deflections and rotations (``d/dx``) at ``xi01 in [0, 1]``, each ``(..., order - 3)``.

    ``length`` (m) broadcasts with ``xi01``; ``x = x_e + xi01 L``.
    """
    xi = 2.0 * np.asarray(xi01, dtype=float) - 1.0
    series = _bubble_series(order)
    if not series:
        shape = np.broadcast(xi, length).shape
        return np.zeros((*shape, 0)), np.zeros((*shape, 0))
    val = np.stack([legendre.legval(xi, c) for c in series], -1)
    dxi = np.stack([legendre.legval(xi, legendre.legder(c)) for c in series], -1)
    scale = 2.0 / np.asarray(length, dtype=float)
    return np.asarray(val, dtype=float), np.asarray(dxi * scale[..., None], dtype=float)


@lru_cache(maxsize=64)
def _reference(order: int) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Gauss points and weights on [-1, 1] and the bubbles' values and first two
    derivatives there (``(n_points, order - 3)`` each): computed once per order."""
    xg, wg = legendre.leggauss(order + 4)  # the mass integrand has degree 2 order: exact
    series = _bubble_series(order)
    if not series:
        empty = np.zeros((xg.size, 0))
        return xg, wg, empty, empty, empty
    bub, bub1, bub2 = (
        np.asarray(
            np.stack([legendre.legval(xg, legendre.legder(c, d)) for c in series], -1), dtype=float
        )
        for d in (0, 1, 2)
    )
    return xg, wg, bub, bub1, bub2


def _element_matrices(
    length: FloatArray, m: FloatArray, ei: FloatArray, rho_i: FloatArray, order: int
) -> tuple[FloatArray, FloatArray]:
    """Stiffness and mass of every element, ``(n_elem, order + 1, order + 1)``;
    DOFs ``[w1, theta1, w2, theta2, b_2, ..., b_{order-2}]``."""
    xg, wg, bub, bub1, bub2 = _reference(order)
    xi = xg
    jac = 0.5 * length[:, None]  # dx/dxi
    h = length[:, None]
    one = np.ones((length.size, xi.size))
    herm = np.stack(
        [
            (2 - 3 * xi + xi**3) / 4 * one,
            h / 2 * (1 - xi - xi**2 + xi**3) / 4,
            (2 + 3 * xi - xi**3) / 4 * one,
            h / 2 * (-1 - xi + xi**2 + xi**3) / 4,
        ],
        -1,
    )  # (e, g, 4)
    herm1 = np.stack(
        [
            (-3 + 3 * xi**2) / 4 * one,
            h / 2 * (-1 - 2 * xi + 3 * xi**2) / 4,
            (3 - 3 * xi**2) / 4 * one,
            h / 2 * (-1 + 2 * xi + 3 * xi**2) / 4,
        ],
        -1,
    )
    herm2 = np.stack(
        [6 * xi / 4 * one, h / 2 * (-2 + 6 * xi) / 4, -6 * xi / 4 * one, h / 2 * (2 + 6 * xi) / 4],
        -1,
    )
    if bub.shape[-1]:
        n = np.concatenate([herm, np.broadcast_to(bub, (*herm.shape[:2], bub.shape[-1]))], -1)
        n1 = np.concatenate([herm1, np.broadcast_to(bub1, (*herm.shape[:2], bub.shape[-1]))], -1)
        n2 = np.concatenate([herm2, np.broadcast_to(bub2, (*herm.shape[:2], bub.shape[-1]))], -1)
    else:
        n, n1, n2 = herm, herm1, herm2
    w = wg[None, :]
    k = np.einsum("eg,egi,egj->eij", (ei[:, None] / jac**3) * w, n2, n2)
    mt = np.einsum("eg,egi,egj->eij", (m[:, None] * jac) * w, n, n)
    mr = np.einsum("eg,egi,egj->eij", (rho_i[:, None] / jac) * w, n1, n1)
    return k, mt + mr


def hierarchical_matrices(beam: Beam, order: int) -> tuple[FloatArray, FloatArray]:
    """Dense ``(K, M)`` of ``beam`` with elements of polynomial ``order``.

    DOFs: the nodal ``[w_0, theta_0, w_1, ...]`` first (as in :attr:`Beam.matrices`), then
    the ``order - 3`` bubbles of each element in turn; lumped masses and springs act on
    the nodal DOFs.
    """
    _check_order(beam, order)
    length = np.diff(beam.nodes_m)
    rho_i = np.zeros_like(length) if beam.rotary_inertia is None else beam.rotary_inertia
    ke, me = _element_matrices(length, beam.mass_per_length, beam.ei, rho_i, order)
    ne, nb = beam.n_elements, order - 3
    nn = 2 * (ne + 1)
    n = nn + ne * nb
    k = np.zeros((n, n))
    m = np.zeros((n, n))
    for e in range(ne):  # one element at a time: a handful of long elements
        idx = np.r_[2 * e : 2 * e + 4, nn + e * nb : nn + (e + 1) * nb]
        k[np.ix_(idx, idx)] += ke[e]
        m[np.ix_(idx, idx)] += me[e]
    beam.add_attachments(k, m)
    return k, m


def _check_order(beam: Beam, order: int) -> None:
    if not (isinstance(order, int | np.integer) and 3 <= order <= MAX_ORDER):
        raise InputError(f"element order must be a whole number from 3 to {MAX_ORDER}, got {order}")
    if beam.kga is not None:
        raise InputError(
            "hierarchical elements (order > 3) are Euler-Bernoulli or Rayleigh beams; "
            "for shear flexibility (kga) use order 3 (the Timoshenko element)"
        )


def hierarchical_modes(
    beam: Beam,
    n_modes: int,
    *,
    fixed: Sequence[tuple[Literal["w", "theta"], float]] = (),
    order: int,
) -> BeamModes:
    """The lowest elastic modes with elements of polynomial ``order`` (see the module docstring)."""
    k, m = hierarchical_matrices(beam, order)
    n = k.shape[0]
    nn = 2 * beam.nodes_m.size
    keep = np.ones(n, dtype=bool)
    for kind, x in fixed:
        if kind not in ("w", "theta"):
            raise InputError(f"fixed DOF kind must be 'w' or 'theta', got {kind!r}")
        keep[2 * beam.node_index(x) + (0 if kind == "w" else 1)] = False
    kf, mf = k[np.ix_(keep, keep)], m[np.ix_(keep, keep)]
    nodal_keep = keep[:nn]
    rigid = [np.concatenate([r, np.zeros(n - nn)])[keep] for r in _padded_rigid(beam, nodal_keep)]
    n_free = int(keep.sum())
    sup = beam.support_dofs(keep, rigid)  # nodal DOFs come first: the same free indices
    live = np.setdiff1d(np.arange(n_free), sup)
    ks = kf[np.ix_(live, live)]
    d = np.sqrt(np.diag(ks))
    if not np.all(d > 0):
        raise InputError("a DOF has no stiffness: the supports leave a mechanism")
    from scipy.linalg import LinAlgError, cho_factor, cho_solve, eigh

    try:
        factor = cho_factor(ks / d[:, None] / d[None, :])
    except LinAlgError as exc:
        raise ConvergenceError(
            "the stiffness on the support is singular: the constraints leave a mechanism"
        ) from exc
    flex = np.zeros((n_free, n_free))
    flex[np.ix_(live, live)] = cho_solve(factor, np.diag(1.0 / d)) / d[:, None]
    if rigid:
        basis = np.stack(rigid, axis=1)
        mr = mf @ basis
        proj = np.eye(n_free) - basis @ np.linalg.solve(basis.T @ mr, mr.T)
        flex = proj @ flex @ proj.T
    # A M x = mu x with mu = 1/omega^2, symmetrised through the Cholesky factor of M
    lm = np.linalg.cholesky(mf)
    s = lm.T @ flex @ lm
    mu, y = eigh(0.5 * (s + s.T))
    order_idx = np.argsort(mu)[::-1]
    mu, y = mu[order_idx], y[:, order_idx]
    n_el = n_free - len(rigid)  # the deflated flexibility's rank
    if n_el < n_modes:
        raise InputError(
            f"the model has only {n_el} elastic modes; ask for fewer or raise the order"
        )
    mu, y = mu[:n_modes], y[:, :n_modes]
    vec = np.linalg.solve(lm.T, y)  # x = L^-T y: M-orthonormal
    full = np.zeros((n, n_modes))
    full[keep] = vec
    return BeamModes(
        beam=beam,
        omega_rad_s=np.sqrt(1.0 / mu),
        vectors=full,
        n_rigid=len(rigid),
        keep=keep,
        order=order,
        mass=m,
    )


def _padded_rigid(beam: Beam, nodal_keep: NDArray[np.bool_]) -> list[FloatArray]:
    """The admissible rigid motions on the nodal DOFs (bubbles carry none)."""
    out = []
    for r in beam.rigid_basis(nodal_keep):
        full = np.zeros(nodal_keep.size)
        full[nodal_keep] = r
        out.append(full)
    return out
