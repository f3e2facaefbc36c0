"""gyro.marked_point_average: the averaging driver's whole result, the rows of cardan(driver="averaged"), and the
rates (4.1) at the first-kind marked points of its direct integrations."""

import numpy as np
import pytest

import gyro


def test_marked_point_average_is_the_averaged_run_and_first_kind_points_move_with_the_rates_4_1():
    g = gyro.CardanGyro(gyro.CardanParameters())
    ic = gyro.CardanInitial.released(0.3, 0.2)
    d = gyro.marked_point_average(g, ic, 20.0)
    r = gyro.cardan(driver="averaged", t_end=20.0)
    # the CLI's rows: the macro points, then the final first-kind point when it comes later
    for k in ("t", "alpha", "beta", "alpha_dot", "beta_dot"):
        assert np.array_equal(r.columns[k], np.r_[d["macro_points"][k], d["final_point"][k]])
    assert d["fallback"] == "" and d["return_time"] is not None and d["skipped_cycles"] > 10 * d["micro_cycles"]
    # at a first-kind point the state is fixed by the position (section 4): the velocity of the integrated points
    # is the rates (4.1) there, to the micro-integrations' error (rtol = atol = 1e-13 over a few cycles; the rates
    # are ~0.8 rad/s): 1e-10 rad/s
    fk = d["first_kind"]  # those of its direct parts: the first one, and the hand-over before t_end
    assert len(fk["t"]) >= 2 and fk["t"][-1] == d["final_point"]["t"]
    rates = np.array([gyro.marked_point_rates(g, ic, a, b) for a, b in zip(fk["alpha"], fk["beta"])])
    np.testing.assert_allclose(fk["alpha_dot"], rates[:, 0], rtol=0, atol=1e-10)
    np.testing.assert_allclose(fk["beta_dot"], rates[:, 1], rtol=0, atol=1e-10)
    # and the macro points carry the rates (4.1) by construction
    mp = d["macro_points"]
    np.testing.assert_allclose(mp["alpha_dot"][1:], [gyro.marked_point_rates(g, ic, a, b)[0]
                                                     for a, b in zip(mp["alpha"][1:], mp["beta"][1:])], rtol=0,
                               atol=1e-14)


def test_marked_point_average_on_taylor_micro_integrations_is_the_cli_run_and_the_dop853_one():
    # micro_driver="taylor": the micro-integrations on the Taylor driver (the marked-point model's kernel), as the
    # CLI's --micro-driver taylor, row for row; and the same marked trajectory as DOP853's: each run's final point
    # within ~macro_tol x macro steps of the exact one (1e-8 rad x ~35 steps), so within 1e-6 rad of each other
    g = gyro.CardanGyro(gyro.CardanParameters())
    ic = gyro.CardanInitial.released(0.3, 0.2)
    t = gyro.marked_point_average(g, ic, 20.0, micro_driver="taylor")
    r = gyro.cardan(driver="averaged", micro_driver="taylor", t_end=20.0)
    for k in ("t", "alpha", "beta", "alpha_dot", "beta_dot"):
        assert np.array_equal(r.columns[k], np.r_[t["macro_points"][k], t["final_point"][k]])
    d = gyro.marked_point_average(g, ic, 20.0)
    assert t["fallback"] == "" and d["fallback"] == ""
    assert abs(t["final_point"]["alpha"] - d["final_point"]["alpha"]) < 1e-6
    assert abs(t["final_point"]["beta"] - d["final_point"]["beta"]) < 1e-6
    with pytest.raises(ValueError, match="micro-driver: expected taylor or dop853, got 'rk4'"):
        gyro.marked_point_average(g, ic, 20.0, micro_driver="rk4")
