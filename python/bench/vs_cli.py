"""The package's runs against the CLI's for the same options, side by side in one run of this script (the same
machine, the same load): python python/bench/vs_cli.py build/apps/gyro (with the package importable).

Two ratios a case: the whole call (the package in-process against a `gyro` process writing its CSV to /dev/null)
and, where the summary has it, the integration loop's own wall time (its polls and its rows: the package keeps
doubles, the CLI formats text). Each figure is the minimum of 5 (7) repetitions. docs/python.md quotes them."""

import json
import os
import subprocess
import sys
import tempfile
import time

import gyro

CASES = [  # name, CLI arguments, the package's call
    ("cardan dop853 t_end=20 (1001 rows)", ["cardan", "--driver", "dop853", "--t-end", "20.0"],
     lambda: gyro.cardan(driver="dop853", t_end=20.0)),
    ("cardan taylor t_end=20 (1001 rows)", ["cardan", "--t-end", "20.0"], lambda: gyro.cardan(t_end=20.0)),
    ("horizon 1 day (1441 rows)", ["horizon", "--t-end", "86400.0"], lambda: gyro.horizon(t_end=86400.0)),
    ("gyrocompass Floquet, 200 points, 1 thread", ["gyrocompass", "--omega-range", "0.5:2.5:200", "--threads", "1"],
     lambda: gyro.gyrocompass(omega_range="0.5:2.5:200", threads=1)),
    ("cardan t_end=1e-3 (a call's fixed cost)", ["cardan", "--t-end", "0.001", "--driver", "dop853"],
     lambda: gyro.cardan(t_end=0.001, driver="dop853")),
]


def fastest(f, n):
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def loop_wall(cli, args, call, n=7):
    cli_best, py_best = float("inf"), float("inf")
    for _ in range(n):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([cli, *args, "--out", os.devnull, "--summary", f"{d}/s.json"], check=True,
                           capture_output=True)
            j = json.load(open(f"{d}/s.json"))
        wall = [v for k, v in j.items() if k.startswith("wall")]
        if not wall:
            return None
        cli_best = min(cli_best, wall[0])
        py_best = min(py_best, call().summary["wall_time_s"])
    return cli_best, py_best


def main(cli):
    for name, args, call in CASES:
        c = fastest(lambda: subprocess.run([cli, *args, "--out", os.devnull], check=True, capture_output=True), 5)
        p = fastest(call, 5)
        line = f"{name:44s} call: CLI process {c * 1e3:8.2f} ms, package {p * 1e3:8.2f} ms, ratio {p / c:.3f}"
        w = loop_wall(cli, args, call) if not args[0] == "gyrocompass" else None
        if w:
            line += f"; loop: CLI {w[0] * 1e3:.2f} ms, package {w[1] * 1e3:.2f} ms, ratio {w[1] / w[0]:.3f}"
        print(line)


if __name__ == "__main__":
    main(sys.argv[1])
