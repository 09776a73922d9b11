"""The launch-vehicle plant against an independent symbolic derivation and its closed forms.

``symbolic_matrices`` writes the bodies' positions exactly (rotations by sin and
cos, the engine as a second body on its gimbal, each slosh mass on its rod),
the kinetic and potential energies in the frame that accelerates with the
vehicle, the virtual work of thrust and aerodynamic forces, and lets sympy form
Lagrange's equations and linearise them. Nothing is shared with
``flexdyn.control.launch.plant`` but the meaning of the parameters.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexdyn import InputError, ModalModel, PitchLoop, load_vehicle
from flexdyn.control.launch.plant import (
    Aerodynamics,
    FrozenPoint,
    GimballedEngine,
    LaunchPlant,
    LaunchSensor,
    SloshTank,
)

sp = pytest.importorskip("sympy")


def symbolic_matrices(p: dict[str, float], n_modes: int, n_tanks: int) -> dict[str, np.ndarray]:
    """M, C, K, b0, b2 of the linearised equations, from the energies (numbers substituted)."""
    t = sp.symbols("t")
    fn = sp.Function
    w, th = fn("w")(t), fn("th")(t)
    eta = [fn(f"eta{j}")(t) for j in range(n_modes)]
    psi = [fn(f"psi{k}")(t) for k in range(n_tanks)]
    dl = fn("delta")(t)
    q = [w, th, *eta, *psi]
    S = {k: sp.nsimplify(v, rational=True) if False else sp.Float(v, 30) for k, v in p.items()}
    mk = [S[f"m_k{k}"] for k in range(n_tanks)]
    a = (S["T"] - S["A"]) / (S["m"] + sum(mk))

    def body(r, e):  # a structural point: station r from the centre of mass, lateral offset e
        return sp.Matrix([r * sp.cos(th) + e * sp.sin(th), w - r * sp.sin(th) + e * sp.cos(th)])

    def bend(key):
        return sum(S[f"{key}{j}"] * eta[j] for j in range(n_modes))

    kin = S["m"] / 2 * w.diff(t) ** 2 + S["I"] / 2 * th.diff(t) ** 2
    kin += sum(S[f"M{j}"] / 2 * eta[j].diff(t) ** 2 for j in range(n_modes))
    pot = sum(S[f"M{j}"] * S[f"om{j}"] ** 2 / 2 * eta[j] ** 2 for j in range(n_modes))
    # the engine: a second body hinged at the gimbal; the locked vehicle's energies hold it
    # locked, so add its full energies and take away its locked ones
    gimbal = body(-S["lc"], bend("phig"))
    for sign, d in ((1, dl), (-1, 0)):
        beta = th + bend("sigg") - d
        cm = gimbal + S["lR"] * sp.Matrix([-sp.cos(beta), sp.sin(beta)])
        kin += sign * (S["mR"] / 2 * cm[1].diff(t) ** 2 + S["IR"] / 2 * beta.diff(t) ** 2)
        pot += sign * S["mR"] * a * cm[0]
    for k in range(n_tanks):  # slosh pendulums, hanging aft of their hinges
        hinge = body(S[f"rh{k}"], bend(f"phih{k}_"))
        mass = hinge + S[f"L{k}"] * sp.Matrix([-sp.cos(psi[k]), sp.sin(psi[k])])
        kin += mk[k] / 2 * mass[1].diff(t) ** 2
        pot += mk[k] * a * mass[0]
    beta = th + bend("sigg") - dl
    forces = [(S["T"] * sp.Matrix([sp.cos(beta), -sp.sin(beta)]), gimbal)]
    alpha = th + w.diff(t) / S["V"]
    normal = -S["Na"] * alpha * sp.Matrix([sp.sin(th), sp.cos(th)])
    forces.append((normal, body(S["rcp"], bend("phicp"))))
    forces.append((-S["A"] * sp.Matrix([sp.cos(th), -sp.sin(th)]), body(0, 0)))
    lag = kin - pot
    eqs = []
    for qi in q:
        gen = sum((f.T * r.diff(qi))[0] for f, r in forces)
        eqs.append(lag.diff(qi.diff(t)).diff(t) - lag.diff(qi) - gen)
    # linearise: every coordinate and derivative a symbol, Jacobians at zero
    names = [
        "w",
        "th",
        *[f"eta{j}" for j in range(n_modes)],
        *[f"psi{k}" for k in range(n_tanks)],
        "delta",
    ]
    funcs = [*q, dl]
    sub = {}
    sym = {}
    for name, f in zip(names, funcs, strict=True):
        for order in (2, 1, 0):
            s = sp.Symbol(f"{name}_{order}")
            sym[(name, order)] = s
            sub[f.diff(t, order) if order else f] = s
    # xreplace, not subs: the same exact swap of each node (a derivative before its function),
    # without subs' pattern matching (half the derivation's time)
    lin = [e.xreplace(sub) for e in eqs]
    zero = {s: 0 for s in sym.values()}

    def jac(order, of):
        return np.array(
            [[float(sp.diff(e, sym[(nm, order)]).xreplace(zero)) for nm in of] for e in lin],
            dtype=float,
        )

    coords = names[:-1]
    return {
        "M": jac(2, coords),
        "C": jac(1, coords),
        "K": jac(0, coords),
        "b0": -jac(0, ["delta"])[:, 0],
        "b2": -jac(2, ["delta"])[:, 0],
        "b1": -jac(1, ["delta"])[:, 0],
    }


_SYMBOLIC: dict[int, dict[str, np.ndarray]] = {}


def _symbolic(seed: int, p: dict[str, float]) -> dict[str, np.ndarray]:
    """``symbolic_matrices(p, 2, 2)`` of ``random_point(seed)``, derived once per seed."""
    if seed not in _SYMBOLIC:
        _SYMBOLIC[seed] = symbolic_matrices(p, 2, 2)
    return _SYMBOLIC[seed]


def random_point(rng: np.random.Generator, n_modes: int = 2, n_tanks: int = 2):
    """A FrozenPoint with random numbers, and the same numbers for the symbolic model."""
    x_g, x_cg, x_cp = 0.0, rng.uniform(20, 40), rng.uniform(45, 70)
    hinges = np.sort(rng.uniform(x_cg - 10, x_cg + 25, n_tanks))
    stations = np.array([x_g, *hinges, x_cp])
    phi = rng.normal(size=(stations.size, n_modes))
    sig = rng.normal(size=(stations.size, n_modes)) * 0.1
    om = np.sort(rng.uniform(5, 40, n_modes))
    gm = rng.uniform(1e3, 1e4, n_modes)
    modes = ModalModel.from_arrays(
        stations,
        shapes=phi,
        slopes=sig,
        omega_rad_s=om,
        generalized_mass_kg=gm,
        damping_ratio=rng.uniform(0.0, 0.02, n_modes),
    )
    eng = GimballedEngine(
        thrust_n=rng.uniform(2e6, 5e6),
        gimbal_station_m=x_g,
        mass_kg=rng.uniform(2e3, 8e3),
        cg_aft_of_gimbal_m=rng.uniform(0.5, 2.0),
        inertia_kg_m2=rng.uniform(5e3, 3e4),
    )
    aero = Aerodynamics(
        normal_force_n_per_rad=rng.uniform(1e5, 1e6),
        center_of_pressure_m=x_cp,
        velocity_m_s=rng.uniform(200, 900),
        axial_force_n=rng.uniform(1e4, 2e5),
    )
    tanks = tuple(
        SloshTank(rng.uniform(1e3, 5e3), float(h), rng.uniform(0.5, 3.0), rng.uniform(0, 0.05))
        for h in hinges
    )
    point = FrozenPoint(
        time_s=60.0,
        mass_kg=rng.uniform(1e5, 3e5),
        inertia_kg_m2=rng.uniform(1e7, 5e7),
        cg_station_m=x_cg,
        engine=eng,
        modes=modes,
        aero=aero,
        slosh=tanks,
    )
    p = {
        "m": point.mass_kg,
        "I": point.inertia_kg_m2,
        "T": eng.thrust_n,
        "A": aero.axial_force_n,
        "Na": aero.normal_force_n_per_rad,
        "V": aero.velocity_m_s,
        "lc": x_cg - x_g,
        "mR": eng.mass_kg,
        "lR": eng.cg_aft_of_gimbal_m,
        "IR": eng.inertia_kg_m2,
        "rcp": x_cp - x_cg,
    }
    for j in range(n_modes):
        p[f"M{j}"], p[f"om{j}"] = gm[j], om[j]
        p[f"phig{j}"], p[f"sigg{j}"], p[f"phicp{j}"] = phi[0, j], sig[0, j], phi[-1, j]
    for k, tank in enumerate(tanks):
        p[f"m_k{k}"], p[f"L{k}"], p[f"rh{k}"] = (
            tank.mass_kg,
            tank.length_m,
            tank.hinge_station_m - x_cg,
        )
        for j in range(n_modes):
            p[f"phih{k}_{j}"] = phi[1 + k, j]
    return point, p


# the second random point: a second derivation (a few s of CPU), in make slow
@pytest.mark.parametrize("seed", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_equations_equal_an_independent_lagrange_derivation(seed):
    point, p = random_point(np.random.default_rng(seed))
    ours = LaunchPlant(point).second_order
    theirs = _symbolic(seed, p)
    for key in ("M", "K", "b0", "b2"):
        mine = getattr(ours, key)
        scale = np.abs(theirs[key]).max()
        np.testing.assert_allclose(mine, theirs[key], atol=1e-11 * scale, err_msg=key)
    # damping: the symbolic model has the aerodynamic w'/V term only
    c = ours.C.copy()
    nm = 2
    c[2 : 2 + nm, 2 : 2 + nm] = 0.0  # structural damping of the modes
    c[2 + nm :, 2 + nm :] = 0.0  # slosh damping
    np.testing.assert_allclose(c, theirs["C"], atol=1e-11 * np.abs(theirs["C"]).max())
    assert np.all(theirs["b1"] == 0)


# the second random point: a second derivation (a few s of CPU), in make slow
@pytest.mark.parametrize("seed", [1, pytest.param(2, marks=pytest.mark.slow)])
def test_mode_identification_equals_the_second_derivation_solved_apart(seed):
    """The coupled modes from the symbolic equations by QZ (no inverse of M), each named by the
    flexible coordinate holding most of its kinetic energy (M_ii |q_i|^2)."""
    import scipy.linalg

    from flexdyn.control.launch.identify import coupled_modes

    point, p = random_point(np.random.default_rng(seed))
    theirs = _symbolic(seed, p)
    m, k = theirs["M"], theirs["K"]
    c = theirs["C"].copy()
    for j in range(2):  # structural damping 2 zeta w M of each mode, and each pendulum's
        om, gm, z = (
            point.modes.omega_rad_s[j],
            point.modes.generalized_mass_kg[j],
            point.modes.damping_ratio[j],
        )
        c[2 + j, 2 + j] += 2 * z * om * gm
    for q, tank in enumerate(point.slosh):
        ws = np.sqrt(point.axial_acceleration_m_s2 / tank.length_m)
        c[4 + q, 4 + q] += 2 * tank.damping_ratio * ws * tank.mass_kg * tank.length_m**2
    n = m.shape[0]
    # (s B - A) x = 0 with A = [[0, I], [-K, -C]], B = [[I, 0], [0, M]]: QZ, no M^-1
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-k, -c]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), m]])
    lam, vec = scipy.linalg.eig(a, b)
    up = lam.imag > 1e-6
    lam, q = lam[up], vec[:n, up]
    energy = np.diag(m)[:, None] * np.abs(q) ** 2
    energy /= energy.sum(axis=0)
    coords = ["w", "theta", "eta1", "eta2", "slosh1", "slosh2"]
    names = {"eta1": "b1", "eta2": "b2", "slosh1": "s1", "slosh2": "s2"}
    expect = []
    for col in range(lam.size):  # each oscillatory root: the flexible coordinate it mostly is
        i = 2 + int(np.argmax(energy[2:, col]))
        expect.append((abs(lam[col]), names[coords[i]], energy[i, col]))
    expect.sort()
    flex = {key: (names[key], "bending", 1.0) for key in names}
    so = LaunchPlant(point).second_order
    ours = coupled_modes(so.M, so.C, so.K, list(coords), flex)
    assert [x.name for x in ours] == [e[1] for e in expect]
    np.testing.assert_allclose([x.frequency_rad_s for x in ours], [e[0] for e in expect], rtol=1e-8)
    np.testing.assert_allclose([x.fraction for x in ours], [e[2] for e in expect], atol=1e-8)
    for x in ours:
        assert sum(v for _, v in x.composition) == pytest.approx(1.0)


def test_state_space_equals_the_second_order_form_evaluated_directly():
    import control

    point, _ = random_point(np.random.default_rng(3))
    plant = LaunchPlant(point)
    so = plant.second_order
    actuator = control.tf([40.0**2], [1, 2 * 0.7 * 40, 40.0**2])
    sensors = [
        LaunchSensor("attitude", 10.0),
        LaunchSensor("rate", 30.0),
        LaunchSensor("accel", 50.0),
    ]
    sys = plant.state_space(actuator, sensors)
    for s in (0.3j + 0.1, 2.0j, 11.0j, 0.5 + 30j):
        q = np.linalg.solve(so.M * s**2 + so.C * s + so.K, so.b0 + so.b2 * s**2)
        delta = complex(actuator(s))
        for k, sensor in enumerate(sensors):
            rq, rv, ra = plant.sensor_row(sensor)
            expect = (rq + rv * s + ra * s**2) @ q * delta
            got = complex(sys(s)[k, 0])
            assert got == pytest.approx(expect, rel=1e-9), (sensor.kind, s)


def _rigid(**kw) -> FrozenPoint:
    eng = GimballedEngine(
        thrust_n=3.0e6,
        gimbal_station_m=0.0,
        mass_kg=5.0e3,
        cg_aft_of_gimbal_m=1.2,
        inertia_kg_m2=1.5e4,
    )
    base = dict(time_s=0.0, mass_kg=2.0e5, inertia_kg_m2=3.0e7, cg_station_m=30.0, engine=eng)
    return FrozenPoint(**{**base, **kw})


def test_tail_wags_dog_zeros():
    """theta/delta vanishes at s^2 = -(T l_c + m_R l_R a) / (I_g + m_R l_R l_c), I_g about the gimbal."""
    point = _rigid()
    e = point.engine
    so = LaunchPlant(point).second_order
    a = point.axial_acceleration_m_s2
    assert a == pytest.approx(3.0e6 / 2.0e5)
    lc = 30.0
    w_twd = np.sqrt(
        (e.thrust_n * lc + e.mass_kg * e.cg_aft_of_gimbal_m * a)
        / (e.inertia_about_gimbal_kg_m2 + e.mass_kg * e.cg_aft_of_gimbal_m * lc)
    )
    s = 1j * w_twd
    q = np.linalg.solve(so.M * s**2 + so.C * s + so.K, so.b0 + so.b2 * s**2)
    assert abs(q[1]) < 1e-12 * abs(
        np.linalg.solve(so.M * (2 * s) ** 2 + so.K, so.b0 + so.b2 * (2 * s) ** 2)[1]
    )
    assert 20 < w_twd < 200  # rad/s: tens of rad/s, above the rigid body's bandwidth
    off = LaunchPlant(point, engine_inertia=False).second_order
    assert np.all(off.b2 == 0)


def test_slosh_pendulum_frequency_and_its_spring_mass_twin():
    heavy = dict(mass_kg=1e12, inertia_kg_m2=1e15)
    tank = SloshTank(mass_kg=2.0e3, hinge_station_m=40.0, length_m=1.5)
    point = _rigid(slosh=(tank,), **heavy)
    a = point.axial_acceleration_m_s2
    so = LaunchPlant(point).second_order
    ev = np.linalg.eigvals(np.linalg.solve(so.M, so.K))
    slosh = ev[np.argmin(np.abs(ev - a / 1.5))]
    assert np.sqrt(slosh.real) == pytest.approx(np.sqrt(a / 1.5), rel=1e-8)
    twin = SloshTank.spring_mass(
        mass_kg=2.0e3, station_m=38.5, stiffness_n_m=2.0e3 * a / 1.5, axial_acceleration_m_s2=a
    )
    assert twin.length_m == pytest.approx(1.5) and twin.hinge_station_m == pytest.approx(40.0)


def test_aerodynamic_divergence_when_the_centre_of_pressure_leads():
    aero = Aerodynamics(normal_force_n_per_rad=8e5, center_of_pressure_m=45.0, velocity_m_s=1e9)
    so = LaunchPlant(_rigid(aero=aero)).second_order
    poles = np.linalg.eigvals(
        np.block(
            [
                [np.zeros((2, 2)), np.eye(2)],
                [-np.linalg.solve(so.M, so.K), -np.linalg.solve(so.M, so.C)],
            ]
        )
    )
    expect = np.sqrt(8e5 * 15.0 / 3.0e7)
    assert poles.real.max() == pytest.approx(expect, rel=1e-6)
    behind = Aerodynamics(normal_force_n_per_rad=8e5, center_of_pressure_m=15.0, velocity_m_s=1e9)
    so = LaunchPlant(_rigid(aero=behind)).second_order
    assert so.K[1, 1] > 0  # a centre of pressure aft of the centre of mass: weathercock-stable


def test_tn_d3109_loop_is_the_special_case():
    """from_pitch_loop + the report's filter and servo + K_theta (1 + K_R s) = PitchLoop, exactly."""
    import control

    booster = load_vehicle("booster")
    params = booster.autopilot
    a = (0.002, -0.003)
    plant, sensor = LaunchPlant.from_pitch_loop(params, a)
    chain = control.tf([params.filter_break_rad_s], [1, params.filter_break_rad_s]) * control.tf(
        [params.servo_break_rad_s], [1, params.servo_break_rad_s]
    )
    p = plant.state_space(chain, [sensor])
    ref = PitchLoop(params, a)
    for s in (0.1j, 1.0j, 5.039j, 12.0j, 40j):
        ours = params.attitude_gain * (1 + params.rate_ratio_s * s) * complex(np.squeeze(p(s)))
        assert ours == pytest.approx(complex(ref.response(np.array([s.imag]))[0]), rel=1e-10)


def test_inputs_are_checked():
    import control

    with pytest.raises(InputError, match="thrust_n"):
        GimballedEngine(thrust_n=-1.0, gimbal_station_m=0.0)
    with pytest.raises(InputError, match="relative degree 1"):
        LaunchPlant(_rigid()).state_space(
            control.tf([10.0], [1, 10.0]), [LaunchSensor("attitude", 1.0)]
        )
    with pytest.raises(InputError, match="sensor kind"):
        LaunchSensor("strain", 1.0)
