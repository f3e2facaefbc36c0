"""gyro.cardan/horizon/gyrocompass/fluid_top/sweep return the numbers the CLI writes, bit for bit, for the same
options: they run the CLI's own subcommand in-process, and the arrays are the doubles it passed to its CSV writer.

The CLI writes max_digits10 (17) significant digits, which read back as the same double; the columns are
compared with np.array_equal (no tolerance), their names and order too, and the summary's values item by item in
the CLI's order (but the wall time). The cases cover every driver family (DOP853, Taylor by --driver auto at the
default rtol, CVODE and ARKODE), the averaged driver and the curves, the horizon on the WGS-84 Earth, replaying a
logged track and following helm orders, a Floquet grid, the estimator and a sweep.
"""

import csv
import json
import math
import subprocess

import numpy as np
import pytest

import gyro


def cli_args(options):
    args = []
    for k, v in options.items():
        if v is True:
            args.append(f"--{k.replace('_', '-')}")
        else:
            args += [f"--{k.replace('_', '-')}", repr(v) if isinstance(v, float) else str(v)]
    return args


def run_cli(cli, tmp_path, sub, options, marks=False):
    out, summary = tmp_path / "out.csv", tmp_path / "summary.json"
    args = [cli, sub, "--out", str(out), "--summary", str(summary)] + cli_args(options)
    if marks:
        args += ["--marks", str(tmp_path / "marks.csv")]
    subprocess.run(args, check=True, capture_output=True)
    read = lambda f: np.genfromtxt(f, delimiter=",", names=True, ndmin=1)
    return read(out), json.loads(summary.read_text()), (read(tmp_path / "marks.csv") if marks else None)


def csv_text(path):
    """A CSV's columns as text, quoted fields read back (a failed grid point's message holds commas)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}


def assert_identical(cli_cols, columns, cli_text=None):
    # a CLI grid's rows end with each point's status and message: text, compared as the CSV's text (cli_text)
    names = [n for n in cli_cols.dtype.names if n not in ("status", "message")]
    text = [n for n in columns if n in ("status", "message")]
    assert names + text == list(columns)
    for name in names:
        assert columns[name].dtype == np.float64
        assert np.array_equal(cli_cols[name], columns[name], equal_nan=True), name  # the paper's series is nan at a pole
    for name in text:
        assert list(columns[name]) == cli_text[name], name


def assert_summary(cli_summary, summary):
    """The same machine keys in the same order with the same values (the CLI's JSON wraps them in its version, its
    display labels and its options). Non-finite numbers are null in the JSON."""
    cli = {k: v for k, v in cli_summary.items() if k not in ("gyro_version", "labels", "options")}
    assert list(cli) == list(summary)
    for key, expected in cli.items():
        value = summary[key]
        if key.startswith("wall_time"):
            continue
        if isinstance(value, float) and not math.isfinite(value):
            assert expected is None, key
        else:
            # (the JSON writes a whole double without a point, "2": it reads back as an int, equal)
            assert value == expected and isinstance(value, str) == isinstance(expected, str), (key, value, expected)


CARDAN = [
    {},  # --driver auto at rtol 1e-10: the Taylor driver
    {"push": "released", "t_end": 2.0, "dt_out": 1e-3, "driver": "dop853"},
    {"chi1": 0.5, "chi2": -0.25, "revolutions": 0.5, "rtol": 1e-8, "atol": 1e-10, "Omega": -3000.0},
    {"scenario": "earth", "t_end": 0.05, "driver": "dop853"},
    {"P": 1.3, "Q": 1.7, "R": 0.9, "S": 0.1, "a": 0.05, "phi": 0.9, "omega": 2.0, "Omega": 500.0,
     "alpha0": -0.4, "beta0": 0.6, "driver": "cvode-adams", "t_end": 0.5},
    {"driver": "arkode-verner65", "t_end": 0.05, "rtol": 1e-9, "atol": 1e-11},
]


@pytest.mark.parametrize("options", CARDAN, ids=lambda o: ",".join(o) or "defaults")
def test_cardan_identical(gyro_cli, tmp_path, options):
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "cardan", options)
    r = gyro.cardan(**options)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)
    assert r.marks is None


def test_cardan_defaults_run_taylor():
    assert gyro.cardan(t_end=0.01).summary["driver"].startswith("taylor")


def test_cardan_marks_identical(gyro_cli, tmp_path):
    options = {"push": "released", "t_end": 1.0, "driver": "dop853"}
    cols, summary, marks = run_cli(gyro_cli, tmp_path, "cardan", options, marks=True)
    r = gyro.cardan(**options, marks=True)
    assert_identical(cols, r.columns)
    assert_identical(marks, r.marks)
    assert_summary(summary, r.summary)
    assert len(r.marks["t"]) > 100  # a released gyro nutates: ~1180 loops per second, two marks each


CARDAN_MODES = [
    {"curve": "kinematic"},
    {"curve": "energy", "push": "released", "omega": 1.0, "Omega": 50.0},
    {"driver": "averaged", "t_end": 20.0},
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


TRACK = "t,lat_deg,lon_deg\n" + "".join(f"{60 * i},{60 + 0.001 * i!r},{5 + 0.0005 * i!r}\n" for i in range(40))

HORIZON = [
    {"speed": 10.0, "course_deg": 30.0, "manoeuvre": "turn", "manoeuvre_start": 600.0, "t_end": 3600.0,
     "dt_out": 30.0, "delta": 1e-4},
    {"speed": 8.0, "manoeuvre": "speed-change", "earth": "wgs84", "manoeuvre_start": 300.0, "t_end": 2000.0,
     "tilt0_arcmin": 5.0, "tilt0_azimuth_deg": 45.0, "latitude_deg": -35.0},
    {"trajectory": "track.csv", "dt_out": 30.0},
    {"speed": 8.0, "helm": "helm.csv", "t_end": 2400.0, "dt_out": 30.0, "delta": 1e-4},
]
HELM = "t,speed,course_deg\n600,8,20\n1200,8,-20\n1800,12,-20\n"  # a zig-zag with a speed change


@pytest.mark.parametrize("options", HORIZON, ids=["turn", "wgs84", "trajectory", "helm"])
def test_horizon_identical(gyro_cli, tmp_path, options):
    for key, text in (("trajectory", TRACK), ("helm", HELM)):
        if key in options:
            (tmp_path / options[key]).write_text(text)
            options = dict(options, **{key: str(tmp_path / options[key])})
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "horizon", options)
    r = gyro.horizon(**options)
    assert_identical(cols, r.columns)
    assert_summary(summary, r.summary)


GYROCOMPASS = [
    {"t_end": 50.0, "dt_out": 0.3, "x1_0": 0.1, "x4_0": -0.02, "mu": 0.3, "omega": 1.7, "atol": 1e-12},
    {},
    {"omega_range": "0.5:2.5:7", "mu": 0.2, "series": True, "threads": 1},
    {"speed_kn": 30.0, "circulation_min": 4.0, "latitude_deg": 70.0, "p": 0.02, "gravity": 9.81},
    {"mu_range": "0:1e200:3"},  # two of the three points fail: rows with their status and message
]


@pytest.mark.parametrize("options", GYROCOMPASS, ids=lambda o: ",".join(o) or "defaults")
def test_gyrocompass_identical(gyro_cli, tmp_path, options):
    cols, summary, _ = run_cli(gyro_cli, tmp_path, "gyrocompass", options)
    r = gyro.gyrocompass(**options)
    assert_identical(cols, r.columns, csv_text(tmp_path / "out.csv"))
    assert_summary(summary, r.summary)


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


SPEC = """command = "cardan"
keep = ["final_alpha_rad", "final_beta_rad"]
[fixed]
t-end = 0.05
driver = "dop853"
[grid]
beta0 = "0.1:0.4:3"
a = "0:0.2:2"
"""


def test_sweep_identical(gyro_cli, tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    out = tmp_path / "sweep.csv"
    subprocess.run([gyro_cli, "sweep", "--spec", str(spec), "--out", str(out), "--threads", "2"], check=True,
                   capture_output=True)
    lines = out.read_text().splitlines()
    r = gyro.sweep(spec=spec, threads=2)
    assert list(r.columns) == lines[1].split(",")
    rows = [line.split(",") for line in lines[2:]]
    assert len(rows) == 6 and len(r.columns["index"]) == 6
    for j, name in enumerate(r.columns):
        cli = [row[j] for row in rows]
        if r.columns[name].dtype == np.float64:
            assert np.array_equal(r.columns[name], np.array(cli, dtype=float)), name
        else:
            assert list(r.columns[name]) == cli, name
    assert list(r.columns["status"]) == ["ok"] * 6
    # a point's kept value is the single run's
    single = gyro.cardan(t_end=0.05, driver="dop853", beta0=0.25, a=0.2)
    k = int(np.flatnonzero((r.columns["beta0"] == 0.25) & (r.columns["a"] == 0.2))[0])
    assert r.columns["final_beta_rad"][k] == single.summary["final_beta_rad"]
    assert r.summary["points"] == 6
