"""What the NMEA tests share: pynmea2 (required: the tests fail, never skip, without it), its THS sentence, the
ok/FAIL report and the run summary's values."""
import sys
from decimal import Decimal

try:
    import pynmea2
except ImportError:
    print("pynmea2 is missing from .venv: run scripts/setup.sh (it installs scripts/requirements.txt)")
    sys.exit(1)


class THS(pynmea2.TalkerSentence):
    """True heading and status (IEC 61162-1): heading, mode indicator (A, E, M, S, V). pynmea2 1.19 has no THS
    class; declared with pynmea2's own extension mechanism, so the framing and the checksum are still pynmea2's."""
    fields = (("Heading", "heading", Decimal), ("Mode indicator", "mode"))


class Report:
    """Prints ok/FAIL per check; exit() ends the test with status 1 if any failed."""

    def __init__(self):
        self.failed = False

    def __call__(self, ok, what):
        self.failed = self.failed or not ok
        print(f"{'ok' if ok else 'FAIL'} {what}")

    def exit(self):
        sys.exit(1 if self.failed else 0)


def summary_value(text, key):
    """A value of gyro's run report (printed on standard error with the summary): the last word of its line."""
    for line in text.splitlines():
        if line.strip().startswith(key):
            return line.split()[-1]
    return None
