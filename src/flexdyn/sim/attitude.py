"""Nonlinear, sampled-data simulation of the flexible spacecraft's pitch attitude loop (Garg 1979, §5).

Plant: rigid hub plus ``N`` unconstrained modes of the exact modal expansion
(``theta = theta_r + sum q_n``, ``theta_r'' = T/I``,
``q_n'' + 2 z_n w_n q_n' + w_n^2 q_n = k_n T / I``); the tip acceleration from the
gains ``d_n = k_n (theta + alpha(y))/theta``. The torque is piecewise constant
between *events* (sample instants, pulse-width edges, thruster edges); across
each event interval the linear plant is advanced exactly, ``x+ = e^{A h} x +
Gamma(h) T``, with the matrix exponentials computed once per distinct interval
length and cached. Nothing steps at the fastest mode and no event is missed.

Controller, at its own sampling period: Earth sensor with delay (whole
samples plus a linear interpolation for a fractional part) and noise; the
lead-lag ACEA by the bilinear transform; the accelerometer through a discrete
Butterworth, the ground-loop delay (whole samples) and the gain ``Kbar``; the
pulse-width modulator (quantised widths, minimum pulse, saturation) driving
the wheel (torque and momentum limits).
"""

from __future__ import annotations

import csv
import io
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from flexdyn.control.attitude import AttitudeParameters
from flexdyn.control.filters import Butterworth, DiscreteFilter
from flexdyn.display import Displayable
from flexdyn.exceptions import ConvergenceError, InputError
from flexdyn.structures.membrane import MembraneArray
from flexdyn.structures.spacecraft import Spacecraft

__all__ = ["ModalPlant", "SimulationResult", "SimulationSettings", "simulate"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ModalPlant:
    """The truncated modal model the simulation integrates (SI).

    Attributes
    ----------
    inertia_kg_m2 : float
        Rigid inertia ``I``.
    omega_rad_s, gain_k, gain_d, damping_ratio : ndarray, shape (N,)
        U-mode frequencies, attitude gains ``k_n``, tip-acceleration gains ``d_n``, modal damping.
    accel_x_m : float
        Chordwise position of the accelerometer (``A = -x (theta + alpha)''``).
    gain_d_rate : ndarray, shape (N,), optional
        The damped part of the acceleration expansion (zero without damping): the
        accelerometer's ``R(y, s)/I_e(s) = (1/I) [1 + sum (d_n s^2 + e_n s)/D_n(s)]``,
        ``D_n = s^2 + 2 zeta_n w_n s + w_n^2``, whose ``d_n, e_n`` come from the complex
        residue at the damped root (see :meth:`from_spacecraft`).
    attitude_gains : ndarray, shape (2, N), optional
        ``(a_n, b_n)`` of the attitude expansion
        ``theta/T = 1/(I s^2) + sum (a_n s + b_n)/(I D_n)`` from the complex residues of
        ``1/I_e`` (``a_n = 0``, ``b_n = k_n`` without damping, the default).
    omitted_error : float
        Largest relative error of the truncated ``theta/T`` against the exact one up to
        ``omitted_band_rad_s`` (points within 2 % of a resonance excluded).
    omitted_band_rad_s : float
    """

    inertia_kg_m2: float
    omega_rad_s: FloatArray
    gain_k: FloatArray
    gain_d: FloatArray
    damping_ratio: FloatArray
    accel_x_m: float
    omitted_error: float = float("nan")
    omitted_band_rad_s: float = float("nan")
    gain_d_rate: FloatArray | None = None
    attitude_gains: FloatArray | None = None

    @classmethod
    def from_spacecraft(
        cls,
        sc: Spacecraft,
        n_modes: int,
        *,
        accel_xy_m: tuple[float, float],
        damping_ratio: float | None = None,
        band_rad_s: float | None = None,
    ) -> ModalPlant:
        """The first ``n_modes`` U-modes of an exact spacecraft model (gains by residues)."""
        if n_modes < 1:
            raise InputError("the simulation needs at least one flexible mode")
        u = sc.modes("unconstrained", n=n_modes + 1)
        arr = sc.appendages[0][0]
        if not isinstance(arr, MembraneArray):
            raise InputError("the simulation needs a membrane array")
        i_tot = sc.rigid_inertia_kg_m2
        x, y = accel_xy_m
        w = u.omega_rad_s[:n_modes]
        k = u.gains[:n_modes]
        zeta = (
            u.damping_ratio[:n_modes]
            if damping_ratio is None
            else np.full(n_modes, float(damping_ratio))
        )
        # the accelerometer sees R(y, s)/I_e(s), meromorphic with poles at the damped U-modes
        # p_n; its expansion (R/I_e - 1/I)/s = sum c_n/(s - p_n) + conj, with the complex
        # c_n = I R(y, p_n) Res(1/I_e, p_n)/p_n, gives per mode (d s^2 + e s)/D_n with
        # d = 2 Re c_n, e = -2 Re(c_n conj p_n). R is taken at the damped root: a C-mode
        # lies close to each U-mode, so R(y, j w_n) (the undamped value) would be far off.
        p = u.roots[:n_modes]
        c_n = i_tot * arr.absolute_rotation(y, p) * sc.residues("unconstrained", p) / p
        gain_d = np.asarray(2 * c_n.real, dtype=float)
        gain_e = np.asarray(-2 * (c_n * np.conj(p)).real, dtype=float)
        # attitude: (1/I_e - 1/I)/s^2 = sum rho_n/(s - p_n) + conj, rho_n = Res(1/I_e)/p_n^2
        rho = sc.residues("unconstrained", p) / p**2
        att = np.vstack([i_tot * 2 * rho.real, -i_tot * 2 * (rho * np.conj(p)).real])
        if sc.undamped:  # exactly real: d_n = k_n R(y, j w_n), e_n = 0; a_n = 0, b_n = k_n
            gain_d = np.asarray(k * arr.absolute_rotation(y, 1j * w).real, dtype=float)
            gain_e = np.zeros(n_modes)
            att = np.vstack([np.zeros(n_modes), k])
        band = float(
            band_rad_s if band_rad_s is not None else 0.5 * (w[-1] + u.omega_rad_s[n_modes])
        )
        plant = cls(
            i_tot,
            w,
            k,
            gain_d,
            np.asarray(zeta, dtype=float),
            float(x),
            gain_d_rate=gain_e,
            attitude_gains=np.asarray(att, dtype=float),
        )
        grid = np.linspace(1e-3, band, 4000)
        res = np.concatenate([u.omega_rad_s, sc.modes("constrained", n=n_modes + 1).omega_rad_s])
        far = np.all(np.abs(grid[:, None] / res[None, :] - 1) > 0.02, axis=1)
        sj = np.asarray(1j * grid[far], dtype=np.complex128)
        err = float(np.max(np.abs(plant.attitude(sj) / sc.attitude(sj) - 1)))
        return replace(plant, omitted_error=err, omitted_band_rad_s=band)

    @property
    def n_modes(self) -> int:
        """Number of flexible modes."""
        return int(self.omega_rad_s.size)

    def attitude(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Truncated ``theta/T``."""
        w, z = self.omega_rad_s, self.damping_ratio
        a, b = self._attitude_gains()
        den = s[None] ** 2 + 2 * z[:, None] * w[:, None] * s[None] + w[:, None] ** 2
        modal = np.sum((a[:, None] * s[None] + b[:, None]) / den, axis=0)
        return np.asarray((1 / s**2 + modal) / self.inertia_kg_m2)

    def _attitude_gains(self) -> tuple[FloatArray, FloatArray]:
        if self.attitude_gains is None:
            return np.zeros(self.n_modes), self.gain_k
        return self.attitude_gains[0], self.attitude_gains[1]

    def acceleration(self, s: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Truncated accelerometer response ``A/T = -x R(y, s)/I_e(s)``, (m/s^2)/(N m)."""
        w, z = self.omega_rad_s, self.damping_ratio
        e = self._rate_gains()
        den = s[None] ** 2 + 2 * z[:, None] * w[:, None] * s[None] + w[:, None] ** 2
        modal = np.sum((self.gain_d[:, None] * s[None] ** 2 + e[:, None] * s[None]) / den, axis=0)
        return np.asarray(-self.accel_x_m * (1 + modal) / self.inertia_kg_m2)

    def _rate_gains(self) -> FloatArray:
        return np.zeros(self.n_modes) if self.gain_d_rate is None else self.gain_d_rate

    def matrices(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """``A, B`` (torque input) and output rows ``C`` for ``[theta, A_tip]`` with feed-through ``D``."""
        n = 2 + 2 * self.n_modes
        a = np.zeros((n, n))
        b = np.zeros(n)
        c = np.zeros((2, n))
        i = self.inertia_kg_m2
        a[0, 1] = 1.0
        b[1] = 1.0 / i
        c[0, 0] = 1.0
        for j in range(self.n_modes):  # block-diagonal modal form, one 2x2 block per mode
            r = 2 + 2 * j
            w, z = self.omega_rad_s[j], self.damping_ratio[j]
            a[r, r + 1] = 1.0
            a[r + 1, r] = -(w**2)
            a[r + 1, r + 1] = -2 * z * w
            b[r + 1] = self.gain_k[j] / i
            a_j, b_j = (g[j] for g in self._attitude_gains())
            c[0, r] = b_j / self.gain_k[j]
            c[0, r + 1] = a_j / self.gain_k[j]
            # (d s^2 + e s)/D = d - ((2 zeta w d - e) s + d w^2)/D, and Q_j/T = (k_j/I)/D
            dj, ej, kj = self.gain_d[j], self._rate_gains()[j], self.gain_k[j]
            c[1, r] = self.accel_x_m * dj * w**2 / kj
            c[1, r + 1] = self.accel_x_m * (2 * z * w * dj - ej) / kj
        d = np.array([0.0, -self.accel_x_m * (1 + self.gain_d.sum()) / i])
        return a, b, c, d


@dataclass(frozen=True)
class SimulationSettings:
    """Everything the simulation needs besides the plant and the loop blocks (SI).

    Attributes
    ----------
    duration_s, sample_s : float
    ground_gain_bits_per_mg : float
        ``Kbar``: accelerometer feedback, bits per milli-g (0: no inner loop).
    ground_delay_s : float
        Ground-loop delay ``T`` (whole samples).
    g_milli_m_s2 : float
        One milli-g, m/s^2.
    filter_order, filter_tau_s : int, float
        Accelerometer anti-aliasing Butterworth.
    filter_method : str
    pwm_levels : int or None
        Pulse-width quantisation levels per sample (None: continuous widths).
    min_pulse_s : float
        Pulses shorter than this are dropped.
    pwm_average : bool
        Replace the pulses by their average torque held over the sample (linear limit).
    wheel_torque_max_nm, wheel_momentum_max_nms : float
    sensor_noise_rad : float
        Standard deviation of the Earth-sensor noise (rad), seeded.
    seed : int
    thruster_torque_nm, pulse_width_s, n_pulses, pulse_start_s, pulse_spacing_s : float, int
        Excitation: ``n_pulses`` thruster pulses on the hub (spacing default: first U-mode period).
    initial_attitude_rad : float
    """

    duration_s: float = 600.0
    sample_s: float = 0.25
    ground_gain_bits_per_mg: float = 0.0
    ground_delay_s: float = 0.0
    g_milli_m_s2: float = 0.00980665
    filter_order: int = 2
    filter_tau_s: float = 0.2
    filter_method: str = "bilinear"
    pwm_levels: int | None = 127
    min_pulse_s: float = 0.0
    pwm_average: bool = False
    wheel_torque_max_nm: float = math.inf
    wheel_momentum_max_nms: float = math.inf
    sensor_noise_rad: float = 0.0
    seed: int = 0
    thruster_torque_nm: float = 0.677909
    pulse_width_s: float = 0.3
    n_pulses: int = 4
    pulse_start_s: float = 1.0
    pulse_spacing_s: float | None = None
    initial_attitude_rad: float = 0.0

    #: Most samples one run may hold (its histories take about 100 bytes a sample).
    MAX_SAMPLES: ClassVar[int] = 20_000_000

    def __post_init__(self) -> None:
        finite_fields = (
            "duration_s",
            "sample_s",
            "ground_gain_bits_per_mg",
            "ground_delay_s",
            "g_milli_m_s2",
            "filter_tau_s",
            "min_pulse_s",
            "sensor_noise_rad",
            "thruster_torque_nm",
            "pulse_width_s",
            "pulse_start_s",
            "initial_attitude_rad",
        )
        for name in finite_fields:
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v)):
                raise InputError(f"simulation {name} = {v!r}: must be a finite number")
        if not (self.duration_s > 0 and self.sample_s > 0):
            raise InputError("simulation duration and sample period must be positive")
        for name in ("ground_delay_s", "filter_tau_s", "min_pulse_s", "pulse_width_s"):
            if getattr(self, name) < 0:
                raise InputError(f"simulation {name} = {getattr(self, name)}: must be >= 0")
        n = self.duration_s / self.sample_s
        if n > self.MAX_SAMPLES:
            raise InputError(
                f"{self.duration_s:g} s at {self.sample_s:g} s is {n:.3g} samples "
                f"(about {n * 100 / 2**30:.3g} GiB of histories); at most {self.MAX_SAMPLES:,}"
            )
        if n < 8:
            raise InputError(
                f"simulation duration {self.duration_s!r} s: shorter than 8 samples of "
                f"{self.sample_s:g} s"
            )
        if self.ground_delay_s > self.duration_s:
            raise InputError(
                f"ground delay {self.ground_delay_s:g} s is longer than the simulation duration "
                f"({self.duration_s!r} s)"
            )
        if self.pwm_levels is not None and not 1 <= self.pwm_levels <= 10**6:
            raise InputError(f"pwm_levels = {self.pwm_levels}: must be from 1 to 10^6")
        if not 0 <= self.n_pulses <= 10_000:
            raise InputError(f"n_pulses = {self.n_pulses}: must be from 0 to 10,000")


@dataclass(frozen=True, eq=False, repr=False)
class SimulationResult(Displayable):
    """Sampled histories of a run (one row per controller sample).

    Attributes
    ----------
    t_s, theta_rad, accel_m_s2, command_bits, torque_nm, wheel_momentum_nms : ndarray, shape (n,)
        ``torque_nm`` is the wheel torque averaged over the sample that starts at ``t``.
    modal : ndarray, shape (n, N)
        Modal coordinates ``q_n``.
    saturated : ndarray of bool, shape (n,)
        The modulator (or the wheel) saturated during that sample.
    sample_s : float
    excitation_end_s : float
    plant : ModalPlant
    """

    t_s: FloatArray
    theta_rad: FloatArray
    accel_m_s2: FloatArray
    command_bits: FloatArray
    torque_nm: FloatArray
    wheel_momentum_nms: FloatArray
    modal: FloatArray
    saturated: NDArray[np.bool_]
    sample_s: float
    excitation_end_s: float
    plant: ModalPlant = field(repr=False)

    @property
    def saturation_time_s(self) -> float:
        """Time spent in saturation, s."""
        return float(self.saturated.sum() * self.sample_s)

    def to_csv(self) -> str:
        """All histories as CSV text (one row per sample)."""
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow(
            [
                "t_s",
                "theta_rad",
                "accel_m_s2",
                "command_bits",
                "torque_nm",
                "wheel_momentum_nms",
                "saturated",
                *[f"q{j + 1}" for j in range(self.modal.shape[1])],
            ]
        )
        for k in range(self.t_s.size):
            w.writerow(
                [
                    repr(float(self.t_s[k])),
                    repr(float(self.theta_rad[k])),
                    repr(float(self.accel_m_s2[k])),
                    repr(float(self.command_bits[k])),
                    repr(float(self.torque_nm[k])),
                    repr(float(self.wheel_momentum_nms[k])),
                    int(self.saturated[k]),
                    *[repr(float(v)) for v in self.modal[k]],
                ]
            )
        return out.getvalue()

    def _summary(self) -> str:
        return (
            f"{self.t_s[-1] - self.t_s[0]:.6g} s at {self.sample_s:g} s samples,"
            f" peak |theta| {np.max(np.abs(self.theta_rad)):.4g} rad,"
            f" saturated {self.saturation_time_s:.4g} s"
        )

    def _table(self) -> dict[str, object]:
        table: dict[str, object] = {
            "t_s": self.t_s,
            "theta_rad": self.theta_rad,
            "command_bits": self.command_bits,
            "torque_nm": self.torque_nm,
            "wheel_momentum_nms": self.wheel_momentum_nms,
            "saturated": self.saturated,
        }
        modal = np.asarray(self.modal).reshape(self.t_s.size, -1)
        for j in range(modal.shape[1]):
            table[f"q_{j + 1}"] = modal[:, j]
        return table


def _acea(params: AttitudeParameters, dt: float) -> tuple[float, float, float]:
    """Bilinear ``E(z) = (b0 + b1 z^-1)/(1 + a1 z^-1)`` of ``K_E (tau s + 1)/(tau s + n)``."""
    c = 2.0 / dt
    tau, n, ke = params.acea_tau_s, params.acea_ratio, params.acea_gain
    den0 = tau * c + n
    return ke * (tau * c + 1) / den0, ke * (1 - tau * c) / den0, (n - tau * c) / den0


def simulate(
    plant: ModalPlant,
    params: AttitudeParameters,
    settings: SimulationSettings,
    *,
    progress: Callable[[int, int], None] | None = None,
) -> SimulationResult:
    """Run the sampled-data loop (see the module docstring).

    Parameters
    ----------
    plant : ModalPlant
    params : AttitudeParameters
    settings : SimulationSettings
    progress : callable, optional
        Called as ``progress(done, total)`` every few hundred samples.

    Returns
    -------
    SimulationResult
    """
    dt = settings.sample_s
    if not (dt > 0 and settings.duration_s > dt):
        raise InputError("need sample_s > 0 and duration_s longer than one sample")
    n_samples = round(settings.duration_s / dt)
    a, b, c, d = plant.matrices()
    nx = a.shape[0]
    aug = np.zeros((nx + 1, nx + 1))
    aug[:nx, :nx] = a
    aug[:nx, nx] = b

    @lru_cache(maxsize=4096)
    def step(h_rounded: float) -> tuple[FloatArray, FloatArray]:
        e = expm(aug * h_rounded)
        return e[:nx, :nx], e[:nx, nx]

    def advance(x: FloatArray, torque: float, h: float) -> FloatArray:
        if h <= 0:
            return x
        phi, gam = step(round(h, 12))
        return phi @ x + gam * torque

    # thruster schedule
    spacing = settings.pulse_spacing_s or (2 * math.pi / float(plant.omega_rad_s[0]))
    pulses = [
        (
            settings.pulse_start_s + i * spacing,
            settings.pulse_start_s + i * spacing + settings.pulse_width_s,
        )
        for i in range(settings.n_pulses)
    ]
    excitation_end = max((p[1] for p in pulses), default=0.0)

    def thruster(t0: float, t1: float) -> list[tuple[float, float]]:
        """Breakpoints in [t0, t1) with the thruster torque on each piece."""
        if t0 >= excitation_end or all(t1 <= p0 or t0 >= p1 for p0, p1 in pulses):
            return [(t1 - t0, 0.0)]  # the usual case: no thruster edge or pulse in this piece
        cuts = {t0, t1}
        for p0, p1 in pulses:
            for tt in (p0, p1):
                if t0 < tt < t1:
                    cuts.add(tt)
        pts = sorted(cuts)
        out = []
        for u0, u1 in itertools.pairwise(pts):
            mid = 0.5 * (u0 + u1)
            on = any(p0 <= mid < p1 for p0, p1 in pulses)
            out.append((u1 - u0, settings.thruster_torque_nm if on else 0.0))
        return out

    b0, b1, a1 = _acea(params, dt)
    filt: DiscreteFilter = Butterworth.from_time_constant(
        settings.filter_order, settings.filter_tau_s
    ).discrete(dt, settings.filter_method)  # type: ignore[arg-type]
    sos = filt.sos
    zf = np.zeros((sos.shape[0], 2))
    n_delay_t = round(settings.ground_delay_s / dt)
    if abs(n_delay_t * dt - settings.ground_delay_s) > 1e-9:
        raise InputError(
            f"the ground delay {settings.ground_delay_s} s must be a whole number of samples of {dt} s"
        )
    sens_whole = math.floor(params.sensor_delay_s / dt + 1e-12)
    sens_frac = params.sensor_delay_s / dt - sens_whole
    rng = np.random.default_rng(settings.seed)
    volt_max = params.pwm_gain_v_per_bit * params.pwm_max_bits

    x = np.zeros(nx)
    x[0] = settings.initial_attitude_rad
    hist_theta = np.zeros(n_samples)
    hist_acc = np.zeros(n_samples)
    hist_u = np.zeros(n_samples)
    hist_tq = np.zeros(n_samples)
    hist_h = np.zeros(n_samples)
    hist_q = np.zeros((n_samples, plant.n_modes))
    sat = np.zeros(n_samples, dtype=bool)
    acc_buffer = np.zeros(n_delay_t + 1)
    theta_buffer = np.zeros(sens_whole + 2)
    e_prev = 0.0
    y_prev = 0.0
    torque_prev = 0.0
    h_wheel = 0.0
    for k in range(n_samples):  # the controller is sequential by nature: one sample at a time
        t = k * dt
        if not np.all(np.abs(x) < 1e100):  # an explosively unstable loop: say so, do not overflow
            raise ConvergenceError(
                f"the simulated loop diverged at t = {t:g} s (states beyond 1e100): its linear "
                "part is violently unstable; lower the inner-loop gain or change the delay"
            )
        y_out = c @ x
        theta = float(y_out[0])
        acc = float(y_out[1] + d[1] * torque_prev)  # sampled just before the new torque
        hist_theta[k], hist_acc[k] = theta, acc
        hist_q[k] = x[2::2]
        theta_buffer[1:] = theta_buffer[:-1]
        theta_buffer[0] = theta
        delayed = (1 - sens_frac) * theta_buffer[sens_whole] + sens_frac * theta_buffer[
            sens_whole + 1
        ]
        meas = params.sensor_gain * (delayed + settings.sensor_noise_rad * rng.standard_normal())
        err = -meas
        y = b0 * err + b1 * e_prev - a1 * y_prev
        e_prev, y_prev = err, y
        acc_f, zf = _sosfilt_step(sos, zf, acc / settings.g_milli_m_s2)
        acc_buffer[1:] = acc_buffer[:-1]
        acc_buffer[0] = acc_f
        u = y + settings.ground_gain_bits_per_mg * acc_buffer[n_delay_t]
        hist_u[k] = u
        saturated = abs(u) > params.pwm_max_bits
        u_sat = min(max(u, -params.pwm_max_bits), params.pwm_max_bits)
        # modulator -> wheel torque pieces over this sample
        if settings.pwm_average:
            pieces = [(dt, params.wheel_gain_nm_per_v * params.pwm_gain_v_per_bit * u_sat)]
        else:
            width = abs(u_sat) / params.pwm_max_bits * dt
            if settings.pwm_levels:
                width = round(width / dt * settings.pwm_levels) * dt / settings.pwm_levels
            if width < settings.min_pulse_s:
                width = 0.0
            tq = math.copysign(params.wheel_gain_nm_per_v * volt_max, u_sat)
            pieces = [(width, tq), (dt - width, 0.0)]
        tq_sum = 0.0
        for h_piece, wheel_tq in pieces:
            if h_piece <= 0:
                continue
            wheel_tq = float(
                np.clip(wheel_tq, -settings.wheel_torque_max_nm, settings.wheel_torque_max_nm)
            )
            if abs(wheel_tq) < abs(float(np.clip(wheel_tq, -np.inf, np.inf))) - 1e-15:
                saturated = True
            if abs(h_wheel - wheel_tq * h_piece) > settings.wheel_momentum_max_nms:
                wheel_tq, saturated = 0.0, True  # wheel at its speed limit
            h_wheel -= wheel_tq * h_piece
            tq_sum += wheel_tq * h_piece
            t_local = t
            for h_sub, thr in thruster(
                t_local, t_local + h_piece
            ):  # thruster edges inside the piece
                x = advance(x, wheel_tq + thr, h_sub)
                torque_prev = wheel_tq + thr
            t += h_piece
        hist_tq[k] = tq_sum / dt
        hist_h[k] = h_wheel
        sat[k] = saturated
        if progress is not None and k % 500 == 0:
            progress(k, n_samples)
    return SimulationResult(
        t_s=np.asarray(dt * np.arange(n_samples), dtype=float),
        theta_rad=hist_theta,
        accel_m_s2=hist_acc,
        command_bits=hist_u,
        torque_nm=hist_tq,
        wheel_momentum_nms=hist_h,
        modal=hist_q,
        saturated=sat,
        sample_s=dt,
        excitation_end_s=excitation_end,
        plant=plant,
    )


def _sosfilt_step(sos: FloatArray, zi: FloatArray, x: float) -> tuple[float, FloatArray]:
    """One sample through cascaded biquads (transposed direct form II), state ``(n_sections, 2)``."""
    z = zi.copy()
    y = x
    for i in range(sos.shape[0]):  # a handful of sections
        b0, b1, b2, _, a1, a2 = sos[i]
        out = b0 * y + z[i, 0]
        z[i, 0] = b1 * y - a1 * out + z[i, 1]
        z[i, 1] = b2 * y - a2 * out
        y = out
    return y, z
