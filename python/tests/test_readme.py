"""The README's Python example runs as it stands (extracted from the "## Python" section) and prints what its
comments say: the nutation frequency A, over a thousand marks, Phi(0.3, 0.2) and T = 2 pi (omega = 1 and
kappa^2 + cos^2 phi = 1 at a = 0), and a detuned compass's azimuth error after the turn (between 1e-6 and 0.1 rad)."""

import contextlib
import io
import math
import pathlib
import re

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_python_example():
    text = README.read_text()
    section = text[text.index("## Python\n") :]
    section = section[: section.index("\n## ", 1)]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 10
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(README), "exec"), {})
    lines = out.getvalue().split("\n")
    # A = Omega cos(beta0)/sqrt(P f(beta0)) at the defaults
    A = 1e4 * math.cos(0.2) / math.sqrt(1.2 * (1.5 - 1.1 * math.sin(0.2) ** 2))
    assert float(lines[0]) == A or abs(float(lines[0]) - A) <= 1e-12 * A
    assert int(lines[1].split()[0]) > 1000
    phi_value, T = map(float, lines[2].split())
    assert abs(phi_value - (-math.sin(0.5) * math.sin(0.2) - math.cos(0.5) * math.cos(0.3) * math.cos(0.2))) < 1e-15
    assert abs(T - 2 * math.pi) < 1e-15
    assert 1e-6 < float(lines[3]) < 0.1
