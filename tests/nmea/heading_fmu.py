"""heading_fmu.py FMU GYRO OUTDIR: gyro_horizon.fmu's heading outputs (108-111) against gyro horizon's columns.

Speed and course held (10 m/s on 30 deg, a rhumb line) for 6 h from a start tilted by 1 arcmin, both at rtol 1e-12:
the FMU integrates the position with the compass, the CLI follows the closed-form rhumb line, and their tilts and
azimuth errors agree to 1e-9 rad (tests/fmu/horizon_fmu.py). The heading error is the azimuth of H, whose
difference between the two is of that size: 1e-9 rad = 5.7e-8 deg, so 1e-7 deg on every heading output, with
headings compared on the circle; the speed error is a closed form of the position and velocity, which agree to
~1e-12 relative: also within 1e-7 deg. The tilted start makes the heading error oscillate (~0.05 deg) around the
speed error (2.3 deg here), so a wrong sign or a swapped output cannot pass. At rest the true heading is the course
input. The same comparison runs with the parameter earth = wgs84 against gyro horizon --earth wgs84."""
import csv
import subprocess
import sys

from fmpy import simulate_fmu

fmu, gyro, outdir = sys.argv[1:4]
failed = False


def report(ok, what):
    global failed
    failed = failed or not ok
    print(f"{'ok' if ok else 'FAIL'} {what}")


def circular(a, b):
    return abs((a - b + 180) % 360 - 180)


cols = ["indicated_heading_deg", "true_heading_deg", "heading_error_deg", "speed_error_deg"]
stop, dt = 6 * 3600.0, 600.0


def held_inputs(earth):
    """The FMU with parameter earth = sphere (1) or wgs84 (2) against gyro horizon --earth; the rows of both."""
    start = {"latitude_deg": 60.0, "longitude_deg": 5.0, "tilt0_arcmin": 1.0, "tilt0_azimuth_deg": 30.0,
             "rtol": 1e-12, "speed": 10.0, "course_deg": 30.0, "earth": {"sphere": 1, "wgs84": 2}[earth]}
    res = simulate_fmu(fmu, start_values=start, stop_time=stop, output_interval=dt, output=cols)
    out = f"{outdir}/heading_fmu_cli_{earth}.csv"
    subprocess.run([gyro, "horizon", "--latitude-deg", "60", "--longitude-deg", "5", "--tilt0-arcmin", "1",
                    "--tilt0-azimuth-deg", "30", "--rtol", "1e-12", "--speed", "10", "--course-deg", "30",
                    "--earth", earth, "--t-end", repr(stop), "--dt-out", repr(dt), "--out", out], check=True,
                   stderr=subprocess.DEVNULL)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    report(len(rows) == len(res), f"{earth}: {len(rows)} CLI rows, {len(res)} FMU rows")
    if len(rows) == len(res):
        worst = {c: max(circular(float(r[c]), float(s[c])) for r, s in zip(rows, res)) for c in cols}
        swing = max(float(r["heading_error_deg"]) for r in rows) - min(float(r["heading_error_deg"]) for r in rows)
        report(all(w <= 1e-7 for w in worst.values()) and swing > 0.01,
               f"{earth}, held inputs over 6 h: max difference " + ", ".join(f"{c} {w:.3g} deg" for c, w in worst.items())
               + f"; heading error swings {swing:.3g} deg")
    return res


# on WGS-84 (the CLI's helm-steered rhumb line, the FMU's integrated position) the same agreement holds, and the
# ellipsoid's speed error differs from the sphere's by ~e^2 of it (~0.01 deg here), far beyond 1e-7 deg
sphere, wgs84 = held_inputs("sphere"), held_inputs("wgs84")
gap = min(abs(float(a) - float(b)) for a, b in zip(sphere["speed_error_deg"], wgs84["speed_error_deg"]))
report(gap > 1e-4, f"the earth parameter takes effect: the speed errors differ by >= {gap:.3g} deg")

rest = simulate_fmu(fmu, start_values={"latitude_deg": 45.0, "speed": 0.0, "course_deg": 123.0}, stop_time=600,
                    output_interval=60, output=cols)
report(all(abs(float(x) - 123) < 1e-12 for x in rest["true_heading_deg"])
       and all(abs(float(x)) < 1e-9 for x in rest["heading_error_deg"])
       and all(float(x) == 0 for x in rest["speed_error_deg"]),
       "at rest: the true heading is the course input, no heading or speed error")
sys.exit(1 if failed else 0)
