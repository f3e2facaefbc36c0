"""gyro.BaseTrajectory and gyro.HorizonCompass: the CLI's ship tracks and a Python callable as the base."""

import math

import numpy as np
import pytest

import gyro

U = 7.292115e-5  # the Earth's rate [rad/s] (gyro's EarthParameters)


def at_rest_numpy(phi, lam=0.0):
    """A base at rest at latitude phi on the Earth turning at U about z: r1 and its derivatives, written out."""
    def f(t):
        c, s = math.cos(lam + U * t), math.sin(lam + U * t)
        r1 = np.array([math.cos(phi) * c, math.cos(phi) * s, math.sin(phi)])
        v1 = U * np.array([-math.cos(phi) * s, math.cos(phi) * c, 0.0])
        a1 = -U * U * np.array([math.cos(phi) * c, math.cos(phi) * s, 0.0])
        return r1, v1, a1
    return f


def test_ship_at_rest_is_the_closed_form():
    base = gyro.BaseTrajectory.ship(latitude_deg=60.0)
    f = at_rest_numpy(math.radians(60.0))
    for t in (0.0, 1234.5, 86400.0):
        for got, want in zip(base.sample(t), f(t)):
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)  # round-off of the rotation


def test_callable_base_gives_the_runs_of_the_builtin_one():
    # the same at-rest base written in numpy: the same compass run to round-off in r1 (1e-16) amplified by the
    # integration over a day (a factor ~1e3 at most), far below the tilt the imbalance makes (~1e-5 rad)
    builtin = gyro.HorizonCompass(gyro.BaseTrajectory.ship(latitude_deg=60.0), delta=1e-4)
    mine = gyro.HorizonCompass(gyro.BaseTrajectory(at_rest_numpy(math.radians(60.0))), delta=1e-4)
    a = builtin.run(builtin.ideal_start(0.0), t_end=86400.0, dt_out=600.0)
    b = mine.run(mine.ideal_start(0.0), t_end=86400.0, dt_out=600.0)
    np.testing.assert_array_equal(a["t"], b["t"])
    for k in ("tilt_n", "tilt_e", "azimuth_error"):
        np.testing.assert_allclose(b[k], a[k], rtol=0, atol=1e-12)
    assert np.abs(a["azimuth_error"]).max() > 1e-5
    # and gyro.horizon's columns for the same options are the built-in compass's, bit for bit
    h = gyro.horizon(latitude_deg=60.0, delta=1e-4, t_end=86400.0, dt_out=600.0).columns
    for k in ("t", "tilt_n", "tilt_e", "azimuth_error", "norm_r_minus_1", "h_dot_r"):
        np.testing.assert_array_equal(a[k], h[k])


def test_ideal_compass_follows_any_smooth_base_from_python():
    # (1.5): with r(0) = r1(0) and r'(0) = r1'(0) the ideal compass keeps r = r1 for any motion of the base: here a
    # base point that also swings in latitude by 1e-3 rad with a 20-minute period (not a ship track gyro knows)
    phi0, eps, w = math.radians(45.0), 1e-3, 2 * math.pi / 1200

    def f(t):
        phi = phi0 + eps * math.sin(w * t)
        dphi, ddphi = eps * w * math.cos(w * t), -eps * w * w * math.sin(w * t)
        lam, dlam = U * t, U
        r = lambda p, l: np.array([math.cos(p) * math.cos(l), math.cos(p) * math.sin(l), math.sin(p)])
        e_p = np.array([-math.sin(phi) * math.cos(lam), -math.sin(phi) * math.sin(lam), math.cos(phi)])
        e_l = np.array([-math.cos(phi) * math.sin(lam), math.cos(phi) * math.cos(lam), 0.0])
        r1 = r(phi, lam)
        v1 = dphi * e_p + dlam * e_l
        # d2r/dt2 = phi'' e_p - phi'^2 r + 2 phi' lam' de_p/dlam + lam'^2 de_l/dlam (lam'' = 0)
        de_p_dlam = np.array([math.sin(phi) * math.sin(lam), -math.sin(phi) * math.cos(lam), 0.0])
        de_l_dlam = -np.array([math.cos(phi) * math.cos(lam), math.cos(phi) * math.sin(lam), 0.0])
        a1 = ddphi * e_p - dphi * dphi * r1 + 2 * dphi * dlam * de_p_dlam + dlam * dlam * de_l_dlam
        return r1, v1, a1

    # the derivatives written out are those of r1: central differences with h = 1 s, whose error h^2/6 times the
    # third derivative (eps w^3 ~ 1.4e-10) is ~2e-11, and the next one's (eps w^4 ~ 7e-13) ~1e-13
    for t in (0.0, 333.0, 1000.0):
        (rm, vm, _), (r0, v0, a0), (rp, vp, _) = f(t - 1.0), f(t), f(t + 1.0)
        np.testing.assert_allclose((rp - rm) / 2, v0, rtol=0, atol=1e-10)
        np.testing.assert_allclose((vp - vm) / 2, a0, rtol=0, atol=1e-12)

    c = gyro.HorizonCompass(gyro.BaseTrajectory(f))
    r = c.run(c.ideal_start(0.0), t_end=7200.0, dt_out=60.0)
    tilt = np.hypot(r["tilt_n"], r["tilt_e"])
    # the swing's acceleration (eps w^2 R ~ 0.17 m/s^2) would tilt a pendulum by ~1e-2 rad; the ideal compass stays
    # on the vertical to the integration's error (rtol 1e-11, a few hundred steps: below 1e-8)
    assert tilt.max() < 1e-8
    # a detuned one does not
    d = gyro.HorizonCompass(gyro.BaseTrajectory(f), detuning=0.01)
    assert np.hypot(*(np.array(d.run(d.ideal_start(0.0), t_end=7200.0, dt_out=60.0)[k])
                      for k in ("tilt_n", "tilt_e"))).max() > 1e-6


def test_bad_bases_are_refused():
    with pytest.raises(ValueError, match="^base: expected a callable f"):
        gyro.BaseTrajectory(3.0)
    with pytest.raises(ValueError, match="^manoeuvre: expected none, speed-change, turn or circulation, got 'loop'$"):
        gyro.BaseTrajectory.ship(manoeuvre="loop")
    c = gyro.HorizonCompass(gyro.BaseTrajectory(lambda t: 1.0))
    message = r"^base: expected f\(t\) returning \(r1, v1, a1\), three 3-vectors, got 1.0 at t = 0$"
    with pytest.raises(ValueError, match=message):
        c.ideal_start(0.0)
