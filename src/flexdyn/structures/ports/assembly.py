"""Appendage port models in six degrees of freedom, placed on a hub and assembled (Garg, eq. 2.20).

Each appendage gives its **dynamic mass** at its attachment: the 6x6 matrix of
the forces and moments the hub applies to it (equal and opposite to those it
exerts on the hub) per unit acceleration of the attachment, ``F = M(s) a`` with ``a = [a_x, a_y, a_z, alpha_x, alpha_y, alpha_z]`` in the
appendage's own axes, as an analytic function of ``s``, with its derivative:

* :class:`~flexdyn.structures.ports.bodies.RigidPort`: a rigid body (mass, centre, inertia): the spatial inertia at
  the attachment, constant in ``s``;
* :class:`~flexdyn.structures.ports.bodies.ModalPort`: any appendage known by its fixed-base modes, with its rigid mass
  so that the static limit is exact:
  ``M(s) = M0 - sum_j G_j G_j^T s^2 / (m_j (s^2 + 2 zeta_j w_j s + w_j^2))``;
* :class:`~flexdyn.structures.ports.bodies.TwistPort`: an appendage's exact twist about its own axis (the membrane
  array's closed form, or anything with the :class:`~flexdyn.structures.spacecraft.Appendage`
  protocol), alone in the 6x6; its constrained modes are certified by the argument
  principle (so an assembly with such ports is still counted exactly).

A :class:`Placement` puts a port at ``offset`` (hub axes, from the hub's reference
point) with its axes rotated by ``rotation`` (columns: the port's axes in hub
axes). The hub's acceleration maps to the attachment's as ``a_p = Phi a_hub``,
``Phi = [[R^T, -R^T [r]x], [0, R^T]]``, and the port's reaction back as
``Phi^T F``, so its dynamic mass in hub axes is ``Phi^T M(s) Phi``.
:class:`PortAssembly` adds the hub's rigid 6x6 and every placed port: the
whole spacecraft's dynamic mass, and its inverse, the transfer from hub forces
and torques to hub accelerations; with rigid and modal ports only, also as an
exact python-control ``StateSpace`` (:meth:`PortAssembly.state_space`).

The exact beam and membrane ports are in :mod:`flexdyn.structures.ports.beam_membrane`, the
certified modes of an assembly in :mod:`flexdyn.structures.ports.modes`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.display import Displayable
from flexdyn.exceptions import InputError
from flexdyn.structures.ports.bodies import (
    ModalPort,
    Port,
    RigidPort,
    TwistPort,
    _broadcast,
    _skew,
    derivative,
    spatial_inertia,
)

__all__ = [
    "ModalPort",
    "Placement",
    "Port",
    "PortAssembly",
    "RigidPort",
    "TwistPort",
    "derivative",
    "placement_map",
    "spatial_inertia",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


def placement_map(rotation: ArrayLike, offset_m: ArrayLike) -> FloatArray:
    """``Phi``: hub acceleration (at the hub's reference, hub axes) to the attachment's (port axes)."""
    rot = np.asarray(rotation, dtype=float)
    r = np.asarray(offset_m, dtype=float)
    if rot.shape != (3, 3) or r.shape != (3,):
        raise InputError(f"rotation must be 3 x 3 and offset 3 numbers, got {rot.shape}, {r.shape}")
    if np.abs(rot.T @ rot - np.eye(3)).max() > 1e-9 or np.linalg.det(rot) < 0:
        raise InputError("rotation must be a proper rotation matrix (orthonormal, det +1)")
    phi = np.zeros((6, 6))
    phi[:3, :3] = rot.T
    phi[:3, 3:] = -rot.T @ _skew(r)
    phi[3:, 3:] = rot.T
    return phi


@dataclass(frozen=True, eq=False)
class Placement(Displayable):
    """A port at ``offset_m`` (hub axes) with its axes ``rotation`` (columns, in hub axes).

    Parameters
    ----------
    port : RigidPort, ModalPort, TwistPort, BeamPort or MembranePort
        The appendage's port model.
    rotation : array_like, shape (3, 3)
        The port's axes as columns in hub axes (a rotation matrix; default: aligned).
    offset_m : tuple of 3 float
        The attachment's position from the hub's reference point in hub axes, m.
    name : str
        A label for tables and messages.
    """

    port: Any
    rotation: Any = field(default_factory=lambda: np.eye(3))
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = ""

    @property
    def map(self) -> FloatArray:
        """``Phi = [[R^T, -R^T [r]x], [0, R^T]]``, 6x6: hub accelerations to the attachment's (m, rad)."""
        return placement_map(self.rotation, self.offset_m)

    def dynamic_mass(self, s: ArrayLike) -> ComplexArray:
        """The port's dynamic mass in hub axes at the hub's reference point.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s, any shape.
        """
        phi = self.map
        return np.einsum("ia,...ij,jb->...ab", phi, self.port.dynamic_mass(s), phi)

    def dynamic_mass_derivative(self, s: ArrayLike) -> ComplexArray:
        """``Phi^T dM/ds Phi``: the derivative of :meth:`dynamic_mass`.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s, any shape.
        """
        phi = self.map
        return np.einsum("ia,...ij,jb->...ab", phi, self.port.dynamic_mass_derivative(s), phi)

    def constrained_count(self, omega_rad_s: ArrayLike) -> NDArray[np.int64]:
        """The port's own count (a placement moves no frequency).

        Parameters
        ----------
        omega_rad_s : array_like
            Frequencies, rad/s.
        """
        return np.asarray(self.port.constrained_count(omega_rad_s), dtype=np.int64)

    def scaled_damping(self, factor: float) -> Placement:
        """The same placement of the port with its damping times ``factor``.

        Parameters
        ----------
        factor : float
            Damping multiplier (dimensionless); 0: undamped.
        """
        return Placement(self.port.scaled_damping(factor), self.rotation, self.offset_m, self.name)


@dataclass(frozen=True, eq=False)
class PortAssembly(Displayable):
    """A rigid hub (its 6x6 at the reference point) and the placed appendages (eq. 2.20).

    Parameters
    ----------
    hub : array_like, shape (6, 6)
        The rigid hub's spatial inertia at the reference point (kg, kg m and kg m^2 blocks; see
        :func:`spatial_inertia`).
    placements : sequence of Placement
        The appendages, each placed on the hub.
    """

    hub: FloatArray
    placements: tuple[Placement, ...]

    def __post_init__(self) -> None:
        hub = np.asarray(self.hub, dtype=float)
        if hub.shape != (6, 6):
            raise InputError(f"the hub's mass matrix must be 6 x 6, got {hub.shape}")
        object.__setattr__(self, "hub", hub)
        object.__setattr__(self, "placements", tuple(self.placements))

    def dynamic_mass(self, s: ArrayLike) -> ComplexArray:
        """The whole spacecraft's 6x6 dynamic mass at the hub's reference point.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s, any shape.
        """
        sv = np.asarray(s, dtype=complex)
        total = _broadcast(sv, self.hub)
        for p in self.placements:
            total = total + p.dynamic_mass(sv)
        return total

    def scaled_damping(self, factor: float) -> PortAssembly:
        """Every appendage's dampers (and modal damping) times ``factor``; 0: undamped.

        Parameters
        ----------
        factor : float
            Damping multiplier (dimensionless); 0: undamped.
        """
        scaled: dict[int, Any] = {}  # a port placed twice stays one object (computed once)
        out = []
        for p in self.placements:
            if id(p.port) not in scaled:
                scaled[id(p.port)] = p.port.scaled_damping(factor)
            out.append(Placement(scaled[id(p.port)], p.rotation, p.offset_m, p.name))
        return PortAssembly(self.hub, tuple(out))

    @property
    def undamped(self) -> bool:
        """Whether no appendage has damping."""
        return all(getattr(p.port, "undamped", True) for p in self.placements)

    def to_dict(self) -> dict[str, object]:
        """The hub and every placement (name, kind, offset, axes, rigid mass), SI, JSON-ready."""
        return {
            "hub_mass_matrix": self.hub.tolist(),
            "total_mass_matrix": self.rigid_mass.tolist(),
            "appendages": [
                {
                    "name": p.name,
                    "kind": type(p.port).__name__,
                    "offset_m": [float(x) for x in p.offset_m],
                    "rotation": np.asarray(p.rotation, dtype=float).tolist(),
                    "rigid_mass_matrix": np.asarray(p.dynamic_mass(0.0).real, dtype=float).tolist(),
                }
                for p in self.placements
            ],
        }

    def accelerance(self, s: ArrayLike) -> ComplexArray:
        """Hub accelerations per unit hub force and torque: ``M(s)^-1``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s, any shape.
        """
        return np.asarray(np.linalg.inv(self.dynamic_mass(s)))

    @property
    def rigid_mass(self) -> FloatArray:
        """``M(0)``: the whole spacecraft as a rigid body at the reference point."""
        return np.asarray(self.dynamic_mass(0.0).real)

    def state_space(self) -> Any:
        """The assembly as a python-control ``StateSpace`` (rigid and modal ports only).

        The hub's motion ``x`` (six DOFs at the reference point) and every modal port's
        coordinates ``eta`` (mode ``j`` of port ``p``, placed by ``Phi_p``)::

            (M_hub + sum Phi^T M0 Phi) x'' + sum Phi^T G^T eta'' = F
            G Phi x'' + m eta'' + c eta' + k eta = 0

        Inputs: the six hub forces and torques; outputs: the six hub accelerations
        (``accelerance(s)`` exactly), then the six positions. States: ``x, eta`` and
        their rates. The hub with its rigid ports must have a positive-definite mass.
        """
        import control

        m_xx = self.hub.copy()
        blocks: list[tuple[FloatArray, ModalPort]] = []
        for p in self.placements:
            phi = p.map
            if isinstance(p.port, RigidPort):
                m_xx = m_xx + phi.T @ p.port.matrix() @ phi
            elif isinstance(p.port, ModalPort):
                m_xx = m_xx + phi.T @ p.port.rigid_mass @ phi
                blocks.append((p.port.participation @ phi, p.port))
            else:
                raise InputError(
                    f"{type(p.port).__name__}: only rigid and modal ports have a finite state space"
                )
        g = np.vstack([b for b, _ in blocks]) if blocks else np.zeros((0, 6))
        mm = np.concatenate([pt.modal_mass for _, pt in blocks]) if blocks else np.zeros(0)
        w = np.concatenate([pt.omega_rad_s for _, pt in blocks]) if blocks else np.zeros(0)
        z = np.concatenate([pt.damping_ratio for _, pt in blocks]) if blocks else np.zeros(0)
        n = 6 + mm.size
        mass = np.zeros((n, n))
        mass[:6, :6], mass[:6, 6:], mass[6:, :6] = m_xx, g.T, g
        mass[6:, 6:] = np.diag(mm)
        damp = np.zeros((n, n))
        stiff = np.zeros((n, n))
        damp[6:, 6:] = np.diag(2 * z * w * mm)
        stiff[6:, 6:] = np.diag(w**2 * mm)
        try:
            minv = np.linalg.inv(mass)
        except np.linalg.LinAlgError as exc:
            raise InputError("the assembly's mass matrix is singular") from exc
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ stiff, -minv @ damp]])
        b = np.vstack([np.zeros((n, 6)), minv[:, :6]])
        acc = np.hstack([-minv[:6] @ stiff, -minv[:6] @ damp])
        pos = np.hstack([np.eye(n)[:6], np.zeros((6, n))])
        c = np.vstack([acc, pos])
        d = np.vstack([minv[:6, :6], np.zeros((6, 6))])
        names = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
        outs = [f"a{k}" for k in ("x", "y", "z")] + [f"alpha{k}" for k in ("x", "y", "z")]
        outs += ["x", "y", "z", "rx", "ry", "rz"]
        return control.ss(a, b, c, d, inputs=names, outputs=outs)

    def _summary(self) -> str:
        kinds = ", ".join(f"{p.name or type(p.port).__name__}" for p in self.placements[:4]) + (
            ", ..." if len(self.placements) > 4 else ""
        )
        return (
            f"hub of {float(self.hub[0, 0]):.6g} kg, total {float(self.rigid_mass[0, 0]):.6g} kg, "
            f"{len(self.placements)} appendages ({kinds})"
        )

    def _table(self) -> dict[str, object]:
        return {
            "name": [p.name for p in self.placements],
            "kind": [type(p.port).__name__ for p in self.placements],
            "offset_x_m": [float(p.offset_m[0]) for p in self.placements],
            "offset_y_m": [float(p.offset_m[1]) for p in self.placements],
            "offset_z_m": [float(p.offset_m[2]) for p in self.placements],
        }
