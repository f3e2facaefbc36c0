"""gyro.cardan/horizon/gyrocompass return the numbers the CLI writes, bit for bit, for the same options.

The CLI writes max_digits10 (17) significant digits, which read back as the same double; the columns are
compared with np.array_equal (no tolerance), their names and order too, and the JSON summary's keys and values
(but the wall time).
"""

import json
import subprocess

import numpy as np
import pytest

import gyro


def run_cli(cli, tmp_path, sub, options, marks=False):
    out, summary = tmp_path / "out.csv", tmp_path / "summary.json"
    args = [cli, sub, "--out", str(out), "--summary", str(summary)]
    for k, v in options.items():
        args += [f"--{k.replace('_', '-')}", repr(v) if isinstance(v, float) else str(v)]
    if marks:
        args += ["--marks", str(tmp_path / "marks.csv")]
    subprocess.run(args, check=True, capture_output=True)
    read = lambda f: np.genfromtxt(f, delimiter=",", names=True, ndmin=1)
    return read(out), json.loads(summary.read_text()), (read(tmp_path / "marks.csv") if marks else None)


def assert_identical(cli_cols, columns):
    # a CLI grid's rows end with each point's status and message (text; the package raises instead)
    names = [n for n in cli_cols.dtype.names if n not in ("status", "message")]
    assert names == list(columns)
    for name in names:
        assert columns[name].dtype == np.float64
        assert np.array_equal(cli_cols[name], columns[name], equal_nan=True), name  # the paper's series is nan at a pole


def assert_summary(cli_summary, summary):
    # the CLI's JSON wraps the summary (its machine keys) in its version, its display labels and its options
    cli_summary = {k: v for k, v in cli_summary.items() if k not in ("gyro_version", "labels", "options")}
    assert list(cli_summary) == list(summary)
    for k, v in cli_summary.items():
        if k != "wall_time_s":
            assert summary[k] == v, k


# driver dop853: the package integrates with DOP853 (the CLI's --driver auto picks its Taylor driver at
# rtol <= 1e-9, which the package does not have; at rtol 1e-8 auto is dop853 in both)
CARDAN = [
    {"driver": "dop853"},
    {"push": "released", "t_end": 2.0, "dt_out": 1e-3, "driver": "dop853"},
    {"chi1": 0.5, "chi2": -0.25, "revolutions": 0.5, "rtol": 1e-8, "atol": 1e-10, "Omega": -3000.0},
    {"scenario": "earth", "t_end": 0.05, "driver": "dop853"},
    {"P": 1.3, "Q": 1.7, "R": 0.9, "S": 0.1, "a": 0.05, "phi": 0.9, "omega": 2.0, "Omega": 500.0,
     "alpha0": -0.4, "beta0": 0.6, "driver": "dop853"},
]


@pytest.mark.parametrize("options", CARDAN, ids=lambda o: ",".join(o) or "defaults")
def test_cardan_identical(gyro_cli, tmp_path, options):
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "cardan", options)
    r = gyro.cardan(**options)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)
    assert r.marks is None


def test_cardan_marks_identical(gyro_cli, tmp_path):
    options = {"push": "released", "t_end": 1.0, "driver": "dop853"}
    cols, summary, marks = run_cli(gyro_cli, tmp_path, "cardan", options, marks=True)
    r = gyro.cardan(**options, marks=True)
    assert_identical(cols, r.columns)
    assert_identical(marks, r.marks)
    assert_summary(summary, r.summary)
    assert len(r.marks["t"]) > 100  # a released gyro nutates: ~1180 loops per second, two marks each


HORIZON = [
    {"t_end": 7200.0},
    {"speed": 10.0, "course_deg": 30.0, "manoeuvre": "turn", "manoeuvre_start": 600.0, "t_end": 3600.0,
     "dt_out": 30.0, "delta": 1e-4},
    {"speed": 8.0, "manoeuvre": "speed-change", "route": "great-circle", "manoeuvre_start": 300.0,
     "t_end": 2000.0, "tilt0_arcmin": 5.0, "tilt0_azimuth_deg": 45.0, "latitude_deg": -35.0},
    {"speed": 5.0, "manoeuvre": "circulation", "turn_rate_deg_s": 0.5, "t_end": 1000.0, "dt_out": 7.0,
     "start": "steady", "delta": 2e-4, "detuning": 0.01},
]


@pytest.mark.parametrize("options", HORIZON, ids=lambda o: o.get("manoeuvre", "rest"))
def test_horizon_identical(gyro_cli, tmp_path, options):
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "horizon", options)
    r = gyro.horizon(**options)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)


GYROCOMPASS = [
    {"t_end": 100.0},
    {"t_end": 50.0, "dt_out": 0.3, "x1_0": 0.1, "x4_0": -0.02, "mu": 0.3, "omega": 1.7, "atol": 1e-12},
    {},
    {"omega_range": "0.5:2.5:7", "mu": 0.2, "series": "", "threads": 1},
    {"speed_kn": 30.0, "circulation_min": 4.0, "latitude_deg": 70.0, "p": 0.02, "gravity": 9.81},
]


@pytest.mark.parametrize("options", GYROCOMPASS, ids=lambda o: ",".join(o) or "defaults")
def test_gyrocompass_identical(gyro_cli, tmp_path, options):
    cli_options = {k: v for k, v in options.items() if k != "series"}
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "gyrocompass", cli_options)
    if "series" in options:  # a flag: run again with it
        out = tmp_path / "series.csv"
        args = [gyro_cli, "gyrocompass", "--out", str(out), "--series"]
        for k, v in cli_options.items():
            args += [f"--{k.replace('_', '-')}", str(v)]
        subprocess.run(args, check=True, capture_output=True)
        cols = np.genfromtxt(out, delimiter=",", names=True, ndmin=1)
    py_options = dict(options)
    if "series" in py_options:
        py_options["series"] = True
    r = gyro.gyrocompass(**py_options)
    assert_identical(cols, r.columns)
    if "series" not in options:
        assert_summary(summary, r.summary)


CARDAN_MODES = [
    {"curve": "kinematic"},
    {"curve": "potential", "t_end": 3.0, "dt_out": 0.01, "omega": 2.0, "Omega": 300.0},
    {"curve": "energy", "push": "released", "omega": 1.0, "Omega": 50.0},
    {"driver": "averaged", "t_end": 20.0},
    {"driver": "averaged", "macro": "paper", "t1_periods": 50.0, "micro_cycles": 4, "t_end": 5.0,
     "push": "compensating", "micro_tol": 1e-12},
]


@pytest.mark.parametrize("options", CARDAN_MODES, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()))
def test_cardan_modes_identical(gyro_cli, tmp_path, options):
    marks = options.get("driver") == "averaged"
    cols, summary, cli_marks = run_cli(gyro_cli, tmp_path, "cardan", options, marks=marks)
    r = gyro.cardan(**options, marks=marks)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)
    if marks:
        assert_identical(cli_marks, r.marks)


@pytest.mark.parametrize("options", [{}, {"omega_range": "0.5:6:12", "mu": 0.0, "R": 2.0}],
                         ids=["defaults", "grid"])
def test_fluid_top_identical(gyro_cli, tmp_path, options):
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "fluid-top", options)
    r = gyro.fluid_top(**options)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)


def test_estimate_delta_identical(gyro_cli, tmp_path):
    # a fixed-base record one day long at 60 deg (longer than a node spacing T/2 = 13.9 h), every 5 min
    rec = gyro.horizon(delta=1e-4, tilt0_arcmin=1.0, t_end=86400.0, dt_out=300.0).columns
    f = tmp_path / "record.csv"
    f.write_text("t,azimuth_error\n" + "".join(f"{float(t)!r},{float(a)!r}\n" for t, a in zip(rec["t"], rec["azimuth_error"])))
    summary = tmp_path / "estimate.json"
    subprocess.run([gyro_cli, "horizon", "--estimate-delta", str(f), "--latitude-deg", "60", "--summary",
                    str(summary)], check=True, capture_output=True)
    r = gyro.estimate_delta(rec["t"], rec["azimuth_error"], latitude_deg=60.0)
    assert r.columns == {}
    assert_summary(json.loads(summary.read_text()), r.summary)
