"""Launch-vehicle pitch autopilot with bending modes (NASA TN D-3109, section 11)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from flexdyn.control.blocks import siso_matrices
from flexdyn.control.frequency import (
    FrequencyResponse,
    Margins,
    frequency_grid,
    loop_margins,
    ss_frequency_response,
)
from flexdyn.control.rootlocus import RootLocus, root_locus
from flexdyn.display import Displayable
from flexdyn.exceptions import InputError

if TYPE_CHECKING:
    import control

__all__ = ["PitchLoop", "PitchLoopParameters"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True)
class PitchLoopParameters(Displayable):
    """Parameters of the pitch loop (Table III of NASA TN D-3109), SI units.

    Attributes
    ----------
    control_effectiveness : float
        ``K_p1``, 1/s^2: rigid body ``A(s) = K_p1/s^2`` (pitch acceleration per rad of deflection).
    force_coefficients : tuple of float
        ``K_j1``, 1/s^2, per mode: thrust (generalised-force) numerator term of ``D_j``.
    inertia_coefficients : tuple of float
        ``K_j2``, dimensionless, per mode: engine-inertia numerator term of ``D_j``.
    omega_rad_s : tuple of float
        Bending frequencies ``omega_j``, rad/s.
    damping_ratio : tuple of float
        Structural damping ratios ``zeta_j``.
    filter_break_rad_s : float
        ``omega_F``: filter ``F(s) = omega_F/(s + omega_F)``, rad/s.
    servo_break_rad_s : float
        ``omega_S``: servo ``S(s) = omega_S/(s + omega_S)``, rad/s.
    attitude_gain : float
        ``K_theta``, rad of deflection per rad of attitude error.
    rate_ratio_s : float
        ``K_R``, s: the controller is ``K_theta (1 + K_R s)``.
    """

    control_effectiveness: float
    force_coefficients: tuple[float, ...]
    inertia_coefficients: tuple[float, ...]
    omega_rad_s: tuple[float, ...]
    damping_ratio: tuple[float, ...]
    filter_break_rad_s: float
    servo_break_rad_s: float
    attitude_gain: float
    rate_ratio_s: float

    @property
    def n_modes(self) -> int:
        """Number of bending modes."""
        return len(self.omega_rad_s)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready parameters (SI)."""
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


@dataclass(frozen=True, eq=False)
class PitchLoop(Displayable):
    """The pitch autopilot loop closed on blended attitude and rate (NASA TN D-3109, §11).

    ::

        L(s) = x K_theta (1 + K_R s) F(s) S(s) [A(s) + sum_j a_j D_j(s)]
        A(s) = K_p1 / s^2,   D_j(s) = (K_j1 + K_j2 s^2) / (s^2 + 2 zeta_j w_j s + w_j^2)

    The error coefficients ``a_j`` (:mod:`flexdyn.sensing.modal_errors`) are
    the only route by which bending reaches the feedback; with exact modal
    data they vanish and the bending poles stay where they are.

    A :class:`~flexdyn.control.loop.FrequencyLoop` like the flight's ``LaunchLoop``, of which
    it is the report's reduced, closed-form version (see :mod:`flexdyn.control.loop` for why
    the two stay separate classes); the flight's criteria (``assess_stability``) judge it
    unchanged.

    The loop is assembled in state space, one block per element (modal form).
    States, in order: filter output, servo output (the engine deflection
    ``delta``), rigid attitude, rigid rate, then ``eta_j, eta_j'`` per mode.

    Parameters
    ----------
    params : PitchLoopParameters
        The loop's gains, break frequencies and modal data (TN D-3109, Table III).
    error_coefficients : tuple of float
        ``a_j`` per mode (default zeros).
    gain : float
        Root-locus gain multiplier ``x`` (1 = nominal).
    filter, servo : control.TransferFunction or control.StateSpace, optional
        The user's own filter ``F(s)`` and actuator ``S(s)`` in place of the report's
        first-order blocks (continuous, SISO, strictly proper, any order); the
        parameters' break frequencies are then not used.

    Examples
    --------
    The report's loop (Table III of TN D-3109; the embedded ``booster`` vehicle's ``[autopilot]``):

    >>> p = PitchLoopParameters(0.85, (26.355, 23.96), (0.04412, 0.042116), (5.039, 11.99),
    ...                         (0.005, 0.005), 17.5, 30.0, 0.75, 0.8025)
    >>> loop = PitchLoop(p)
    >>> bool(loop.is_stable())
    True
    """

    params: PitchLoopParameters
    error_coefficients: tuple[float, ...] = ()
    gain: float = 1.0
    filter: Any = None
    servo: Any = None

    def __post_init__(self) -> None:
        n = self.params.n_modes
        a = tuple(float(v) for v in self.error_coefficients) or (0.0,) * n
        if len(a) != n:
            raise InputError(
                f"error_coefficients must have {n} entries (one per mode), got {len(a)}"
            )
        if not np.isfinite(self.gain) or self.gain < 0:
            raise InputError(f"gain must be a finite number >= 0, got {self.gain}")
        object.__setattr__(self, "error_coefficients", a)
        if self.filter is not None or self.servo is not None:
            self._blocks  # noqa: B018 - refuse an unusable block now, not at first use

    def with_(
        self, *, error_coefficients: Sequence[float] | None = None, gain: float | None = None
    ) -> PitchLoop:
        """A copy with other error coefficients or gain.

        Parameters
        ----------
        error_coefficients : sequence of float, optional
            New ``a_j`` per mode (dimensionless); None keeps the loop's.
        gain : float, optional
            New root-locus gain multiplier ``x`` (dimensionless, 1 = nominal); None keeps the
            loop's.
        """
        return PitchLoop(
            self.params,
            tuple(error_coefficients)
            if error_coefficients is not None
            else self.error_coefficients,
            self.gain if gain is None else float(gain),
            self.filter,
            self.servo,
        )

    # ---------------------------------------------------------------- matrices
    @cached_property
    def _blocks(self) -> tuple[tuple[FloatArray, FloatArray, FloatArray], ...]:
        """``(A, B, C)`` of the filter and of the servo (the report's first-order ones by default)."""
        p = self.params
        out = []
        for block, w in (("filter", p.filter_break_rad_s), ("servo", p.servo_break_rad_s)):
            system = getattr(self, block)
            if system is None:
                out.append((np.array([[-w]]), np.array([w]), np.array([1.0])))
            else:
                out.append(siso_matrices(system, block))
        return tuple(out)

    @cached_property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states of :meth:`matrices`."""
        (af, _, _), (a_s, _, _) = self._blocks
        names = ["filter"] if af.shape[0] == 1 else [f"filter {i + 1}" for i in range(af.shape[0])]
        if self.servo is None:
            names.append("servo (delta)")
        else:
            names += (
                ["servo"] if a_s.shape[0] == 1 else [f"servo {i + 1}" for i in range(a_s.shape[0])]
            )
        names += ["theta", "theta_dot"]
        for j in range(self.params.n_modes):
            names += [f"eta{j + 1}", f"eta{j + 1}_dot"]
        return tuple(names)

    @cached_property
    def _abc(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        p = self.params
        (af, bf, cf), (a_s, bs, cs) = self._blocks
        nf, ns = af.shape[0], a_s.shape[0]
        f, sv, th = slice(0, nf), slice(nf, nf + ns), nf + ns
        n = th + 2 + 2 * p.n_modes
        a = np.zeros((n, n))
        b = np.zeros(n)
        c = np.zeros(n)
        kt, kr = p.attitude_gain, p.rate_ratio_s
        a[f, f], b[f] = af, bf  # filter:  xf' = Af xf + Bf e,  f = Cf xf
        # controller u = K_theta (f + K_R f') = K_theta (Cf + K_R Cf Af) xf + K_theta K_R Cf Bf e
        a[sv, f] = np.outer(bs, kt * (cf + kr * cf @ af))
        a[sv, sv], b[sv] = a_s, bs * kt * kr * float(cf @ bf)  # servo: xs' = As xs + Bs u
        a[th, th + 1] = 1.0  # rigid:   theta'' = K_p1 delta,  delta = Cs xs
        a[th + 1, sv] = p.control_effectiveness * cs
        c[th] = 1.0
        for j in range(p.n_modes):
            k = th + 2 + 2 * j
            w, z = p.omega_rad_s[j], p.damping_ratio[j]
            k1, k2, aj = (
                p.force_coefficients[j],
                p.inertia_coefficients[j],
                self.error_coefficients[j],
            )
            a[k, k + 1] = 1.0  # eta'' + 2 z w eta' + w^2 eta = delta
            a[k + 1, k], a[k + 1, k + 1] = -(w**2), -2.0 * z * w
            a[k + 1, sv] = cs
            c[k] = aj * (k1 - k2 * w**2)  # D_j = K_j2 + (K_j1 - K_j2 w^2 - 2 z w K_j2 s)/den
            c[k + 1] = -aj * 2.0 * z * w * k2
            c[sv] += aj * k2 * cs
        return a, self.gain * b, c  # the gain multiplier sits in the forward path

    def matrices(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Open-loop ``(A, B, C)`` from attitude error to the processed feedback (``D = 0``)."""
        a, b, c = self._abc
        return a.copy(), b.copy(), c.copy()

    def open_loop(self) -> control.StateSpace:
        """``L(s)`` (including the gain ``x``) as a python-control ``StateSpace``."""
        import control  # on first use: it takes a second to import

        a, b, c = self._abc
        return control.ss(
            a,
            b[:, None],
            c[None, :],
            0.0,
            inputs="e",
            outputs="theta_F",
            states=list(self.state_names),
        )

    def closed_loop(self) -> control.StateSpace:
        """Closed loop from attitude command to (rigid attitude, processed feedback)."""
        import control

        a, b, c = self._abc
        acl = a - np.outer(b, c)
        cout = np.vstack([np.eye(a.shape[0])[2], c])
        return control.ss(
            acl,
            b[:, None],
            cout,
            np.zeros((2, 1)),
            inputs="theta_c",
            outputs=["theta_p", "theta_F"],
            states=list(self.state_names),
        )

    def closed_loop_poles(self) -> ComplexArray:
        """Closed-loop roots (eigenvalues), sorted by frequency then real part, rad/s."""
        a, b, c = self._abc
        ev = np.linalg.eigvals(a - np.outer(b, c)).astype(complex)
        return ev[np.lexsort((ev.real, np.round(np.abs(ev.imag), 12)))]

    def is_stable(self) -> bool:
        """True when every closed-loop root has a negative real part."""
        return bool(np.all(self.closed_loop_poles().real < 0))

    @property
    def max_frequency_rad_s(self) -> float:
        """The highest frequency ``L`` is defined at: unbounded (a continuous loop), rad/s."""
        return float("inf")

    def frequency_poles(self) -> ComplexArray:
        """The open loop's poles in ``s``, 1/s (the :class:`~flexdyn.control.loop.FrequencyLoop`
        protocol: where a frequency grid needs points)."""
        return np.linalg.eigvals(self._abc[0]).astype(complex)

    def open_loop_poles(self) -> tuple[ComplexArray, tuple[str, ...]]:
        """Open-loop poles with the block each comes from (for branch labels)."""
        (af, _, _), (a_s, _, _) = self._blocks
        poles = [*np.linalg.eigvals(af), *np.linalg.eigvals(a_s), 0.0, 0.0]
        names = ["filter"] * af.shape[0] + ["servo"] * a_s.shape[0] + ["rigid", "rigid"]
        for j, r in enumerate(self._bending_poles):
            poles += [r, np.conj(r)]
            names += [f"bending {j + 1}"] * 2
        return np.asarray(poles, dtype=complex), tuple(names)

    # ---------------------------------------------------------------- frequency domain
    def response(self, omega_rad_s: ArrayLike) -> ComplexArray:
        """``L(j w)`` at frequencies of any shape, rad/s.

        Parameters
        ----------
        omega_rad_s : array_like
            Frequencies, rad/s, any shape.
        """
        a, b, c = self._abc
        return ss_frequency_response(a, b, c, 0.0, omega_rad_s)

    def frequency_grid(self, *, w_min: float = 1e-2, w_max: float = 1e3) -> FloatArray:
        """Log grid plus dense points around each lightly damped bending pole, rad/s.

        Parameters
        ----------
        w_min : float
            Lowest frequency of the grid, rad/s.
        w_max : float
            Highest frequency of the grid, rad/s.
        """
        poles, _ = self.open_loop_poles()
        return frequency_grid(poles, w_min=w_min, w_max=w_max)

    def frequency_response(self, omega_rad_s: ArrayLike | None = None) -> FrequencyResponse:
        """Bode and Nichols data of ``L`` (default grid: :meth:`frequency_grid`).

        Parameters
        ----------
        omega_rad_s : array_like, optional
            Frequencies, rad/s (default: :meth:`frequency_grid`).
        """
        w = self.frequency_grid() if omega_rad_s is None else np.asarray(omega_rad_s, float)
        return FrequencyResponse(omega_rad_s=w, response=self.response(w))

    def margins(self) -> Margins:
        """Gain and phase margins at every crossing of ``L(jw)``."""
        return loop_margins(self.response, self.frequency_grid(w_min=1e-3, w_max=1e4))

    # ---------------------------------------------------------------- root locus
    def root_locus(
        self,
        *,
        x_max: float = 50.0,
        gains: ArrayLike | None = None,
        engine: Literal["numpy", "eigvals", "numba"] = "numpy",
    ) -> RootLocus:
        """Closed-loop roots versus the gain multiplier (the loop's own ``gain`` is the unit).

        With many bending modes (and the report's first-order filter and servo) the roots
        are continued from gain to gain on ``1 + x L(s)`` in closed form, each gain's set
        checked, instead of one eigen-solve per gain (see
        ``flexdyn.control.locus.continuation``).

        Parameters
        ----------
        x_max : float
            Largest gain multiplier of the default gain grid (dimensionless).
        gains : array_like, optional
            Gain multipliers to evaluate (dimensionless, relative to the loop's own ``gain``);
            default: a grid from 0 to ``x_max`` refined near crossings.
        engine : {"numpy", "eigvals", "numba"}
            How the loops without a closed form are solved: batched Newton on the product
            form (the default), eigenvalues at every gain (the reference), or the compiled
            pass (see :func:`flexdyn.control.rootlocus.root_locus`); the continued loops
            ignore it.
        """
        a, b, c = self._abc
        poles, names = self.open_loop_poles()
        fast = (
            self.filter is None
            and self.servo is None
            and self.params.n_modes >= 10
            and all(v != 0 for v in self.error_coefficients)
        )
        return root_locus(
            a,
            b,
            c,
            gains=gains,
            x_max=x_max,
            labels=names,
            label_poles=poles,
            loop=self.loop_and_derivative if fast else None,
            engine=engine,
        )

    def loop_and_derivative(self, s: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
        """``L(s)`` (with the loop's ``gain``) and ``dL/ds`` in closed form, for the report's
        first-order filter and servo.

        ``L = x K_theta (1 + K_R s) h(s) Q(s)`` with ``h = w_F w_S / ((s + w_F)(s + w_S))`` and
        ``Q = K_p1/s^2 + sum_j a_j D_j(s)``, the bending terms in partial fractions
        ``D_j = K_j2 + r_j/(s - p_j) + conj(r_j)/(s - conj p_j)`` over the exact poles, so a
        root next to a lightly damped pole keeps its digits and a point costs ``O(modes)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable, rad/s, any shape.
        """
        if self.filter is not None or self.servo is not None:
            raise InputError("the closed-form loop is for the report's first-order blocks")
        p = self.params
        poles, residues, direct = self._bending_fractions
        sv = np.asarray(s, dtype=complex)
        wf, ws = p.filter_break_rad_s, p.servo_break_rad_s
        h = wf * ws / ((sv + wf) * (sv + ws))
        dh = -h * (1.0 / (sv + wf) + 1.0 / (sv + ws))
        ctrl = p.attitude_gain * (1.0 + p.rate_ratio_s * sv)
        dctrl = p.attitude_gain * p.rate_ratio_s
        inv = 1.0 / (sv[..., None] - poles)
        bend = direct + np.einsum("...k,k->...", inv, residues)  # no BLAS: its threads spin
        dbend = -np.einsum("...k,k->...", inv * inv, residues)
        qv = p.control_effectiveness / (sv * sv) + bend
        dqv = -2.0 * p.control_effectiveness / (sv * sv * sv) + dbend
        lv = self.gain * ctrl * h * qv
        dl = self.gain * (dctrl * h * qv + ctrl * dh * qv + ctrl * h * dqv)
        return np.asarray(lv), np.asarray(dl)

    @cached_property
    def _bending_poles(self) -> ComplexArray:
        """Upper-half-plane poles ``-zeta w + j w sqrt(1 - zeta^2)`` of the bending modes."""
        w, z = np.asarray(self.params.omega_rad_s), np.asarray(self.params.damping_ratio)
        return np.asarray(-z * w + 1j * w * np.sqrt(np.maximum(1.0 - z * z, 0.0)))

    @cached_property
    def _bending_fractions(self) -> tuple[ComplexArray, ComplexArray, float]:
        """Poles ``p_j, conj p_j``, residues ``a_j r_j`` and the direct term ``sum a_j K_j2``."""
        p = self.params
        pole = self._bending_poles
        k1, k2 = np.asarray(p.force_coefficients), np.asarray(p.inertia_coefficients)
        aj = np.asarray(self.error_coefficients)
        res = aj * (k1 + k2 * pole * pole) / (pole - np.conj(pole))
        return (
            np.concatenate([pole, np.conj(pole)]),
            np.concatenate([res, np.conj(res)]),
            float(np.sum(aj * k2)),
        )

    def bending_damping_estimate(self) -> FloatArray:
        """First-order real parts of the bending roots (theory §11.4), rad/s, per mode.

        ``Re s_j ~ -zeta_j w_j + a_j N_j w_j Im T0(j w_j) / (2 K_p1)`` with
        ``N_j = K_j1 - K_j2 w_j^2`` and ``T0`` the rigid loop's complementary
        sensitivity: positive ``a_j`` adds damping when ``Im T0 < 0``.
        """
        rigid = self.with_(error_coefficients=(0.0,) * self.params.n_modes)
        p = self.params
        w = np.asarray(p.omega_rad_s)
        l0 = rigid.response(w)
        t0 = l0 / (1.0 + l0)
        n_j = np.asarray(p.force_coefficients) - np.asarray(p.inertia_coefficients) * w**2
        a = np.asarray(self.error_coefficients)
        zeta = np.asarray(p.damping_ratio)
        return np.asarray(-zeta * w + a * n_j * w * t0.imag / (2.0 * p.control_effectiveness))

    def stability_thresholds(self) -> FloatArray:
        """First-order ``a_j`` below which mode ``j`` is unstable (theory §11.4), per mode."""
        p = self.params
        w = np.asarray(p.omega_rad_s)
        rigid = self.with_(error_coefficients=(0.0,) * p.n_modes)
        l0 = rigid.response(w)
        t0 = l0 / (1.0 + l0)
        n_j = np.asarray(p.force_coefficients) - np.asarray(p.inertia_coefficients) * w**2
        zeta = np.asarray(p.damping_ratio)
        return np.asarray(2.0 * zeta * p.control_effectiveness / (n_j * t0.imag))

    def rigid_body_mode(self) -> tuple[float, float]:
        """Natural frequency (rad/s) and damping ratio of the closed-loop rigid-body pair."""
        rigid = self.with_(error_coefficients=(0.0,) * self.params.n_modes)
        a, b, c = rigid._abc
        keep = list(range(len(self.state_names) - 2 * self.params.n_modes))
        ev = np.linalg.eigvals((a - np.outer(b, c))[np.ix_(keep, keep)])
        osc = ev[ev.imag > 1e-9]
        if not osc.size:
            raise InputError("the rigid-body loop has no oscillatory pair at this gain")
        r = osc[np.argmin(np.abs(osc))]
        wn = float(abs(r))
        return wn, float(-r.real / wn)

    def _summary(self) -> str:
        stable = "stable" if self.is_stable() else "UNSTABLE"
        a = ", ".join(f"{v:.3g}" for v in self.error_coefficients)
        return (
            f"{len(self.state_names)} states, {self.params.n_modes} bending modes, "
            f"gain x = {self.gain:g}, a = ({a}); closed loop {stable}"
        )

    def _row(self) -> dict[str, Any]:
        return {
            "states": len(self.state_names),
            "modes": self.params.n_modes,
            "gain": float(self.gain),
            "stable": self.is_stable(),
        }

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: the parameters, the gain and whether the closed loop is stable."""
        return {
            "parameters": self.params.to_dict(),
            "error_coefficients": [float(v) for v in self.error_coefficients],
            "gain": float(self.gain),
            "stable": self.is_stable(),
            "closed_loop_poles": [[p.real, p.imag] for p in self.closed_loop_poles().tolist()],
        }
