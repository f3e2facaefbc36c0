"""Bad values raise ValueError with gyro's own message (gyro::InvalidParameter's what(): the option as the CLI
names it, what it expects, what it got): the package runs the CLI's own checks, so the messages are the CLI's,
one source (an output option the CLI takes as a file, such as marks, is named by the name the package gives it,
'marks'). A keyword the subcommand does not have, or a value of the wrong type, raises TypeError naming it; a
solver failure raises gyro.SolverError."""

import re

import pytest

import gyro


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: gyro.cardan(beta0=1.7), "beta0: expected |beta0| < pi/2, got 1.7"),
        (lambda: gyro.cardan(t_end=-1.0), "t-end: expected a finite value > 0, got -1"),
        (lambda: gyro.cardan(t_end=1.0, revolutions=2.0), "t-end: expected either --t-end or --revolutions, got both"),
        (lambda: gyro.cardan(chi1=0.5), "chi1/chi2: expected both --chi1 and --chi2, got only one"),
        (lambda: gyro.cardan(push="hard"), "push: expected compensating or released, got 'hard'"),
        (lambda: gyro.cardan(omega=0.0), "omega: expected a finite value > 0, got 0"),
        (lambda: gyro.cardan(Omega=0.0), "Omega: expected a rotor rate != 0, got 0"),
        (lambda: gyro.cardan(rtol=-1e-3), "rtol: expected a finite value > 0, got -0.001"),
        (lambda: gyro.cardan(rtol=1.0), "rtol: expected a tolerance < 1, got 1"),
        (lambda: gyro.cardan(atol=-1.0), "atol: expected a finite value >= 0, got -1"),
        (lambda: gyro.cardan(dt_out=0.0, t_end=1.0), "dt-out: expected a finite value > 0, got 0"),
        (lambda: gyro.cardan(max_steps=0), "max-steps: expected an integer >= 1, got 0"),
        (lambda: gyro.gyrocompass(rtol=2.0), "rtol: expected a tolerance < 1, got 2"),
        (lambda: gyro.gyrocompass(t_end=1.0, atol=1.5), "atol: expected a tolerance < 1, got 1.5"),
        (lambda: gyro.gyrocompass(omega=1e-308),
         "omega: expected a circulation frequency whose period 2 pi/omega is finite, got 9.9999999999999991e-309"),
        (lambda: gyro.cardan(driver="rk4"),
         "driver: expected one of dop853, cvode-adams, cvode-adams-fixed-point, cvode-bdf, arkode-fehlberg78, "
         "arkode-verner65, arkode-dp745, got 'rk4'"),
        (lambda: gyro.cardan(curve="spiral"), "curve: expected kinematic, potential or energy, got 'spiral'"),
        (lambda: gyro.cardan(curve="kinematic", marks=True),
         "marks: expected no --marks with --curve (a traced curve has no marked points), got 'marks'"),
        (lambda: gyro.cardan(curve="potential", driver="averaged"),
         "driver: expected auto or dop853 with --curve (the curves are integrated by DOP853), got 'averaged'"),
        (lambda: gyro.cardan(driver="averaged", macro="big"), "macro: expected paper or adaptive, got 'big'"),
        (lambda: gyro.cardan(driver="averaged", micro_cycles=1), "micro-cycles: expected an integer in 2..100, got 1"),
        (lambda: gyro.cardan(driver="averaged", micro_tol=1.0), "micro-tol: expected a tolerance < 1, got 1"),
        (lambda: gyro.cardan(driver="averaged", macro_tol=0.0), "macro-tol: expected a finite value > 0, got 0"),
        (lambda: gyro.fluid_top(mu=-0.1), "mu: expected a finite value >= 0, got -0.10000000000000001"),
        (lambda: gyro.fluid_top(omega_range="0:2:5"), "omega: expected a finite value > 0, got 0"),
        (lambda: gyro.fluid_top(omega_range="1:2"), "omega-range: expected LO:HI:N with finite LO < HI and N >= 2, got '1:2'"),
        (lambda: gyro.estimate_delta([0.0], [0.0], latitude_deg=90.0), "latitude-deg: expected |latitude-deg| < 90, got 90"),
        # CLI11's own check of a choice (a CLI::ParseError): ValueError with its message
        (lambda: gyro.cardan(scenario="moon"), "--scenario: moon not in {none,earth}"),
        (lambda: gyro.horizon(latitude_deg=95.0), "latitude-deg: expected |latitude-deg| < 90, got 95"),
        (lambda: gyro.horizon(rtol=1.0), "rtol: expected a tolerance < 1, got 1"),
        (lambda: gyro.horizon(speed=-1.0), "speed: expected a finite value >= 0, got -1"),
        (lambda: gyro.horizon(manoeuvre="loop"), "--manoeuvre: loop not in {none,speed-change,turn,circulation}"),
        (lambda: gyro.horizon(route="zigzag"), "--route: zigzag not in {rhumb,great-circle}"),
        (lambda: gyro.cardan(config="/nonexistent/run.toml"),
         "config: expected a TOML file of `option = value` pairs, got /nonexistent/run.toml: cannot be read"),
        (lambda: gyro.horizon(start="steady", tilt0_arcmin=3.0), "tilt0-arcmin: expected 0 with --start steady, got 3"),
        (lambda: gyro.gyrocompass(t_end=10.0, omega_range="0.5:2:5"),
         "t-end: expected no grid option with a trajectory (--omega-range, --mu-range, --p-range, --series, "
         "--resonances), got --omega-range 0.5:2:5"),
        (lambda: gyro.gyrocompass(dt_out=1.0), "dt-out: expected --t-end with it (it belongs to a trajectory), got no --t-end"),
        (lambda: gyro.gyrocompass(omega_range="2:1:5"), "omega-range: expected LO:HI:N with finite LO < HI and N >= 2, got '2:1:5'"),
        (lambda: gyro.gyrocompass(speed_kn=30.0), "speed-kn: expected --speed-kn, --circulation-min and --latitude-deg together, got only some of them"),
        (lambda: gyro.gyrocompass(t_end=10.0, x3_0=float("nan")), "x3-0: expected a finite value, got nan"),
    ],
)
def test_value_error_message(call, message):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == message


def test_record_rows_are_the_cli_readers():
    # rows of unequal length reach the CLI's reader as they are: it names the temporary file's line
    with pytest.raises(ValueError, match=r"record\.csv line 4: expected 2 fields, got 1 in '1\.0'$"):
        gyro.estimate_delta([0.0, 1.0], [0.0, 0.0, 1.0], latitude_deg=60.0)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: gyro.cardan(betta0=0.1), "cardan() got an unexpected keyword argument 'betta0'"),
        (lambda: gyro.cardan(out="x.csv"), "cardan() got an unexpected keyword argument 'out'"),  # the CLI's file
        (lambda: gyro.cardan(beta0="0.1"), "cardan(): beta0 expects float, got str '0.1'"),
        (lambda: gyro.cardan(max_steps=1.5), "cardan(): max_steps expects int, got float 1.5"),
        (lambda: gyro.cardan(marks="m.csv"), "cardan(): marks expects True or False, got 'm.csv'"),
        (lambda: gyro.gyrocompass(series=1), "gyrocompass(): series expects True or False, got 1"),
        (lambda: gyro.sweep(spec=3), "sweep(): spec expects str, got int 3"),
    ],
)
def test_type_error_names_the_keyword(call, message):
    with pytest.raises(TypeError) as e:
        call()
    assert str(e.value) == message


def test_classes_validate():
    with pytest.raises(ValueError, match=re.escape("Q: expected f(beta) = Q - R sin^2(beta) > 0")):
        gyro.CardanGyro(gyro.CardanParameters(Q=1.0, R=1.1))
    with pytest.raises(ValueError, match="^P: expected a value > 0, got -1$"):
        gyro.CardanParameters(P=-1.0).validate()


def test_non_finite_state_is_a_solver_error():
    # tolerances of 0.9 let DOP853 step the nutating gyro into a non-finite state (as the CLI's test does)
    with pytest.raises(gyro.SolverError, match=r"^the run failed with a non-finite state at t = 0\.00628"):
        gyro.cardan(rtol=0.9, atol=0.9)


@pytest.mark.parametrize("driver", ["auto", "dop853", "cvode-bdf"])
def test_solver_error(driver):
    assert issubclass(gyro.SolverError, RuntimeError)
    call = {"auto": "integrate_taylor", "dop853": "integrate_dop853", "cvode-bdf": "CVode"}[driver]
    with pytest.raises(gyro.SolverError, match=rf"^{call} failed with .* at t = "):
        gyro.cardan(max_steps=10, driver=driver)
