"""gyro's numbers against scipy's solve_ivp (DOP853) on the same equations written independently (models.py),
and the bound classes against the same formulas. gyro's runs use its DOP853 driver (the tolerance argument below
is DOP853's), and the Taylor driver against the same bound.

Tolerances. Both integrators are DOP853 with error-per-step control, so each global error is of the order of the
tolerance: the step controller keeps the local error below rtol |x| + atol, and over a stable nutation the errors
add up only slowly (measured: the difference below is about 0.2 rtol in the angles). The reference is scipy at a
tolerance 10x tighter than gyro's, so the difference measures gyro's own global error: bounded by 10 rtol in the
angles and 10 rtol |Omega| in the rates (the rates are the angles' amplitude times the nutation frequency ~ Omega).
An error in the equations would not shrink with the tolerance: the test also requires the difference to fall
with rtol (by more than 20x for 100x; it falls ~100x, linearly).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import gyro
from models import Cardan, gyrocompass_A

OMEGA = 100.0  # the rotor rate: mu = 0.01, ~74 nutation cycles per base revolution (scipy stays under a second)
T = 2 * np.pi


@pytest.fixture(scope="module")
def reference():
    m = Cardan(Omega=OMEGA)
    t = np.linspace(0, T, 1001)
    s = solve_ivp(m.rhs, (0, T), m.compensating(0.3, 0.2), method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t)
    assert s.success
    return m, s


def cardan_error(reference, rtol, driver="dop853"):
    m, s = reference
    r = gyro.cardan(Omega=OMEGA, rtol=rtol, atol=rtol * 1e-2, driver=driver)
    assert np.array_equal(r.columns["t"], s.t)  # the same output times: k T/1000, computed from k
    angles = max(np.abs(r.columns[k] - s.y[i]).max() for i, k in enumerate(["alpha", "beta"]))
    rates = max(np.abs(r.columns[k] - s.y[i + 2]).max() for i, k in enumerate(["alpha_dot", "beta_dot"]))
    return angles, rates, r


def test_cardan_against_scipy(reference):
    a12, r12, r = cardan_error(reference, 1e-12)
    assert a12 <= 10 * 1e-12
    assert r12 <= 10 * 1e-12 * OMEGA
    a10, r10, _ = cardan_error(reference, 1e-10)
    assert a10 <= 10 * 1e-10
    assert r10 <= 10 * 1e-10 * OMEGA
    assert a10 > 20 * a12 and r10 > 20 * r12  # the difference is the integration error, not a different equation
    # the first-integral residual column is f a'^2 + P b'^2 + 2 omega F minus its start value
    m, s = reference
    X = np.array([r.columns[k] for k in ["alpha", "beta", "alpha_dot", "beta_dot"]])
    E = m.first_integral(X)
    E0 = m.first_integral(s.y[:, 0])
    # |E| ~ omega Omega ~ 1e2: round-off in the two evaluations is ~1e-13
    np.testing.assert_allclose(r.columns["first_integral_residual"], E - E0, rtol=0, atol=1e-11)


@pytest.mark.parametrize("rtol", [1e-10, 1e-12])
def test_cardan_taylor_against_scipy(reference, rtol):
    """The Taylor driver (the CLI's --driver auto at these tolerances) on the same reference: its step control
    keeps the local error below the tolerance as DOP853's does, so the same bound of 10 rtol holds. (Measured:
    5e-13 at 1e-10, 3e-14 at 1e-12, so not the DOP853 test's linear fall: that test already tells the equations
    from the integration error, and the Taylor kernel is generated from the same model.)"""
    a, r, _ = cardan_error(reference, rtol, driver="taylor")
    assert a <= 10 * rtol
    assert r <= 10 * rtol * OMEGA


def test_cardan_marks_against_scipy_events():
    """The marked points (zeros of dF/dt, section 4) against scipy's event location on the same equations."""
    m = Cardan(Omega=OMEGA)

    def dF_dt(t, x):
        a, b, ad, bd = x
        Fa = m.Omega * m.Phi_a(a, b) + m.omega * m.Psi_a(a, b)
        Fb = m.Omega * m.Phi_b(a, b) + m.omega * m.Psi_b(a, b)
        return Fa * ad + Fb * bd

    x0 = np.array([0.3, 0.2, 0.0, 0.0])  # released
    rising = lambda t, x: dF_dt(t, x)  # a minimum of F: the first kind
    rising.direction = 1
    falling = lambda t, x: dF_dt(t, x)  # a maximum: the second kind
    falling.direction = -1
    s = solve_ivp(m.rhs, (0, 1.0), x0, method="DOP853", rtol=1e-13, atol=1e-15, events=[rising, falling])
    # the released gyro starts at rest, dF/dt = 0 at t = 0: gyro locates zeros inside (0, t_end) only
    t_ref = np.concatenate([s.t_events[0], s.t_events[1]])
    y_ref = np.concatenate([s.y_events[0], s.y_events[1]])
    kind_ref = np.concatenate([np.ones(len(s.t_events[0])), 2 * np.ones(len(s.t_events[1]))])
    inside = t_ref > 0
    order = np.argsort(t_ref[inside])
    t_ref, y_ref, kind_ref = t_ref[inside][order], y_ref[inside][order], kind_ref[inside][order]
    r = gyro.cardan(Omega=OMEGA, push="released", t_end=1.0, rtol=1e-12, atol=1e-14, marks=True)
    k = r.marks
    assert len(k["t"]) == len(t_ref) > 20  # ~12 nutation loops in 1 s at A ~ 74 rad/s, two marks each
    # an event time is off by the state's error (<= 10 rtol, as above) over the rate at which the phase of the
    # nutation advances (A ~ 74 rad/s, so ~1e-13 s), plus the location's own ~64 ulp: 10 rtol = 1e-11 in t and
    # the angles (measured: 9e-14 s, 3e-14 rad)
    np.testing.assert_allclose(k["t"], t_ref, rtol=0, atol=1e-11)
    np.testing.assert_allclose(k["alpha"], y_ref[:, 0], rtol=0, atol=1e-11)
    np.testing.assert_allclose(k["beta"], y_ref[:, 1], rtol=0, atol=1e-11)
    assert np.array_equal(k["kind"], kind_ref)
    # F at the mark (the same formula: round-off of a few ulp of Omega |Phi| ~ 1e2)
    np.testing.assert_allclose(k["F"], m.F(k["alpha"], k["beta"]), rtol=0, atol=1e-12)
    # minima and maxima of F alternate along the loops
    assert np.all(np.diff(k["kind"]) != 0)


def test_gyrocompass_against_scipy():
    t = np.linspace(0, 100, 1001)
    x0 = np.array([0, 0.01, 0.01, 0])
    s = solve_ivp(lambda t, x: gyrocompass_A(t) @ x, (0, 100), x0, method="DOP853", rtol=1e-13, atol=1e-16,
                  t_eval=t)
    errs = []
    for rtol in (1e-9, 1e-11):
        r = gyro.gyrocompass(t_end=100.0, rtol=rtol, atol=rtol * 1e-2)
        assert np.array_equal(r.columns["t"], t)
        X = np.array([r.columns[f"x{i}"] for i in range(1, 5)])
        errs.append(np.abs(X - s.y).max())
        # |x| ~ 0.05, ~16 periods of the slowest mode (nu = 0.3): global error below 10 rtol |x|max
        assert errs[-1] <= 10 * rtol * np.abs(s.y).max()
    assert errs[0] > 20 * errs[1]


def test_cardan_class_against_formulas():
    par = gyro.CardanParameters(P=1.3, Q=1.7, R=0.9, S=0.1, a=0.05, phi=0.9, omega=2.0, Omega=500.0)
    g = gyro.CardanGyro(par)
    m = Cardan(P=1.3, Q=1.7, R=0.9, S=0.1, a=0.05, phi=0.9, omega=2.0, Omega=500.0)
    rng = np.random.default_rng(1)
    for _ in range(20):
        a, b = rng.uniform(-3, 3), rng.uniform(-1.5, 1.5)
        x = np.array([a, b, rng.normal(), rng.normal()])
        # the same formulas in another order: round-off of a few ulp of the terms (|terms| <= Omega)
        for name in ["Phi", "Psi", "p", "F", "cos_gamma"]:
            assert getattr(g, name)(a, b) == pytest.approx(getattr(m, name)(a, b), rel=1e-14, abs=1e-14 * 500)
        assert g.f(b) == pytest.approx(m.f(b), rel=1e-15)
        np.testing.assert_allclose(g.rhs(0.0, x), m.rhs(0.0, x), rtol=1e-12, atol=1e-12 * 500)
        assert g.first_integral(0.0, x) == pytest.approx(m.first_integral(x), rel=1e-13, abs=1e-13 * 1000)
        # the partial derivatives against central differences, h = 1e-5: error h^2 |Phi'''|/6 ~ 2e-11
        h = 1e-5
        assert g.Phi_alpha(a, b) == pytest.approx((m.Phi(a + h, b) - m.Phi(a - h, b)) / (2 * h), abs=1e-9)
        assert g.Phi_beta(a, b) == pytest.approx((m.Phi(a, b + h) - m.Phi(a, b - h)) / (2 * h), abs=1e-9)
    assert g.kappa == pytest.approx(0.05 - np.sin(0.9), rel=1e-15)
    assert g.mu == par.mu == 2.0 / 500.0
    assert g.nutation_frequency(0.2) == pytest.approx(500 * np.cos(0.2) / np.sqrt(1.3 * m.f(0.2)), rel=1e-15)
    phi0 = np.hypot(m.kappa, np.cos(0.9))
    assert g.return_time() == pytest.approx(2 * np.pi / (2.0 * phi0), rel=1e-15)
    np.testing.assert_allclose(g.compensating_state(0.3, 0.2), m.compensating(0.3, 0.2), rtol=1e-15, atol=1e-16)
    assert list(g.released_state(0.3, 0.2)) == [0.3, 0.2, 0.0, 0.0]


def test_gyrocompass_class_against_formulas():
    q = gyro.GyrocompassParams(g=9.81, nu=1.2409e-3, p=0.02, mu=0.3, omega=0.0261799)
    m = gyro.Gyrocompass(q)
    for t in [0.0, 1.0, 37.5, 240.0]:
        np.testing.assert_allclose(m.A(t), gyrocompass_A(t, 9.81, 1.2409e-3, 0.02, 0.3, 0.0261799),
                                   rtol=1e-15, atol=1e-18)
    assert m.period() == pytest.approx(2 * np.pi / 0.0261799, rel=1e-15)
    x = np.array([0.1, -0.2, 0.3, 0.05])
    np.testing.assert_allclose(m.rhs(5.0, x), m.A(5.0) @ x, rtol=1e-15, atol=1e-18)
