"""track_replay_test.py GYRO OUTDIR: `gyro horizon --trajectory` replays generated logs of an analytic route.

The route: a zig-zag with a speed change through gyro's helm (`gyro horizon --helm`: from 60 N 5 E at 8 m/s on 0 deg,
course orders +-10 deg every 600 s and 12 m/s at 1800 s, each a ramp over 120 s), its latitude_deg and longitude_deg
columns every 10 s; the log generated here from them: GGA, RMC (course over ground = the route's true heading) and
HDT every 10 s from 23:40:00 (it crosses midnight), positions with Gaussian noise sigma = 3 m north and east
(random.Random(16)), every generated sentence checked with pynmea2 (an independent parser) first.

1. The replay (--track-smoothing-s 10) matches the route's heading error (the ideal compass's: the speed error of
   the smoothed velocity) within the tolerance of gyro/models/track.hpp: velocity noise
   sigma_v = sigma sqrt(dt / (12 tau^3)) per component, a bias of at most 2 a tau at the ramps' ends
   (a = 12 m/s x 20 deg / 120 s, the largest jump of the acceleration), and |grad delta| <= 1/(R U cos(lat) - v): (5 sqrt(2) sigma_v + 2 a tau)/D, without the
   first and last 3 tau (a smoothing spline's ends); the summary counts 361 fixes and no bad line.
2. The same fixes as a CSV (t,lat_deg,lon_deg) replay to the same columns as the NMEA log, within the log's rounding
   (5 decimals of minutes, 1.9 cm: a uniform noise of 0.53 cm through the same bound, 3e-4 deg).
3. A corrupted log (3 bad checksums, 2 truncated lines, a fix whose time goes backwards: 6 bad of 1083 lines) runs,
   counts them in the summary and names each line on standard error; one with 12 % of its lines corrupted is refused
   (exit 2, "at most 10 % bad lines"); a gap of 110 s is refused (exit 2, "fixes at most 60 s apart"); so is a
   --t-end beyond the last fix.
"""
import csv
import math
import os
import random
import subprocess
import sys

from nmea_support import Report, pynmea2, summary_value

gyro, outdir = sys.argv[1:3]
os.makedirs(outdir, exist_ok=True)
report = Report()
R, U = 6.371e6, 7.292115e-5


def run(*args):
    return subprocess.run([gyro, "horizon", *args], capture_output=True, text=True, timeout=120)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def sentence(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return f"${body}*{c:02X}"


def ddmm(deg, lat):
    total = round(abs(deg) * 60 * 1e5) / 1e5  # minutes, to the 5 decimals written
    whole = math.floor(total / 60)
    minutes = total - 60 * whole
    hemi = ("N" if deg >= 0 else "S") if lat else ("E" if deg >= 0 else "W")
    return f"{whole:02d}{minutes:08.5f},{hemi}" if lat else f"{whole:03d}{minutes:08.5f},{hemi}"


def hhmmss(tod):
    h, m = int(tod // 3600), int(tod % 3600 // 60)
    return f"{h:02d}{m:02d}{tod - 3600 * h - 60 * m:05.2f}"


# the analytic route and its compass
tau, sigma, dt = 10.0, 3.0, 10.0
helm = os.path.join(outdir, "track_zigzag_helm.csv")
with open(helm, "w") as f:
    f.write("t,speed,course_deg\n600,8,10\n1200,8,-10\n1800,12,-10\n2400,12,10\n3000,12,-10\n")
route = ["--speed", "8", "--course-deg", "0", "--latitude-deg", "60", "--longitude-deg", "5", "--helm", helm,
         "--helm-smoothing-s", "120"]
analytic_csv = os.path.join(outdir, "track_analytic.csv")
r = run(*route, "--t-end", "3600", "--dt-out", "10", "--out", analytic_csv)
report(r.returncode == 0, f"the analytic route runs (exit {r.returncode})")
analytic = rows(analytic_csv)

rng = random.Random(16)
fixes = []  # (t, lat_deg, lon_deg, sog, cog, heading)
for row in analytic:
    t, lat, lon = float(row["t"]), float(row["latitude_deg"]), float(row["longitude_deg"])
    lat_n = lat + math.degrees(rng.gauss(0, sigma) / R)
    lon_n = lon + math.degrees(rng.gauss(0, sigma) / (R * math.cos(math.radians(lat))))
    fixes.append((t, lat_n, lon_n, float(row["true_heading_deg"]), float(row["true_heading_deg"])))


def epoch(t, lat, lon, cog, heading):
    tod = (85200 + t) % 86400
    return [sentence(f"GPGGA,{hhmmss(tod)},{ddmm(lat, True)},{ddmm(lon, False)},1,09,0.9,12.0,M,40.0,M,,"),
            sentence(f"GPRMC,{hhmmss(tod)},A,{ddmm(lat, True)},{ddmm(lon, False)},,{cog:.2f},151226,,"),
            sentence(f"HEHDT,{heading:.2f},T")]


lines = [s for f in fixes for s in epoch(*f)]
parsed = 0
for s in lines:
    try:
        pynmea2.parse(s, check=True)
        parsed += 1
    except pynmea2.ParseError as e:
        report(False, f"pynmea2 parses the generated {s}: {e}")
report(parsed == len(lines) == 3 * 361, f"pynmea2 parses all {len(lines)} generated sentences")


def write(name, text_lines):
    path = os.path.join(outdir, name)
    with open(path, "w", newline="") as f:
        f.write("".join(l + "\r\n" for l in text_lines))
    return path


# 1. the replay against the analytic route
log = write("track.nmea", lines)
replay_csv = os.path.join(outdir, "track_replay.csv")
r = run("--trajectory", log, "--track-smoothing-s", str(tau), "--dt-out", "10", "--out", replay_csv)
report(r.returncode == 0, f"the NMEA log replays (exit {r.returncode}: {r.stderr.strip()[-300:]})")
out = r.stdout + r.stderr
report(summary_value(out, "trajectory fixes") == "361" and summary_value(out, "trajectory bad lines") == "0",
       "the summary counts 361 fixes and no bad line")
replay = rows(replay_csv) if r.returncode == 0 else []
sigma_v = sigma * math.sqrt(dt / (12 * tau ** 3))
a = 12 * math.radians(20) / 120
D = R * U * math.cos(math.radians(60.5)) - 12  # the route stays below 60.5 N
tol = math.degrees((5 * math.sqrt(2) * sigma_v + 2 * a * tau) / D)
report(len(replay) == len(analytic) == 361, f"361 rows each (replay {len(replay)})")
skip = int(3 * tau / dt)
if len(replay) == len(analytic):
    worst = max(abs(float(x["heading_error_deg"]) - float(y["heading_error_deg"]))
                for x, y in list(zip(replay, analytic))[skip:-skip])
    report(worst <= tol, f"the replay's heading error is the route's within {tol:.3g} deg (worst {worst:.3g} deg)")
    tilt = max(math.hypot(float(x["tilt_n"]), float(x["tilt_e"])) for x in replay)
    report(tilt < 1e-9, f"the replayed ideal compass stays ideal (max tilt {tilt:.2g} rad)")

# 2. the same fixes as a CSV
csv_path = os.path.join(outdir, "track.csv")
with open(csv_path, "w") as f:
    f.write("t,lat_deg,lon_deg,heading_deg\n")
    for fx in fixes:
        f.write(f"{fx[0]!r},{fx[1]!r},{fx[2]!r},{fx[4]!r}\n")
replay_csv2 = os.path.join(outdir, "track_replay_csv.csv")
r = run("--trajectory", csv_path, "--track-smoothing-s", str(tau), "--dt-out", "10", "--out", replay_csv2)
report(r.returncode == 0, f"the CSV track replays (exit {r.returncode})")
if r.returncode == 0 and replay:
    worst = max(abs(float(x["heading_error_deg"]) - float(y["heading_error_deg"])) for x, y in zip(rows(replay_csv2), replay))
    # the log's rounding is uniform noise of 1852 m * 1e-5 / sqrt(12) = 0.53 cm on the fixes: through the
    # same bound as the replay's, 5 sqrt(2) sigma_q sqrt(dt / (12 tau^3)) / D
    sigma_q = 1852 * 1e-5 / math.sqrt(12)
    tol_q = math.degrees(5 * math.sqrt(2) * sigma_q * math.sqrt(dt / (12 * tau ** 3)) / D)
    report(worst <= tol_q, f"and gives the NMEA log's heading error within its rounding's {tol_q:.2g} deg "
                           f"(worst difference {worst:.2g} deg)")

# 3. corrupted logs
bad = list(lines)
for i in (30, 301, 602):  # bad checksums: the checksum's last digit changed
    bad[i] = bad[i][:-1] + ("0" if bad[i][-1] != "0" else "1")
for i in (400, 700):  # truncated
    bad[i] = bad[i][:25]
bad.insert(900, epoch(*fixes[100])[0])  # a GGA of t = 1000 s after t = 2990 s: the time goes backwards
path = write("track_bad.nmea", bad)
r = run("--trajectory", path, "--track-smoothing-s", str(tau), "--dt-out", "10", "--out",
        os.path.join(outdir, "track_bad.csv"))
out = r.stdout + r.stderr
report(r.returncode == 0 and summary_value(out, "trajectory bad lines") == "6",
       f"a log with 6 bad lines runs and counts them (exit {r.returncode}, {summary_value(out, 'trajectory bad lines')})")
named = [f"track_bad.nmea:{n}:" for n in (31, 302, 401, 603, 701, 901)]
report(all(n in r.stderr for n in named), "each bad line is named on standard error with its number")
report("checksum" in r.stderr and "truncated" in r.stderr and "goes back" in r.stderr,
       "with its reason (checksum, truncated, time going back)")

worse = list(lines)
for i in range(0, len(worse), 8):  # 12.5 % of the lines
    worse[i] = worse[i][:-1] + ("0" if worse[i][-1] != "0" else "1")
r = run("--trajectory", write("track_worse.nmea", worse), "--out", os.path.join(outdir, "x.csv"))
report(r.returncode == 2 and "at most 10 % bad lines" in r.stderr, f"a log with 12.5 % bad lines is refused (exit {r.returncode})")

gap = lines[: 3 * 150] + lines[3 * 160:]
r = run("--trajectory", write("track_gap.nmea", gap), "--out", os.path.join(outdir, "x.csv"))
report(r.returncode == 2 and "fixes at most 60 s apart" in r.stderr and "a gap of 110 s" in r.stderr,
       f"a gap of 110 s is refused by name (exit {r.returncode})")
r = run("--trajectory", log, "--t-end", "4000", "--out", os.path.join(outdir, "x.csv"))
report(r.returncode == 2 and "t-end: expected a time <= the track's last fix at 3600 s, got 4000" in r.stderr,
       f"a --t-end beyond the last fix is refused (exit {r.returncode})")
report.exit()
