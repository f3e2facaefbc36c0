"""udp_test.py GYRO OUTDIR: `gyro horizon --nmea udp://127.0.0.1:PORT`, received on the loopback address only.

1. A receiver bound to 127.0.0.1 on a free port (the kernel's choice) collects the datagrams of a 60 s run at
   1 Hz with CSV rows every second: one sentence per datagram, each with its CR LF, parsed by
   pynmea2.parse(check=True) (the checksum verified); 61 groups of HDT, THS, ROT in that order (the loopback
   keeps order and loses nothing at this rate: a 1 MiB receive buffer holds the whole run); HDT's and THS's
   headings are the CSV's indicated_heading_deg rounded to two decimals (0.005 deg plus 1e-9); the summary
   counts 183 sentences sent and 0 refused.
2. With nobody listening on the port, the run completes (exit 0): the refused datagrams are counted in the
   summary and reported once on standard error, and the CSV is whole.
3. Malformed addresses are refused before the run by name (exit 2): no port, port 0, port 65536, a host name.
"""
import csv
import os
import socket
import subprocess
import sys

from nmea_support import THS, Report, pynmea2, summary_value

gyro, outdir = sys.argv[1:3]
os.makedirs(outdir, exist_ok=True)
report = Report()


# 1. a receiver on the loopback address
rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
rx.bind(("127.0.0.1", 0))
port = rx.getsockname()[1]
csv_path = os.path.join(outdir, "udp.csv")
run = subprocess.run([gyro, "horizon", "--speed", "10", "--manoeuvre", "turn", "--manoeuvre-start", "10",
                      "--turn-angle-deg", "40", "--t-end", "60", "--dt-out", "1", "--nmea",
                      f"udp://127.0.0.1:{port}", "--nmea-rate", "1", "--out", csv_path],
                     capture_output=True, text=True, timeout=60)
report(run.returncode == 0, f"the run to udp://127.0.0.1:{port} completes (exit {run.returncode}: {run.stderr.strip()})")
rx.settimeout(0.5)
datagrams = []
while True:
    try:
        datagrams.append(rx.recv(4096))
    except socket.timeout:
        break
rx.close()
report(len(datagrams) == 183, f"183 datagrams received (got {len(datagrams)})")
framed = all(d.endswith(b"\r\n") and d.count(b"\r\n") == 1 and d.startswith(b"$") for d in datagrams)
report(framed, "one sentence per datagram, each ending with CR LF")
msgs = []
for d in datagrams:
    try:
        msgs.append(pynmea2.parse(d.decode("ascii").rstrip("\r\n"), check=True))
    except pynmea2.ParseError as e:
        report(False, f"pynmea2 parses {d!r}: {e}")
kinds = [type(m).__name__ for m in msgs]
report(kinds == ["HDT", "THS", "ROT"] * 61, "the sentences come as HDT, THS, ROT, 61 times")
with open(csv_path, newline="") as f:
    rows = list(csv.DictReader(f))
report(len(rows) == 61, f"61 CSV rows (got {len(rows)})")
worst = 0.0
for k, row in enumerate(rows[: len(msgs) // 3]):
    h = float(row["indicated_heading_deg"])
    for m in msgs[3 * k: 3 * k + 2]:
        d = abs((float(m.heading) - h + 180) % 360 - 180)
        worst = max(worst, d)
report(worst <= 0.005 + 1e-9, f"HDT and THS headings equal the CSV's to the rounding (worst {worst:.3g} deg)")
report(all(m.mode == "S" for m in msgs if isinstance(m, THS)), "THS's mode is S (simulator)")
report(summary_value(run.stdout + run.stderr, "nmea sentences written") == "183", "the summary counts 183 sentences sent")
report(summary_value(run.stdout + run.stderr, "nmea datagrams refused") == "0", "and none refused")

# 2. nobody listening: a port just released by a socket bound to it
probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
probe.bind(("127.0.0.1", 0))
closed_port = probe.getsockname()[1]
probe.close()
csv2 = os.path.join(outdir, "udp_refused.csv")
run = subprocess.run([gyro, "horizon", "--t-end", "20", "--dt-out", "1", "--nmea", f"udp://127.0.0.1:{closed_port}",
                      "--out", csv2], capture_output=True, text=True, timeout=60)
refused = summary_value(run.stdout + run.stderr, "nmea datagrams refused")
report(run.returncode == 0, f"with nobody listening the run completes (exit {run.returncode})")
report(refused is not None and int(refused) > 0, f"the refused datagrams are counted ({refused})")
report(run.stderr.count("are refused (nobody listens there)") == 1, "and reported once on standard error")
with open(csv2, newline="") as f:
    report(len(list(csv.DictReader(f))) == 21, "the CSV is whole (21 rows)")

# 3. malformed addresses
for target in ("udp://127.0.0.1", "udp://127.0.0.1:0", "udp://127.0.0.1:65536", "udp://localhost:10110",
               "udp://127.0.0.1:10110x"):
    run = subprocess.run([gyro, "horizon", "--t-end", "10", "--nmea", target, "--out", os.path.join(outdir, "x.csv")],
                         capture_output=True, text=True, timeout=60)
    expected = f"nmea: expected udp://A.B.C.D:PORT with an IPv4 address and a port in 1..65535, got '{target}'"
    report(run.returncode == 2 and expected in run.stderr, f"{target} is refused by name (exit {run.returncode})")

report.exit()
