"""The data behind each figure of gyro.figures (on reduced parameters: the default run stays short), checked
against closed forms of the papers and exact consequences of the equations; the drawing writes non-empty PNG and
SVG files. The full `python -m gyro.figures` run is the slow-labelled test at the end."""

import math
import subprocess
import sys

import numpy as np
import pytest

import gyro
from gyro import figures as F


def test_fig1_stationary_points_are_the_closed_forms_of_section_2():
    d = F.smolitsky_fig1_data(n=61)
    c = math.cos(d["phi"])
    for pnl in d["panels"]:
        g, k = pnl["gyro"], pnl["kappa"]
        Phi0 = math.hypot(k, c)
        pts = {s["type"]: s for s in pnl["stationary"] if s["type"] != "saddle"}
        # min (0, -atan(kappa/cos phi)) with Phi = -Phi0, max (pi, atan(kappa/cos phi)) with +Phi0; round-off only
        assert pts["minimum"]["beta"] == pytest.approx(-math.atan(k / c), abs=1e-15)
        assert pts["minimum"]["Phi"] == pytest.approx(-Phi0, abs=1e-15)
        assert pts["maximum"]["Phi"] == pytest.approx(Phi0, abs=1e-15)
        for s in pnl["stationary"]:
            if abs(s["beta"]) < math.pi / 2:  # the saddles sit on the poles, where Phi_alpha's cos(beta) is 0
                assert abs(g.Phi_alpha(s["alpha"], s["beta"])) < 1e-15
                assert abs(g.Phi_beta(s["alpha"], s["beta"])) < 1e-15
        # the grid never goes below the minimum nor above the maximum: they are the global extrema
        assert pnl["Phi"].min() >= -Phi0 - 1e-15 and pnl["Phi"].max() <= Phi0 + 1e-15


def test_fig2_one_loop_per_nutation_cycle_and_cusps_only_for_the_released_gyro():
    d = F.smolitsky_fig2_data()
    released, compensating, reversed_ = (run["result"] for run in d["runs"])
    for r in (released, reversed_):
        cycles = r.summary["nutation_cycles"]  # |A| t/2pi, A = Omega cos(beta0)/sqrt(P f0) (section 3)
        n1 = int((r.marks["kind"] == 1).sum())
        assert abs(n1 - cycles) <= 1, (n1, cycles)  # one first-kind point per loop
    speed = lambda r: np.hypot(r.columns["alpha_dot"], r.columns["beta_dot"])
    s_rel, s_comp, s_rev = speed(released), speed(compensating), speed(reversed_)
    # cusps: the released gyro stops (its kinetic energy 2 omega (F0 - F) vanishes at the well's edge); loops keep
    # moving; the compensated gyro's speed varies by the O(mu^2) nutation only (mu = 1/30: ~1e-3, 1 % allowed)
    assert s_rel.min() < 1e-2 * s_rel.max()
    assert s_rev.min() > 0.2 * s_rev.max()
    assert s_comp.min() > 0.99 * s_comp.max()


def test_fig3_marks_in_the_well_K_positive_at_first_kind_points_and_K0_inside_the_strip():
    d = F.smolitsky_fig3_data(Omega=100.0, n=11)
    g, ic, m, e = d["gyro"], d["initial"], d["marks"], d["energy"]
    margin = lambda a, b: np.array([gyro.potential_well_margin(g, ic, x, y) for x, y in zip(a, b)])
    mm = margin(m["alpha"], m["beta"])
    k1 = m["kind"] == 1
    # (1.4) for the released gyro: f a'^2 + P b'^2 = 2 (omega margin) >= 0 exactly; the integration's drift of the
    # first integral bounds how far below 0 a computed point may fall
    drift = np.abs(d["run"].columns["first_integral_residual"]).max()
    assert mm.min() >= -drift / (2 * g.parameters.omega)
    K = np.array([gyro.energy_function_K(g, ic, a, b) for a, b in zip(m["alpha"][k1], m["beta"][k1])])
    assert K.min() > 0  # section 4: K > 0 at first-kind marked points
    # the energy trajectory K = 0 runs between the two marked trajectories: deeper in the well than every
    # second-kind point, shallower than every first-kind point
    me = margin(e["alpha"], e["beta"])
    assert mm[~k1].max() < me.min() and me.max() < mm[k1].min()
    # and it closes around the minimum of Phi like the marked trajectories (one return time T)
    assert e["alpha"].min() < 0 < e["alpha"].max()


def test_day_averaged_marked_trajectory_ends_on_the_direct_one():
    d = F.smolitsky_day_data(t_end=3600.0)  # the first hour (the figure: a sidereal day)
    di, av = d["direct"], d["averaged"]
    assert d["averaged_summary"]["fallback"] == "none"
    # macro_tol 1e-8 rad per macro step over ~20 steps, and a direct run at rtol 1e-10: far below 1e-6 rad
    assert math.hypot(di["alpha"][-1] - av["alpha"][-1], di["beta"][-1] - av["beta"][-1]) < 1e-6
    assert av["t"][-1] == pytest.approx(di["t"][-1], abs=1e-3)  # the same first-kind point (cycles ~ 0.2 s apart)
    assert len(av["t"]) < len(di["t"]) / 100


def test_chart_combination_tongue_is_an_O_mu_wedge_at_nu_plus_p_equal_omega_and_41_misses_it():
    nu, omega = 0.3, 1.0
    c = F.vy_chart_data(nu=nu, omega=omega, p=(0.6, 0.8, 21), mu=(0.0, 0.2, 5))
    assert c["axis"] == "p" and c["kind"].shape == (5, 21)
    assert (c["kind"][0] == 0).all()  # mu = 0: A constant, the multipliers on the unit circle
    dp = c["p"][0, 1] - c["p"][0, 0]
    j = int(round((1 - nu / omega - 0.6) / dp))  # (nu + p)/omega = 1
    width = lambda row: (c["kind"][row] == 2).sum() * dp
    for row in (2, 4):  # mu = 0.1, 0.2
        assert c["kind"][row, j] == 2
        assert c["p"][row][c["kind"][row] == 2].min() < 1 - nu / omega < c["p"][row][c["kind"][row] == 2].max()
    # an O(mu) wedge: the width doubles from mu = 0.1 to 0.2, to a grid cell at each edge ((17 +- 2)/(8 +- 2))
    assert 1.5 <= width(4) / width(2) <= 3.2
    # the paper's (4.1) |Re lambda| < 1 calls every point of the quadruplet tongue stable (Krein collision)
    assert (c["criterion_41"][c["kind"] == 2] == 1).all()


def test_example_lambda_unit_below_the_tongues_quadruplet_at_combination_real_pair_beyond():
    e = F.vy_example_data(ratio=(0.05, 3.0, 60))
    assert e["mu"] == pytest.approx(0.097, abs=5e-4)  # the paper's mu for 30 kn at 70 deg
    below = e["ratio"] < 0.8
    np.testing.assert_allclose(e["abs_lambda_max"][below], 1.0, rtol=0, atol=1e-8)  # symplectic W, rtol 1e-12
    j = np.argmin(np.abs(e["ratio"] - (1 - e["nu"] / e["omega"])))  # (nu + p)/omega = 1
    assert e["kind"][j] == 2 and e["abs_lambda_max"][j] > 1.1
    beyond = e["ratio"] > 1.01
    assert (e["kind"][beyond] == 1).all() and (e["abs_lambda_max"][beyond] > 1.1).all()


def test_pulsation_nodes_recur_every_half_period_of_6_6():
    d = F.zhbanov_pulsation_data(days=2.0, dt_out=240.0)
    n = d["nodes"]
    assert len(n) >= 3
    spacing = (n[-1] - n[0]) / (len(n) - 1)
    # a node is located to ~1/10 Schuler period (the amplitude ripples there: the two lines are unequal) and (6.6)
    # drops the theta v1 term (0.17 %): 1.5 % of T/2 over two spacings
    assert spacing == pytest.approx(d["node_spacing"], rel=0.015)
    assert d["node_spacing"] == pytest.approx(gyro.pulsation_period(60.0, 2e-4) / 2, rel=1e-15)


def test_antinode_drift_after_a_speed_change_follows_6_7():
    d = F.zhbanov_drift_data(t_end=21600.0 + 3 * 3600.0)
    before = d["t"] <= d["change_at"]
    assert np.abs(d["drift"][before]).max() < 1e-12  # the same run until the change (round-off)
    # (6.7) is first order in dv/v1 (0.021) and takes u = U R cos(phi), v1 for the ship's own (2.2 % off): 10 %
    assert np.abs(d["drift"]).max() == pytest.approx(d["predicted"], rel=0.10)


def test_turn_ideal_compass_stays_vertical_detuned_one_gets_the_impulse_response():
    d = F.zhbanov_turn_data(t_end=2 * 3600.0)
    assert d["runs"]["ideal"]["tilt"].max() < 1e-10  # (1.5): r = r1 for any manoeuvre, to the tolerance 1e-11
    # the turn's velocity change as an impulse on a Schuler oscillator: first order in the detuning (1 %), and the
    # Earth-rate and theta v1 couplings of relative size v1/nu ~ 3 %: 5 %
    assert d["turn_tilt"].max() == pytest.approx(d["impulse_estimate"], rel=0.05)
    d2 = F.zhbanov_turn_data(t_end=2 * 3600.0, detuning=0.02)
    assert d2["turn_tilt"].max() / d["turn_tilt"].max() == pytest.approx(2.0, rel=0.02)  # linear to O(detuning)


def test_drawing_writes_png_and_svg(tmp_path):
    paths = F.draw_zhbanov_pulsation(tmp_path, days=1.0, dt_out=300.0) + F.draw_vy_example(tmp_path,
                                                                                          ratio=(0.5, 1.5, 21))
    assert sorted(p.name for p in paths) == ["vy_example_lambda.png", "vy_example_lambda.svg",
                                             "zhbanov_pulsation.png", "zhbanov_pulsation.svg"]
    for p in paths:
        assert p.stat().st_size > 1000
    assert paths[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in paths[1].read_bytes()[:1000]


def test_unknown_figure_is_refused(tmp_path, capsys):
    assert F.main([str(tmp_path), "fig9"]) == 2
    assert "unknown figure 'fig9'" in capsys.readouterr().err


@pytest.mark.slow
def test_every_figure_is_written(tmp_path):
    """python -m gyro.figures OUTDIR: every figure the issue lists, PNG and SVG, non-empty."""
    r = subprocess.run([sys.executable, "-m", "gyro.figures", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    print(r.stdout)
    names = sorted(p.name for p in tmp_path.iterdir())
    expected = sorted(f"{n}.{ext}" for n in ("smolitsky_fig1_phi_levels", "smolitsky_fig2_motion_types",
                                             "smolitsky_fig3_well", "smolitsky_averaged_day", "vy_stability_chart",
                                             "vy_example_lambda", "zhbanov_pulsation", "zhbanov_antinode_drift",
                                             "zhbanov_turn") for ext in ("png", "svg"))
    assert names == expected
    for n in names:
        assert (tmp_path / n).stat().st_size > 1000
