"""The CLI's subcommands as Python functions: one command, two front ends.

gyro.cardan(beta0=0.3, driver="taylor") runs `gyro cardan --beta0 0.3 --driver taylor` in-process (the extension's
_run: the CLI's own set-up, parse, checks and run, under a context that keeps every record), so the options, their
defaults, checks and messages, the drivers and the columns are the CLI's by construction; nothing of them is
repeated here. A keyword is the long option with '-' -> '_'; floats go as their shortest round-trip repr (the same
double), flags as True/False. The functions' signatures and docstrings are made from the subcommands' options.
"""

import csv
import inspect
import io
import numbers
import os
import tempfile
import typing

import numpy as np

try:
    from . import _gyro
except ImportError:  # loaded beside the built extension (the stub generator, python/CMakeLists.txt)
    import _gyro


class Result:
    """A run's output: columns (the CSV's column names -> numpy float64 arrays, the numbers the CLI writes),
    summary (the summary's machine keys -> float, int or str) and marks (cardan with marks=True: the marked
    points' columns t, alpha, beta, kind, F; else None)."""

    def __init__(self, columns: dict, summary: dict, marks: typing.Optional[dict] = None):
        self.columns = columns
        self.summary = summary
        self.marks = marks

    def __repr__(self):
        n = len(next(iter(self.columns.values()))) if self.columns else 0
        return f"Result({n} rows: {', '.join(self.columns)})"


# what only the CLI has: where its files go (the Result holds what they would), its help; and the NMEA stream
# and a sweep's resume (files by nature). marks: True here, its columns come back as Result.marks.
_CLI_ONLY = {"help", "out", "summary", "nmea", "nmea-rate", "resume"}
_OUTPUTS = {"marks"}
_PY_TYPES = {"FLOAT": float, "INT": int, "UINT": int, "TEXT": str}


class _Option:
    def __init__(self, name, flag, default, type_name, description):
        self.name, self.flag, self.description = name, flag, description
        self.key = name.replace("-", "_")
        base = type_name.split(":")[0].split(" ")[0]
        self.type = bool if flag or name in _OUTPUTS else _PY_TYPES.get(base, str)
        self.default = False if self.type is bool else _default(self.type, default)

    def arguments(self, fn, value):
        """The option's arguments for `value` (TypeError naming the keyword for a value of the wrong type)."""
        if value is None:
            return []
        if self.type is bool:
            if not isinstance(value, (bool, np.bool_)):
                raise TypeError(f"{fn}(): {self.key} expects True or False, got {value!r}")
            if not value:
                return []
            return [f"--{self.name}", self.name] if self.name in _OUTPUTS else [f"--{self.name}"]
        if self.type is float and isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
            return [f"--{self.name}", repr(float(value))]  # shortest round-trip: the same double
        if self.type is int and isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_)):
            return [f"--{self.name}", str(int(value))]
        if self.type is str and isinstance(value, (str, os.PathLike)):
            return [f"--{self.name}", os.fspath(value)]
        raise TypeError(f"{fn}(): {self.key} expects {self.type.__name__}, got {type(value).__name__} {value!r}")


def _default(kind, text):
    if text == "":
        return None
    try:
        return kind(text)
    except ValueError:
        return text


def _options(command):
    return {o.key: o for o in map(lambda t: _Option(*t), _gyro._options(command)) if o.name not in _CLI_ONLY}


def _text_as_objects(columns):
    """A CSV's text columns (a grid point's status and message) come as lists: numpy object arrays, as a sweep's."""
    return {k: np.array(v, dtype=object) if isinstance(v, list) else v for k, v in columns.items()}


def _run(command, fn, options, kwargs, extra=()):
    args = list(extra)
    for key, value in kwargs.items():
        opt = options.get(key)
        if opt is None:
            raise TypeError(f"{fn}() got an unexpected keyword argument '{key}'")
        args += opt.arguments(fn, value)
    return _gyro._run(command, args)


def _signature(options):
    return inspect.Signature(
        [inspect.Parameter(o.key, inspect.Parameter.KEYWORD_ONLY, default=o.default, annotation=typing.Optional[o.type])
         for o in options.values()], return_annotation=Result)


def _doc(command, description, options, returns):
    lines = [f"{description[0].upper()}{description[1:]}: `gyro {command}` run in-process.", "",
             "Keyword arguments: the CLI's long options with '-' -> '_', the same defaults and checks (None: not",
             "given). ValueError for a bad value with gyro's message, TypeError for an unknown keyword or a value",
             "of the wrong type, gyro.SolverError for a solver failure, KeyboardInterrupt on Ctrl-C (the GIL is",
             "released during the run).", ""]
    for o in options.values():
        default = "" if o.default is None or o.default is False else f" (default {o.default!r})"
        what = "True: the marked points come back as Result.marks" if o.name in _OUTPUTS else o.description
        lines.append(f"  {o.key}: {what}{default}")
    return "\n".join(lines + ["", returns])


def _make(command, fn, returns):
    options = _options(command)
    description = dict(_gyro._commands())[command]

    def run(**kwargs):
        outputs, summary = _run(command, fn, options, kwargs, ["--out", "-"])
        return Result(_text_as_objects(outputs.get("-", {})), summary, outputs.get("marks"))

    run.__name__ = run.__qualname__ = fn
    run.__signature__ = _signature(options)
    run.__doc__ = _doc(command, description, options, returns)
    return run


cardan = _make("cardan", "cardan",
               "Returns a Result: .columns as `gyro cardan`'s CSV (a run: t [s], alpha, beta [rad], alpha_dot, "
               "beta_dot [rad/s], first_integral_residual [rad^2/s^2]; a curve: its columns), .summary, .marks.")
horizon = _make("horizon", "horizon",
                "Returns a Result: .columns as `gyro horizon`'s CSV (t [s], tilt_n, tilt_e, azimuth_error [rad], "
                "latitude_deg, longitude_deg [deg], ...), .summary.")
gyrocompass = _make("gyrocompass", "gyrocompass",
                    "Returns a Result: .columns as `gyro gyrocompass`'s CSV (with t_end: t [s], x1..x4; else the "
                    "Floquet rows omega, mu, a, b, abs_lambda_max, stable, ...), .summary.")
fluid_top = _make("fluid-top", "fluid_top",
                  "Returns a Result: .columns as `gyro fluid-top`'s CSV (omega [rad/s], stable, discriminant, "
                  "root1_re .. root3_im [-], sleeping_top_margin), .summary.")


def estimate_delta(t, azimuth_error, *, latitude_deg=None):
    """The generalized imbalance delta [rad] from a fixed-base azimuth record: `gyro horizon --estimate-delta FILE
    --latitude-deg LAT` on the record (t [s], azimuth_error [rad]) written as that file (exact: shortest
    round-trip floats). Returns a Result whose .summary is the CLI's (delta and its errors, the detection test,
    the pulsation period, ...); .columns is empty. ValueError with the CLI's message for a bad record or option."""
    with tempfile.TemporaryDirectory(prefix="gyro-estimate-") as d:
        path = os.path.join(d, "record.csv")
        with open(path, "w") as f:
            f.write("t,azimuth_error\n")
            f.writelines(_record_lines(np.asarray(t, dtype=float).ravel(),
                                       np.asarray(azimuth_error, dtype=float).ravel()))
        _, summary = _run("horizon", "estimate_delta", _HORIZON, {"latitude_deg": latitude_deg},
                          ["--estimate-delta", path])
    return Result({}, summary)


def _record_lines(t, a):
    for i in range(max(len(t), len(a))):  # rows of unequal length as they are: the CLI's reader names them
        yield ",".join(repr(float(v[i])) for v in (t, a) if i < len(v)) + "\n"


_HORIZON = _options("horizon")
_SWEEP = _options("sweep")


def sweep(**kwargs):
    outputs, summary = _run("sweep", "sweep", _SWEEP, kwargs, ["--out", "-"])
    lines = outputs.get("-", "").splitlines()
    rows = list(csv.reader(io.StringIO("\n".join(lines[1:]))))  # the banner first, then the header
    columns = {}
    if rows:
        header, body = rows[0], rows[1:]
        for j, name in enumerate(header):
            values = [r[j] for r in body]
            try:
                columns[name] = np.array([float(v) for v in values], dtype=np.float64)
            except ValueError:
                columns[name] = np.array(values, dtype=object)
    return Result(columns, summary)


sweep.__signature__ = _signature(_SWEEP)
sweep.__doc__ = _doc("sweep", dict(_gyro._commands())["sweep"], _SWEEP,
                     "Returns a Result: .columns the sweep's CSV as columns (index, the inputs, the kept results, "
                     "status, message: numbers as float64 arrays, text as object arrays), .summary the sweep's.")

__all__ = ["Result", "cardan", "horizon", "gyrocompass", "fluid_top", "estimate_delta", "sweep"]
