"""fmu_vs_cli.py cardan|gyrocompass FMU GYRO OUTDIR: fmpy simulates the FMU, the CLI (`gyro cardan`, or
`gyro gyrocompass --t-end`) runs the same case with --dt-out equal to fmpy's output interval, and the two CSVs
must agree at the same times.

Tolerance 1e-9 (relative to each column's largest value, at least 1): both run the same DOP853 at the same
tolerances from the same start with the same stop time, so they take the same steps, and the FMU reads each
communication point from the same dense output as the CLI reads its output times. What may differ is round-off:
fmpy forms a communication point as t + h, the CLI as t0 + k dt, which differ by an ulp of t at most, and the
dense output turns that into an ulp times the derivative. That is below 1e-15 here, six orders under 1e-9; a
different step sequence (a restart at communication points) or a parameter passed wrongly would differ by the
integration error (1e-10 and up) or by O(1)."""
import csv
import math
import subprocess
import sys

from fmpy import simulate_fmu

model, fmu, gyro, outdir = sys.argv[1:5]

# (case name, FMU start values, the same as CLI options, stop time, output interval, columns)
if model == "cardan":
    columns = ["alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"]
    cases = [
        # the defaults: one base revolution 2 pi/omega, the compensating push
        ("defaults", {}, [], 2 * math.pi, 0.01),
        ("released, other parameters",
         {"P": 1.3, "Q": 1.6, "R": 1.0, "S": 0.1, "a": 0.05, "phi": 0.8, "omega": 2.0, "Omega": 3000.0,
          "alpha0": -0.4, "beta0": 0.5, "push": 2, "rtol": 1e-11, "atol": 1e-13},
         ["--P", "1.3", "--Q", "1.6", "--R", "1.0", "--S", "0.1", "--a", "0.05", "--phi", "0.8", "--omega", "2.0",
          "--Omega", "3000", "--alpha0", "-0.4", "--beta0", "0.5", "--push", "released", "--rtol", "1e-11",
          "--atol", "1e-13"], 2 * math.pi / 2.0, 0.005),
        ("chi1 and chi2 given", {"push": 3, "chi1": 0.3, "chi2": -0.2, "Omega": -5000.0},
         ["--chi1", "0.3", "--chi2", "-0.2", "--Omega", "-5000"], 2 * math.pi, 0.01),
    ]
elif model == "gyrocompass":
    columns = ["x1", "x2", "x3", "x4"]
    cases = [
        # the defaults over five circulation periods 2 pi/omega
        ("defaults", {}, [], 5 * 2 * math.pi, 0.05),
        ("other parameters",
         {"g": 9.81, "nu": 1.2409e-3 * 100, "p": 0.02 * 20, "mu": 0.3, "omega": 0.9, "x1_0": 0.2, "x2_0": -0.01,
          "x3_0": 0.003, "x4_0": 0.05, "rtol": 1e-11, "atol": 1e-13},
         ["--g", "9.81", "--nu", repr(1.2409e-3 * 100), "--p", repr(0.02 * 20), "--mu", "0.3", "--omega", "0.9",
          "--x1-0", "0.2", "--x2-0", "-0.01", "--x3-0", "0.003", "--x4-0", "0.05", "--rtol", "1e-11",
          "--atol", "1e-13"], 5 * 2 * math.pi / 0.9, 0.1),
    ]
else:
    sys.exit(f"unknown model {model}")

failed = False
for index, (name, start, options, stop, dt) in enumerate(cases):
    res = simulate_fmu(fmu, start_values=start, stop_time=stop, output_interval=dt, output=columns)
    out = f"{outdir}/fmu_vs_cli_{model}_{index}.csv"
    if model == "cardan":
        # the FMU integrates with DOP853; the CLI's --driver auto picks the Taylor driver at tight tolerances
        cmd = [gyro, "cardan", "--driver", "dop853", *options, "--t-end", repr(stop), "--dt-out", repr(dt), "--out", out]
    else:
        cmd = [gyro, "gyrocompass", *options, "--t-end", repr(stop), "--dt-out", repr(dt), "--out", out]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != len(res):
        print(f"{name}: the CLI wrote {len(rows)} rows, fmpy {len(res)}")
        failed = True
        continue
    worst_t = max(abs(float(r["t"]) - float(s["time"])) for r, s in zip(rows, res))
    worst = {}
    for c in columns:
        scale = max(1.0, max(abs(float(r[c])) for r in rows))
        worst[c] = max(abs(float(r[c]) - float(s[c])) for r, s in zip(rows, res)) / scale
    bad = worst_t > 1e-12 * stop or any(w > 1e-9 for w in worst.values())
    failed = failed or bad
    print(f"{'FAIL' if bad else 'ok'} {model} {name}: {len(rows)} rows to t = {float(rows[-1]['t']):.17g}, "
          f"max |dt| {worst_t:.3g}, max relative difference "
          + ", ".join(f"{c} {w:.3g}" for c, w in worst.items()))
    final = ", ".join(f"{c} {float(rows[-1][c]):.17g} / {float(res[-1][c]):.17g}" for c in columns[:2])
    print(f"   final CLI / FMU: {final}")
sys.exit(1 if failed else 0)
