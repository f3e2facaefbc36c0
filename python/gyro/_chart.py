"""Stability charts as 2-D arrays, from gyro.gyrocompass's Floquet grid."""

import numpy as np

from ._gyro import gyrocompass


def _axis(spec):
    lo, hi, n = spec
    return f"{float(lo)!r}:{float(hi)!r}:{int(n)}"


def stability_chart(*, mu, omega=None, p=None, **options):
    """The Floquet stability chart of the gyrocompass (2.1) on a grid, as 2-D arrays.

    mu: (lo, hi, n) of the circulation parameter [-]; exactly one of omega=(lo, hi, n) [rad/s] (the circulation
    frequency) or p=(lo, hi, n) [rad/s] (the compass frequency) is the other axis. The remaining keyword arguments
    are gyro.gyrocompass's (g, nu, p or omega for the fixed one, speed_kn, circulation_min, latitude_deg, rtol,
    threads ...).

    Returns a dict of arrays of shape (n_mu, n_x): 'mu', 'x' (omega or p), 'p', 'omega', 'abs_lambda_max',
    'kind' (0 stable, 1 real pair: parametric, 2 complex quadruplet: combination), 'stable' and 'criterion_41'
    (1 where the paper's |Re lambda| < 1 calls the point stable), 'a', 'b' (the invariants (3.2)); and 'axis'
    ('omega' or 'p').
    """
    if (omega is None) == (p is None):
        raise ValueError("stability_chart: expected exactly one of omega=(lo, hi, n) or p=(lo, hi, n)")
    axis = "omega" if omega is not None else "p"
    spec = omega if omega is not None else p
    r = gyrocompass(mu_range=_axis(mu), **{f"{axis}_range": _axis(spec)}, **options)
    n_mu, n_x = int(mu[2]), int(spec[2])
    # gyro gyrocompass's rows run omega fastest, then mu, then p
    shape = lambda v: v.reshape(n_mu, n_x) if axis == "omega" else v.reshape(n_x, n_mu).T
    out = {k: shape(np.asarray(r.columns[k])) for k in
           ("mu", "p", "omega", "abs_lambda_max", "kind", "stable", "criterion_41", "a", "b")}
    out["x"] = out[axis]
    out["axis"] = axis
    return out
