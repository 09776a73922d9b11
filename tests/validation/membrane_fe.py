"""An independent finite-element model of one membrane array with its root and tip pieces.

Theory §18: unknowns are the hub rotation ``theta`` and the *absolute* chord
rotations ``u_i`` at the nodes of Lagrange elements of order ``p`` on ``[0, l]``.
Everything is divided by ``w^2/12``:

* kinetic energy ``1/2 [m_r u_0'^2 + int sigma w u'^2 dy + m_t u_N'^2]`` (hub left out);
* potential ``1/2 [int P (du/dy)^2 dy + k_r (u_0 - theta)^2 + k_t (u_N - theta)^2]``;
* dissipation ``1/2 [c_r (u_0' - theta')^2 + c_t (u_N' - theta')^2]``;
* rigid root: ``u_0 = theta`` (DOF merged into ``theta``; ``m_r`` belongs to the hub).

``I_ae(s) = (w^2/12) [Z_tt - Z_tq Z_qq^-1 Z_qt] / s^2`` with ``Z = M s^2 + C s + K``.
Written from the energies alone; it shares no code with flexdyn.structures.membrane.
"""

from __future__ import annotations

import numpy as np


def lagrange_element(p: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Element mass (``int N N``) and stiffness (``int N' N'``) of order ``p`` on a length ``h``."""
    nodes = np.linspace(-1.0, 1.0, p + 1)
    xg, wg = np.polynomial.legendre.leggauss(p + 2)
    n = np.zeros((xg.size, p + 1))
    dn = np.zeros((xg.size, p + 1))
    for i in range(p + 1):
        others = np.delete(nodes, i)
        denom = np.prod(nodes[i] - others)
        n[:, i] = np.prod(xg[:, None] - others[None, :], axis=1) / denom
        for j in range(p):
            rest = np.delete(others, j)
            dn[:, i] += np.prod(xg[:, None] - rest[None, :], axis=1) / denom
    jac = h / 2.0
    mass = (n * wg[:, None]).T @ n * jac
    stiff = (dn * wg[:, None]).T @ dn / jac
    return mass, stiff


def assemble(arr, n_elem: int, p: int = 4) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Global ``M, C, K`` with DOF 0 = theta, then the free chord rotations."""
    k12 = 12.0 / arr.width_m**2
    n_nodes = n_elem * p + 1
    me, ke = lagrange_element(p, arr.length_m / n_elem)
    size = n_nodes + 1  # theta first, then u_0 .. u_N
    m = np.zeros((size, size))
    k = np.zeros((size, size))
    c = np.zeros((size, size))
    sw = arr.area_density_kg_m2 * arr.width_m
    for e in range(n_elem):
        idx = 1 + e * p + np.arange(p + 1)
        m[np.ix_(idx, idx)] += sw * me
        k[np.ix_(idx, idx)] += arr.tension_n * ke
    tip = size - 1
    m[tip, tip] += arr.tip_mass_kg
    for dof, spring, damper in (
        (tip, arr.tip_spring_nm_rad, arr.tip_damper_nms_rad),
        (1, arr.root_spring_nm_rad, arr.root_damper_nms_rad),
    ):
        if dof == 1 and np.isinf(spring):
            continue
        for mat, val in ((k, k12 * spring), (c, k12 * damper)):
            mat[dof, dof] += val
            mat[0, 0] += val
            mat[0, dof] -= val
            mat[dof, 0] -= val
    if np.isinf(arr.root_spring_nm_rad):  # rigid root: u_0 = theta, merge DOF 1 into DOF 0
        for mat in (m, c, k):
            mat[0, :] += mat[1, :]
            mat[:, 0] += mat[:, 1]
        keep = [0, *range(2, size)]
        return m[np.ix_(keep, keep)], c[np.ix_(keep, keep)], k[np.ix_(keep, keep)]
    m[1, 1] += arr.root_mass_kg
    return m, c, k


def inertance(arr, s: np.ndarray, n_elem: int, p: int = 4) -> np.ndarray:
    """``I_ae(s)`` of the discretised array at each ``s`` (hub excluded)."""
    m, c, k = assemble(arr, n_elem, p)
    out = np.empty(np.shape(s), dtype=complex)
    for idx, sv in np.ndenumerate(np.asarray(s, dtype=complex)):  # a dozen points per test
        z = m * sv**2 + c * sv + k
        schur = z[0, 0] - z[0, 1:] @ np.linalg.solve(z[1:, 1:], z[1:, 0])
        out[idx] = arr.width_m**2 / 12.0 * schur / sv**2
    return out


def frequencies(
    arr, hub_inertia: float, count: int, n_elem: int, p: int = 4
) -> tuple[np.ndarray, np.ndarray]:
    """Undamped C-mode (theta held) and U-mode (hub share ``I_b / count`` added) frequencies, rad/s."""
    from scipy.linalg import eigh

    m, _, k = assemble(arr, n_elem, p)
    wc = np.sqrt(np.abs(eigh(k[1:, 1:], m[1:, 1:], eigvals_only=True)))
    m = m.copy()
    m[0, 0] += 12.0 / arr.width_m**2 * hub_inertia / count
    wu = np.sqrt(np.abs(eigh(k, m, eigvals_only=True)))
    return np.sort(wc), np.sort(wu)[1:]  # drop the rigid rotation


def tip_ratio(
    arr, s: complex, n_elem: int, p: int = 4, y_index: int = -1
) -> tuple[complex, complex]:
    """``(I_ae(s), u_N/theta)`` of the discretised array at one ``s`` (theta prescribed)."""
    m, c, k = assemble(arr, n_elem, p)
    z = m * s**2 + c * s + k
    q = -np.linalg.solve(z[1:, 1:], z[1:, 0])  # free DOFs per unit theta
    schur = z[0, 0] + z[0, 1:] @ q
    return arr.width_m**2 / 12.0 * schur / s**2, q[y_index]


def closed_loop_char(arr, hub, count, x_t, gain, delay, s: complex, n_elem: int) -> complex:
    """FE characteristic function ``I_b + count I_ae(s) + x_t K e^{-T s} u_N/theta`` (exact delay)."""
    i_ae, tip = tip_ratio(arr, s, n_elem)
    return hub + count * i_ae + x_t * gain * np.exp(-delay * s) * tip
