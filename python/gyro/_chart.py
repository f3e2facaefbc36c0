"""Stability charts as 2-D arrays, from gyro.gyrocompass's Floquet grid."""

import numpy as np

from ._commands import gyrocompass


def _axis(spec):
    lo, hi, n = spec
    return f"{float(lo)!r}:{float(hi)!r}:{int(n)}"


def stability_chart(axis, x, mu, **options):
    """The Floquet stability chart of the gyrocompass (2.1) on a grid, as 2-D arrays.

    axis: 'omega' (the circulation frequency [rad/s]) or 'p' (the compass frequency [rad/s]), with x = (lo, hi, n)
    its grid; mu = (lo, hi, n) the grid of the circulation parameter [-]. The remaining keyword arguments are
    gyro.gyrocompass's (g, nu, the fixed one of p and omega, speed_kn, circulation_min, latitude_deg, rtol,
    threads ...).

    Returns a dict of arrays of shape (n_mu, n_x): 'mu', 'x' (omega or p), 'p', 'omega', 'abs_lambda_max',
    'kind' (0 stable, 1 real pair: parametric, 2 complex quadruplet: combination), 'stable' and 'criterion_41'
    (1 where the paper's |Re lambda| < 1 calls the point stable), 'a', 'b' (the invariants (3.2)); and 'axis'
    ('omega' or 'p').
    """
    if axis not in ("omega", "p"):
        raise ValueError(f"axis: expected omega or p, got {axis!r}")
    spec = x
    r = gyrocompass(mu_range=_axis(mu), **{f"{axis}_range": _axis(spec)}, **options)
    n_mu, n_x = int(mu[2]), int(spec[2])
    # gyro gyrocompass's rows run omega fastest, then mu, then p
    shape = lambda v: v.reshape(n_mu, n_x) if axis == "omega" else v.reshape(n_x, n_mu).T
    out = {k: shape(np.asarray(r.columns[k])) for k in
           ("mu", "p", "omega", "abs_lambda_max", "kind", "stable", "criterion_41", "a", "b")}
    out["x"] = out[axis]
    out["axis"] = axis
    return out
