"""nmea_test.py GYRO OUTDIR: `gyro horizon --nmea` read sentence by sentence by an independent parser (pynmea2).

1. A turn to starboard and one to port (1 deg/s, 10 m/s, at 60 N and 40 S), sentences at 2 Hz, CSV rows every
   second: every line ends with CR LF and has no other CR or LF, is at most 82 characters, parses with
   pynmea2.parse(check=True) (which verifies the checksum) and has the checksum computed here; the sentences
   come as HDT, THS, ROT at t = k/2 for k = 0 .. 2 t_end; HDT's and THS's headings are the CSV's
   indicated_heading_deg rounded to two decimals (0.005 deg, the rounding, plus 1e-9); THS's mode is S and
   ROT's status A.
2. ROT is the rate of the CSV's indicated heading: against its central difference over +-1 s (error h^2/6 of the
   third derivative, < 0.004 deg/min in a 1 deg/s turn, plus 0.005 deg/min of rounding: 0.02 deg/min), away from
   the turn's ends (where the heading's second derivative jumps), and its sign: > 0 (about +60 deg/min) in the
   starboard turn, written with a minus (about -60) in the port turn.
3. SIGINT stops a long run with exit status 130 and leaves only whole sentences.

pynmea2 1.19 has no THS class; it is declared here as a pynmea2.TalkerSentence (pynmea2's own extension
mechanism), so the framing and the checksum are still pynmea2's."""
import csv
import math
import os
import signal
import subprocess
import sys
import time
from decimal import Decimal

try:
    import pynmea2
except ImportError:
    print("pynmea2 is missing from .venv: run scripts/setup.sh (it installs scripts/requirements.txt)")
    sys.exit(1)


class THS(pynmea2.TalkerSentence):
    """True heading and status (IEC 61162-1): heading, mode indicator (A, E, M, S, V)."""
    fields = (("Heading", "heading", Decimal), ("Mode indicator", "mode"))


gyro, outdir = sys.argv[1:3]
os.makedirs(outdir, exist_ok=True)
failed = False


def report(ok, what):
    global failed
    failed = failed or not ok
    print(f"{'ok' if ok else 'FAIL'} {what}")


def xor(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return c


def circular(a, b):
    return abs((a - b + 180) % 360 - 180)


def parse_all(path):
    """The sentences of a file: (pynmea2 message, raw line); reports any framing or checksum fault."""
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\r\n")
    ok_end = lines[-1] == b""
    lines = lines[:-1]
    bad = [i for i, l in enumerate(lines) if b"\r" in l or b"\n" in l or len(l) + 2 > 82]
    msgs, bad_checksum, unparsed = [], 0, []
    for i, raw in enumerate(lines):
        s = raw.decode("ascii")
        try:
            m = pynmea2.parse(s, check=True)
        except pynmea2.ParseError as e:
            unparsed.append((i, s, str(e)))
            continue
        body, _, hh = s[1:].partition("*")
        if f"{xor(body):02X}" != hh:
            bad_checksum += 1
        msgs.append(m)
    return msgs, ok_end, bad, bad_checksum, unparsed


def run_turn(name, lat, angle, t_end=900, start=300):
    csv_path, nmea_path = f"{outdir}/{name}.csv", f"{outdir}/{name}.nmea"
    subprocess.run([gyro, "horizon", "--latitude-deg", str(lat), "--speed", "10", "--course-deg", "350",
                    "--manoeuvre", "turn", "--manoeuvre-start", str(start), "--turn-angle-deg", str(angle),
                    "--turn-rate-deg-s", "1", "--t-end", str(t_end), "--dt-out", "1", "--nmea", nmea_path,
                    "--nmea-rate", "2", "--out", csv_path], check=True, stderr=subprocess.DEVNULL)
    with open(csv_path) as f:
        rows = {round(float(r["t"]), 6): float(r["indicated_heading_deg"]) for r in csv.DictReader(f)}
    msgs, ok_end, bad, bad_checksum, unparsed = parse_all(nmea_path)
    n = 2 * t_end + 1
    report(ok_end and not bad and not bad_checksum and not unparsed and len(msgs) == 3 * n,
           f"{name}: {len(msgs)} sentences (expected {3 * n}) parse with checksums, CR LF, <= 82 characters"
           + (f"; unparsed {unparsed[:3]}" if unparsed else "") + (f"; bad lines {bad[:5]}" if bad else ""))
    if len(msgs) != 3 * n:
        return
    kinds = [m.sentence_type for m in msgs]
    report(kinds == ["HDT", "THS", "ROT"] * n and all(m.talker == "HE" for m in msgs),
           f"{name}: groups of $HEHDT, $HETHS, $HEROT")
    hdt, ths, rot = msgs[0::3], msgs[1::3], msgs[2::3]
    times = [k / 2 for k in range(n)]
    report(all(h.hdg_true == "T" for h in hdt) and all(t.mode == "S" for t in ths)
           and all(r.status == "A" for r in rot), f"{name}: HDT true, THS mode S, ROT status A")
    worst = max(circular(float(h.heading), rows[t]) for h, t in zip(hdt, times) if t in rows)
    same = all(h.heading == s.heading for h, s in zip(hdt, ths))
    report(worst <= 0.005 + 1e-9 and same,
           f"{name}: HDT = THS = the CSV's indicated heading to {worst:.4f} deg (rounding 0.005)")
    in_range = all(0 <= float(h.heading) < 360 for h in hdt)
    report(in_range, f"{name}: headings in [0, 360)")
    # ROT against the central difference of the CSV's heading, away from the turn's ends
    end = start + abs(angle)
    worst_rate, turning = 0.0, []
    for h, r, t in zip(hdt, rot, times):
        if t != int(t) or t - 1 not in rows or t + 1 not in rows:
            continue
        if min(abs(t - start), abs(t - end)) <= 1.5:
            continue
        fd = ((rows[t + 1] - rows[t - 1] + 180) % 360 - 180) / 2 * 60  # deg/min
        worst_rate = max(worst_rate, abs(float(r.rate_of_turn) - fd))
        if start + 2 < t < end - 2:
            turning.append(r)
    report(worst_rate <= 0.02, f"{name}: ROT = d(indicated heading)/dt to {worst_rate:.4f} deg/min (bound 0.02)")
    return turning


starboard = run_turn("nmea_starboard", 60, 90)
if starboard:
    rates = [float(r.rate_of_turn) for r in starboard]
    report(all(55 < x < 65 for x in rates) and not any(r.data[0].startswith("-") for r in starboard),
           f"starboard turn: ROT positive, {min(rates):.2f} .. {max(rates):.2f} deg/min (1 deg/s = 60)")
port = run_turn("nmea_port", -40, -90)
if port:
    rates = [float(r.rate_of_turn) for r in port]
    report(all(-65 < x < -55 for x in rates) and all(r.data[0].startswith("-") for r in port),
           f"port turn: ROT negative with a minus, {min(rates):.2f} .. {max(rates):.2f} deg/min")

# 3. SIGINT: exit status 130, whole sentences only
path = f"{outdir}/nmea_int.nmea"
# due east: a rhumb line that never reaches a pole (gyro refuses a t-end beyond that)
p = subprocess.Popen([gyro, "horizon", "--speed", "10", "--course-deg", "90", "--t-end", "1e9", "--dt-out", "1",
                      "--nmea", path, "--nmea-rate", "1", "--out", f"{outdir}/nmea_int.csv"], stderr=subprocess.DEVNULL)
time.sleep(0.5)
p.send_signal(signal.SIGINT)
rc = p.wait(timeout=60)
msgs, ok_end, bad, bad_checksum, unparsed = parse_all(path)
report(rc == 130 and ok_end and not bad and not bad_checksum and not unparsed and len(msgs) > 0
       and len(msgs) % 3 == 0,
       f"SIGINT: exit {rc}, {len(msgs)} whole sentences, the file ends with CR LF")
for f in (path, f"{outdir}/nmea_int.csv"):  # a second of a fast run is megabytes
    os.remove(f)

sys.exit(1 if failed else 0)
