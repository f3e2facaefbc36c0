"""The papers' figures, drawn from gyro's own computation: ``python -m gyro.figures OUTDIR``.

Each figure has a data function (``*_data``: gyro's numbers behind it, parameters as keyword arguments so the
tests can run reduced versions) and a drawing function that writes OUTDIR/NAME.png and OUTDIR/NAME.svg with
matplotlib's Agg backend: axes with units, a legend, and a caption line naming the parameters.

Smolitsky (1967), the Cardan gyro on a rotating base:
    smolitsky_fig1   level lines of Phi in (alpha, beta) for kappa > 0, = 0, < 0, stationary points marked
    smolitsky_fig2   the types of motion: cusps, waves, loops (released, compensated, reversed push) with the
                     marked points of both kinds
    smolitsky_fig3   the potential well, K = 0, the marked trajectories of both kinds and the strip between them
    smolitsky_day    the averaged against the direct marked trajectory over an Earth day
Vasilenko & Yanishevsky (1968), the double-rotor gyrocompass in a circulation:
    vy_chart         the stability chart in (p/omega, mu): the tongues and the paper's (4.1) boundary
    vy_example       max |lambda| against p/omega at the paper's example (30 kn, 4 min, 70 deg)
Zhbanov (1962), the gyrohorizoncompass:
    zhbanov_pulsation  the fixed-base azimuth pulsation, its nodes every T/2 and the envelope of (6.6)
    zhbanov_drift      the antinode drift after a speed change against (6.7)
    zhbanov_turn       tilt and azimuth error through a turn: the ideal compass against a detuned one
"""

from __future__ import annotations

import math
import pathlib
import sys
import time

import numpy as np

import gyro

DEG = math.pi / 180
ARCMIN = DEG / 60
EARTH_RATE = 7.292115e-5  # U [rad/s], gyro's EarthParameters
SIDEREAL_DAY = 2 * math.pi / EARTH_RATE  # [s]


# ------------------------------------------------------------------------------------------------ Smolitsky


def smolitsky_fig1_data(*, phi=0.5, kappas=(0.35, 0.0, -0.35), n=241):
    """Phi(alpha, beta) on a grid for each kappa (a = kappa + sin phi), and gyro's stationary points."""
    alpha = np.linspace(-math.pi, math.pi, n)
    beta = np.linspace(-math.pi / 2, math.pi / 2, (n + 1) // 2)
    A, B = np.meshgrid(alpha, beta)
    panels = []
    for kappa in kappas:
        g = gyro.CardanGyro(gyro.CardanParameters(phi=phi, a=kappa + math.sin(phi)))
        Phi = np.vectorize(g.Phi)(A, B)
        panels.append({"kappa": g.kappa, "gyro": g, "Phi": Phi, "stationary": gyro.stationary_points(g)})
    return {"alpha": alpha, "beta": beta, "phi": phi, "panels": panels}


def smolitsky_fig2_data(*, Omega=30.0, t_end=1.5, alpha0=0.3, beta0=0.2):
    """Three pushes from (alpha0, beta0) at omega = 1: released (chi = 0: cusps), compensating (chi = chi*: waves
    of O(mu^2)) and reversed (chi = -chi*: loops), each a direct run with its marked points."""
    g = gyro.CardanGyro(gyro.CardanParameters(Omega=Omega))
    comp = gyro.CardanInitial.compensating(g, alpha0, beta0)
    period = 2 * math.pi / abs(g.nutation_frequency(beta0))
    dt_out = period / 200  # 200 rows per nutation cycle resolve the loops (the default t_end/1000 aliases them)
    runs = []
    for label, chi in [("released, chi = 0: cusps", (0.0, 0.0)),
                       ("compensating, chi = chi*: waves", (comp.chi1, comp.chi2)),
                       ("reversed, chi = -chi*: loops", (-comp.chi1, -comp.chi2))]:
        r = gyro.cardan(Omega=Omega, alpha0=alpha0, beta0=beta0, chi1=chi[0], chi2=chi[1], t_end=t_end,
                        dt_out=dt_out, marks=True)
        runs.append({"label": label, "chi": chi, "result": r})
    return {"Omega": Omega, "t_end": t_end, "mu": g.mu, "period": period, "runs": runs}


def smolitsky_fig3_data(*, Omega=200.0, alpha0=0.3, beta0=0.2, n=161):
    """The released gyro over one return time T: the potential well F <= F0 + ..., the function K and the
    energy trajectory K = 0, and the marked points of both kinds of a direct run."""
    par = gyro.CardanParameters(Omega=Omega)
    g = gyro.CardanGyro(par)
    ic = gyro.CardanInitial.released(alpha0, beta0)
    T = g.return_time()
    r = gyro.cardan(Omega=Omega, alpha0=alpha0, beta0=beta0, push="released", t_end=T, dt_out=T / 4000, marks=True)
    energy = gyro.cardan(Omega=Omega, alpha0=alpha0, beta0=beta0, push="released", curve="energy").columns
    m = r.marks
    span = 0.08
    alpha = np.linspace(alpha0 - span, alpha0 + span, n)
    beta = np.linspace(beta0 - span, beta0 + span, n)
    A, B = np.meshgrid(alpha, beta)
    margin = np.vectorize(lambda a, b: gyro.potential_well_margin(g, ic, a, b))(A, B)
    return {"gyro": g, "initial": ic, "Omega": Omega, "T": T, "run": r, "marks": m, "energy": energy,
            "alpha": alpha, "beta": beta, "margin": margin}


def smolitsky_day_data(*, t_end=SIDEREAL_DAY, Omega=2 * math.pi):
    """The Earth instrument (phi 60 deg, Earth rate) with its rotor slowed to Omega [rad/s] so that the direct
    run over a day stays short (mu = 1.2e-5 at one turn per second, 6.6e4 nutation cycles): the first-kind marked
    points of a direct run against the averaged driver's macro points, both from the released gyro."""
    e = gyro.CardanParameters.earth_instrument()
    opts = dict(P=e.P, Q=e.Q, R=e.R, S=e.S, a=e.a, phi=e.phi, omega=e.omega, Omega=Omega, push="released",
                t_end=t_end)
    direct = gyro.cardan(**opts, dt_out=t_end / 20, marks=True)
    averaged = gyro.cardan(**opts, driver="averaged")
    first = direct.marks["kind"] == 1
    d = {k: direct.marks[k][first] for k in ("t", "alpha", "beta")}
    return {"params": opts, "mu": e.omega / Omega, "direct": d, "direct_summary": direct.summary,
            "averaged": averaged.columns, "averaged_summary": averaged.summary}


# ------------------------------------------------------------------------------------- Vasilenko & Yanishevsky


def vy_chart_data(*, nu=0.3, omega=1.0, p=(0.05, 2.0, 196), mu=(0.0, 0.3, 31)):
    """The Floquet chart of (2.1) on a grid in (p, mu) at fixed nu, omega (nondimensional g = 1)."""
    return gyro.stability_chart("p", p, mu, nu=nu, omega=omega)


def vy_example_data(*, ratio=(0.05, 3.0, 591)):
    """The paper's example: 30 kn, a 4-minute circulation at 70 deg (mu = 0.097): max |lambda| on a p/omega grid."""
    omega = 2 * math.pi / 240
    lo, hi, n = ratio
    r = gyro.gyrocompass(speed_kn=30.0, circulation_min=4.0, latitude_deg=70.0,
                         p_range=f"{lo * omega!r}:{hi * omega!r}:{n}")
    c = r.columns
    return {"ratio": c["p"] / c["omega"], "abs_lambda_max": c["abs_lambda_max"], "kind": c["kind"],
            "criterion_41": c["criterion_41"], "mu": float(c["mu"][0]), "omega": float(c["omega"][0]),
            "nu": math.sqrt(9.81 / 6.371e6)}


# ------------------------------------------------------------------------------------------------ Zhbanov


def quadrature_amplitude(t, y, w):
    """sqrt(y^2 + (y'/w)^2): the amplitude of an oscillation of angular frequency w [rad/s] (y' by central
    differences)."""
    return np.hypot(y, np.gradient(y, t) / w)


def local_minima(t, y):
    """Times of the interior local minima of y, refined by a parabola through each minimum and its neighbours."""
    i = np.nonzero((y[1:-1] < y[:-2]) & (y[1:-1] <= y[2:]))[0] + 1
    out = []
    for k in i:
        y0, y1, y2 = y[k - 1], y[k], y[k + 1]
        h = t[k + 1] - t[k]
        den = y0 - 2 * y1 + y2
        out.append(t[k] + (0.5 * h * (y0 - y2) / den if den > 0 else 0.0))
    return np.array(out)


def pulsation_nodes(t, amp, window):
    """The nodes of a pulsating oscillation: the deepest local minimum of its amplitude within each group of minima
    closer than `window` [s] (near a node the beat of two unequal lines leaves a few shallow ripples), of those
    below half the largest amplitude."""
    cand = local_minima(t, amp)
    depth = np.interp(cand, t, amp)
    keep = depth < 0.5 * amp.max()
    cand, depth = cand[keep], depth[keep]
    nodes, group = [], []
    for c, dpt in zip(cand, depth):
        if group and c - group[-1][0] > window:
            nodes.append(min(group, key=lambda g: g[1])[0])
            group = []
        group.append((c, dpt))
    if group:
        nodes.append(min(group, key=lambda g: g[1])[0])
    return np.array(nodes)


def zhbanov_pulsation_data(*, latitude_deg=60.0, delta=2e-4, tilt0_arcmin=1.0, days=4.0, dt_out=120.0):
    """A compass on a fixed base with imbalance delta and a small initial tilt: the azimuth error, its amplitude
    about the Schuler frequency, the nodes (its minima) and the pulsation period (6.6)."""
    r = gyro.horizon(latitude_deg=latitude_deg, delta=delta, tilt0_arcmin=tilt0_arcmin, t_end=days * 86400.0,
                     dt_out=dt_out)
    t, az = r.columns["t"], r.columns["azimuth_error"]
    ws = 2 * math.pi / gyro.schuler_period()
    amp = quadrature_amplitude(t, az, ws)
    T = gyro.pulsation_period(latitude_deg, delta)
    nodes = pulsation_nodes(t, amp, 2 * gyro.schuler_period())
    return {"t": t, "azimuth_error": az, "amplitude": amp, "nodes": nodes, "T": T,
            "node_spacing": gyro.pulsation_node_spacing(latitude_deg, delta), "latitude_deg": latitude_deg,
            "delta": delta, "tilt0_arcmin": tilt0_arcmin}


def zhbanov_drift_data(*, latitude_deg=60.0, delta=1e-4, speed=5.0, speed_final=10.0, change_at=21600.0,
                       duration=300.0, t_end=43200.0, dt_out=60.0):
    """Two runs from the quasi-steady start, eastward: a steady run and one with a speed change; their azimuth
    errors' difference is the antinode drift, (6.7) its amplitude with v1 the absolute (Earth + ship) velocity."""
    common = dict(latitude_deg=latitude_deg, speed=speed, course_deg=90.0, delta=delta, start="steady", t_end=t_end,
                  dt_out=dt_out)
    steady = gyro.horizon(**common).columns
    change = gyro.horizon(**common, manoeuvre="speed-change", speed_final=speed_final, manoeuvre_start=change_at,
                          manoeuvre_duration=duration).columns
    v1 = EARTH_RATE * 6.371e6 * math.cos(latitude_deg * DEG) + speed  # eastward: the Earth's and the ship's [m/s]
    predicted = abs(gyro.antinode_drift(latitude_deg, delta, (speed_final - speed) / v1))
    return {"t": steady["t"], "drift": change["azimuth_error"] - steady["azimuth_error"], "predicted": predicted,
            "change_at": change_at, "duration": duration, "latitude_deg": latitude_deg, "delta": delta,
            "speed": speed, "speed_final": speed_final}


def zhbanov_turn_data(*, latitude_deg=60.0, speed=10.0, turn_angle_deg=120.0, turn_rate_deg_s=1.0,
                      turn_at=1800.0, detuning=0.01, t_end=4 * 3600.0, dt_out=10.0):
    """A starboard turn for the ideal compass and a detuned one (a relative error `detuning` of H/(a m R)), and the
    detuned compass without the turn: their difference is the turn's own effect. A detuned compass is no longer
    Schuler-tuned: the turn's velocity change dv (|dv| = 2 v sin(angle/2)) acts as an impulse on a Schuler
    oscillator, whose tilt then swings with amplitude ~ detuning |dv|/sqrt(g R) (first order in the detuning, a
    turn much shorter than the Schuler period)."""
    common = dict(latitude_deg=latitude_deg, speed=speed, turn_angle_deg=turn_angle_deg,
                  turn_rate_deg_s=turn_rate_deg_s, manoeuvre_start=turn_at, t_end=t_end, dt_out=dt_out)
    runs = {}
    for name, eps, man in (("ideal", 0.0, "turn"), ("detuned", detuning, "turn"), ("detuned, no turn", detuning,
                                                                                    "none")):
        c = gyro.horizon(**common, manoeuvre=man, detuning=eps).columns
        runs[name] = {k: c[k] for k in ("t", "tilt_n", "tilt_e", "azimuth_error")}
        runs[name]["tilt"] = np.hypot(c["tilt_n"], c["tilt_e"])
    d, n = runs["detuned"], runs["detuned, no turn"]
    turn_tilt = np.hypot(d["tilt_n"] - n["tilt_n"], d["tilt_e"] - n["tilt_e"])
    dv = 2 * speed * math.sin(turn_angle_deg * DEG / 2)
    return {"runs": runs, "turn_tilt": turn_tilt, "turn_azimuth": d["azimuth_error"] - n["azimuth_error"],
            "impulse_estimate": abs(detuning) * dv / math.sqrt(9.81 * 6.371e6), "detuning": detuning,
            "latitude_deg": latitude_deg, "speed": speed, "turn_angle_deg": turn_angle_deg,
            "turn_rate_deg_s": turn_rate_deg_s, "turn_at": turn_at}


# ------------------------------------------------------------------------------------------------ drawing


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "gyro"  # the SVGs' ids fixed: regenerating changes only what changed
    import matplotlib.pyplot as plt

    return plt


def _save(fig, outdir, name, caption):
    fig.text(0.01, 0.005, caption, fontsize=7.5, ha="left", va="bottom", wrap=True)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    paths = []
    for ext in ("png", "svg"):
        p = pathlib.Path(outdir) / f"{name}.{ext}"
        fig.savefig(p, dpi=110, metadata={"Date": None} if ext == "svg" else None)
        paths.append(p)
    _plt().close(fig)
    return paths


def draw_smolitsky_fig1(outdir, **kw):
    plt = _plt()
    d = smolitsky_fig1_data(**kw)
    fig, axes = plt.subplots(1, len(d["panels"]), figsize=(12, 4.2), sharey=True)
    marker = {"minimum": ("v", "tab:blue"), "maximum": ("^", "tab:red"), "saddle": ("X", "k")}
    for ax, pnl in zip(axes, d["panels"]):
        cs = ax.contour(d["alpha"], d["beta"], pnl["Phi"], levels=21, cmap="coolwarm", linewidths=0.9)
        ax.clabel(cs, cs.levels[::4], fontsize=6, fmt="%.2f")
        if abs(pnl["kappa"]) > 0:  # the separatrices |Phi| = |kappa| between open and closed lines
            ax.contour(d["alpha"], d["beta"], pnl["Phi"], levels=sorted([-abs(pnl["kappa"]), abs(pnl["kappa"])]),
                       colors="k", linewidths=1.6, linestyles="--")
        for kind in ("minimum", "maximum", "saddle"):
            pts = [s for s in pnl["stationary"] if s["type"] == kind]
            m, c = marker[kind]
            ax.plot([s["alpha"] for s in pts], [s["beta"] for s in pts], m, color=c, ms=9, label=kind, clip_on=False)
        sign = ">" if pnl["kappa"] > 1e-12 else "<" if pnl["kappa"] < -1e-12 else "="
        ax.set_title(f"kappa {sign} 0 (kappa = {pnl['kappa']:.2f})")
        ax.set_xlabel("alpha [rad]")
    axes[0].set_ylabel("beta [rad]")
    axes[-1].plot([], [], "k--", label="|Phi| = |kappa| (open / closed)")
    axes[-1].legend(loc="lower right", fontsize=7)
    return _save(fig, outdir, "smolitsky_fig1_phi_levels",
                 f"Smolitsky Fig. 1: level lines of Phi = kappa sin(beta) - cos(phi) cos(alpha) cos(beta), the "
                 f"kinematic trajectories (1.9); phi = {d['phi']} rad, kappa = a - sin(phi); markers: gyro's "
                 f"stationary points (section 2).")


def draw_smolitsky_fig2(outdir, **kw):
    plt = _plt()
    d = smolitsky_fig2_data(**kw)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, run in zip(axes, d["runs"]):
        c, m = run["result"].columns, run["result"].marks
        ax.plot(c["alpha"], c["beta"], lw=0.8, color="0.3", label="trajectory")
        k1, k2 = m["kind"] == 1, m["kind"] == 2
        ax.plot(m["alpha"][k1], m["beta"][k1], "o", ms=3.5, color="tab:blue", label="marked points, 1st kind (min F)")
        ax.plot(m["alpha"][k2], m["beta"][k2], "s", ms=3.5, color="tab:red", mfc="none",
                label="marked points, 2nd kind (max F)")
        ax.set_title(run["label"], fontsize=10)
        ax.set_xlabel("alpha [rad]")
        ax.set_ylabel("beta [rad]")
    axes[0].legend(fontsize=7, loc="best")
    return _save(fig, outdir, "smolitsky_fig2_motion_types",
                 f"Smolitsky Fig. 2: the types of motion from (0.3, 0.2) rad; P 1.2, Q 1.5, R 1.1, S 0.2, a 0, "
                 f"phi 0.5, omega 1 rad/s, Omega {d['Omega']:g} rad/s (mu = {d['mu']:.3g}), {d['t_end']:g} s "
                 f"(nutation period {d['period']:.3f} s), DOP853 rtol 1e-10.")


def draw_smolitsky_fig3(outdir, **kw):
    plt = _plt()
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    d = smolitsky_fig3_data(**kw)
    m, e, c = d["marks"], d["energy"], d["run"].columns
    k1, k2 = m["kind"] == 1, m["kind"] == 2
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.4))
    for ax, detail in zip(axes, (False, True)):
        if detail:
            ax.contourf(d["alpha"], d["beta"], d["margin"], levels=[0, np.inf], colors=["#e8f0ff"],
                        rasterized=True)
            ax.plot(c["alpha"], c["beta"], lw=0.3, color="0.55", label="trajectory")
        # the strip: the ring between the marked trajectories of the two kinds (closed curves over T)
        ring1 = np.c_[m["alpha"][k1], m["beta"][k1]]
        ring2 = np.c_[m["alpha"][k2], m["beta"][k2]][::-1]
        verts = np.r_[ring1, ring1[:1], ring2, ring2[:1]]
        codes = ([Path.MOVETO] + [Path.LINETO] * (len(ring1) - 1) + [Path.CLOSEPOLY] + [Path.MOVETO] +
                 [Path.LINETO] * (len(ring2) - 1) + [Path.CLOSEPOLY])
        ax.add_patch(PathPatch(Path(verts, codes), facecolor="tab:orange", alpha=0.3, lw=0, label="the strip"))
        ax.plot(m["alpha"][k1], m["beta"][k1], ".", ms=1.5, color="tab:purple")
        ax.plot(m["alpha"][k2], m["beta"][k2], ".", ms=1.5, color="tab:red")
        ax.plot([], [], "o", ms=4, color="tab:purple", label="marked points, 1st kind (min F)")
        ax.plot([], [], "o", ms=4, color="tab:red", label="marked points, 2nd kind (max F)")
        ax.plot(e["alpha"], e["beta"], color="tab:green", lw=1.0, label="energy trajectory K = 0")
        if detail:
            ax.contour(d["alpha"], d["beta"], d["margin"], levels=[0], colors="tab:blue", linewidths=1.0)
            ax.plot([], [], color="tab:blue", label="edge of the potential well (F = F0)")
            ax.set_xlim(d["alpha"][0], d["alpha"][-1])
            ax.set_ylim(d["beta"][0], d["beta"][-1])
            ax.set_title("detail near the start (the well shaded)", fontsize=10)
            ax.legend(fontsize=7, loc="upper left")
        else:
            ax.plot([d["initial"].alpha0], [d["initial"].beta0], "k*", ms=9, label="start")
            ax.set_title("one return time T: the marked trajectories and the strip", fontsize=10)
            ax.legend(fontsize=7, loc="center")
        ax.set_xlabel("alpha [rad]")
        ax.set_ylabel("beta [rad]")
    return _save(fig, outdir, "smolitsky_fig3_well",
                 f"Smolitsky Fig. 3: the released gyro from (0.3, 0.2) rad over one return time T = {d['T']:.3f} s; "
                 f"P 1.2, Q 1.5, R 1.1, S 0.2, a 0, phi 0.5, omega 1 rad/s, Omega {d['Omega']:g} rad/s "
                 f"(mu = {d['gyro'].mu:.3g}); direct DOP853 run (rtol 1e-10), marked points by root finding of dF/dt.")


def draw_smolitsky_day(outdir, **kw):
    plt = _plt()
    d = smolitsky_day_data(**kw)
    di, av = d["direct"], d["averaged"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, k in zip(axes, ("alpha", "beta")):
        ax.plot(di["t"] / 3600, di[k], color="0.4", lw=1, label=f"direct: {len(di['t'])} first-kind points")
        ax.plot(av["t"] / 3600, av[k], "o", ms=4, color="tab:orange", mfc="none",
                label=f"averaged: {len(av['t'])} macro points")
        ax.set_xlabel("t [h]")
        ax.set_ylabel(f"{k} [rad]")
    axes[0].legend(fontsize=8)
    gap = math.hypot(di["alpha"][-1] - av["alpha"][-1], di["beta"][-1] - av["beta"][-1])
    p = d["params"]
    return _save(fig, outdir, "smolitsky_averaged_day",
                 f"Marked trajectory of the first kind over {p['t_end'] / 3600:.2f} h: the Earth instrument "
                 f"(phi 60 deg, "
                 f"omega = U) with Omega {p['Omega']:.4g} rad/s (mu = {d['mu']:.2g}), released from (0.3, 0.2); direct "
                 f"DOP853 (rtol 1e-10, {d['direct_summary']['steps']} steps) against marked-point averaging "
                 f"({d['averaged_summary']['macro_steps']} macro steps, "
                 f"{d['averaged_summary']['micro_cycles_integrated']} cycles integrated); final points {gap:.1e} rad apart.")


_KIND_COLORS = ["#ffffff", "#d62728", "#1f77b4"]  # stable, real pair, complex quadruplet


def draw_vy_chart(outdir, **kw):
    plt = _plt()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    d = vy_chart_data(**kw)
    x = d["p"] / d["omega"]
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.pcolormesh(x, d["mu"], d["kind"], cmap=ListedColormap(_KIND_COLORS), vmin=-0.5, vmax=2.5, shading="nearest",
                  rasterized=True)  # an image inside the SVG: 6000 cells as paths would be 1.2 MB
    ax.contour(x, d["mu"], d["criterion_41"], levels=[0.5], colors="k", linewidths=1.2, linestyles="--")
    nu, w = kw.get("nu", 0.3), kw.get("omega", 1.0)
    ax.axvline(1 - nu / w, color="tab:blue", lw=0.6, ls=":")
    ax.set_xlabel("p/omega [-]")
    ax.set_ylabel("mu [-]")
    ax.legend(handles=[Patch(color=_KIND_COLORS[1], label="unstable: real pair (parametric)"),
                       Patch(color=_KIND_COLORS[2], label="unstable: complex quadruplet (combination)"),
                       plt.Line2D([], [], color="k", ls="--", label="boundary of the paper's (4.1) |Re lambda| < 1"),
                       plt.Line2D([], [], color="tab:blue", ls=":", label="(nu + p)/omega = 1")],
              fontsize=7, loc="upper right", framealpha=0.9)
    ax.set_title("Floquet stability of the gyrocompass in a circulation (2.1)")
    return _save(fig, outdir, "vy_stability_chart",
                 f"Vasilenko & Yanishevsky: stability chart, nondimensional g = 1, nu = {nu:g}, omega = {w:g}; "
                 f"{d['kind'].shape[1]} x {d['kind'].shape[0]} points, each the monodromy over one period (DOP853, "
                 f"rtol 1e-12); white: stable.")


def draw_vy_example(outdir, **kw):
    plt = _plt()
    d = vy_example_data(**kw)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(d["ratio"], d["abs_lambda_max"], color="k", lw=1, label="max |lambda| (gyro's Floquet multipliers)")
    for kind, col, lab in ((1, _KIND_COLORS[1], "real pair"), (2, _KIND_COLORS[2], "complex quadruplet")):
        sel = d["kind"] == kind
        ax.plot(d["ratio"][sel], d["abs_lambda_max"][sel], ".", ms=3, color=col, label=f"unstable: {lab}")
    miss = (d["kind"] != 0) & (d["criterion_41"] == 1)
    ax.plot(d["ratio"][miss], np.ones(miss.sum()), "|", color="tab:green", ms=8,
            label="unstable points that (4.1) calls stable")
    ax.axvline(1 - d["nu"] / d["omega"], color="tab:blue", lw=0.6, ls=":", label="(nu + p)/omega = 1")
    ax.set_xlabel("p/omega [-]")
    ax.set_ylabel("max |lambda| [-]")
    ax.legend(fontsize=7)
    return _save(fig, outdir, "vy_example_lambda",
                 f"Vasilenko & Yanishevsky, the paper's example: 30 kn, circulation 4 min (omega = {d['omega']:.4g} "
                 f"rad/s), latitude 70 deg: mu = {d['mu']:.4f}, nu = {d['nu']:.4g} rad/s; {len(d['ratio'])} values "
                 f"of p/omega.")


def draw_zhbanov_pulsation(outdir, **kw):
    plt = _plt()
    d = zhbanov_pulsation_data(**kw)
    th = d["t"] / 3600
    fig, ax = plt.subplots(figsize=(11, 4.2))
    ax.plot(th, d["azimuth_error"] / ARCMIN, lw=0.5, color="0.35", label="azimuth error")
    # the envelope of two equal Schuler lines beating at (6.6)'s rate, from the first antinode at t = 0
    env = d["amplitude"][0] * np.abs(np.cos(2 * math.pi * d["t"] / d["T"]))  # |cos| repeats every T/2
    ax.plot(th, env / ARCMIN, color="tab:red", lw=1.2, label="envelope with (6.6)'s period T")
    ax.plot(th, -env / ARCMIN, color="tab:red", lw=1.2)
    for k, tn in enumerate(d["nodes"]):
        ax.axvline(tn / 3600, color="tab:blue", lw=0.7, ls=":", label="nodes (computed)" if k == 0 else None)
    ax.set_xlabel("t [h]")
    ax.set_ylabel("azimuth error [arcmin]")
    ax.legend(fontsize=7, loc="lower left")
    spacing = np.diff(d["nodes"]).mean() / 3600 if len(d["nodes"]) > 1 else float("nan")
    return _save(fig, outdir, "zhbanov_pulsation",
                 f"Zhbanov: fixed base at {d['latitude_deg']:g} deg, imbalance delta = {d['delta']:g}, initial tilt "
                 f"{d['tilt0_arcmin']:g}'; nodes {spacing:.3f} h apart, (6.6): T/2 = {d['node_spacing'] / 3600:.3f} h.")


def draw_zhbanov_drift(outdir, **kw):
    plt = _plt()
    d = zhbanov_drift_data(**kw)
    th = d["t"] / 3600
    fig, ax = plt.subplots(figsize=(10, 4.2))
    ax.plot(th, d["drift"] * 1e5, color="k", lw=1, label="azimuth error, speed change minus steady")
    for s in (1, -1):
        ax.axhline(s * d["predicted"] * 1e5, color="tab:red", ls="--", lw=1,
                   label="(6.7) amplitude" if s == 1 else None)
    ax.axvspan(d["change_at"] / 3600, (d["change_at"] + d["duration"]) / 3600, color="tab:orange", alpha=0.3,
               label="speed change")
    ax.set_xlabel("t [h]")
    ax.set_ylabel("azimuth drift [1e-5 rad]")
    ax.legend(fontsize=7, loc="lower left")
    return _save(fig, outdir, "zhbanov_antinode_drift",
                 f"Zhbanov (6.7): course 090 at {d['latitude_deg']:g} deg, delta = {d['delta']:g}, "
                 f"{d['speed']:g} -> {d['speed_final']:g} m/s over {d['duration']:g} s, both runs from the "
                 f"quasi-steady start; (6.7) with v1 = U R cos(phi) + v: {d['predicted']:.3g} rad.")


def draw_zhbanov_turn(outdir, **kw):
    plt = _plt()
    d = zhbanov_turn_data(**kw)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4))
    r = d["runs"]
    th = r["ideal"]["t"] / 3600
    axes[0].semilogy(th, np.maximum(r["ideal"]["tilt"] / ARCMIN, 1e-16), lw=1, label="ideal (1.5)")
    axes[0].semilogy(th, r["detuned"]["tilt"] / ARCMIN, lw=1, label=f"detuned {d['detuning']:g}")
    axes[0].semilogy(th, np.maximum(d["turn_tilt"] / ARCMIN, 1e-16), lw=1, ls="--",
                     label="detuned: the turn's part (minus the run without the turn)")
    axes[0].axhline(d["impulse_estimate"] / ARCMIN, color="tab:red", lw=0.8, ls=":",
                    label="detuning |dv|/sqrt(gR)")
    axes[0].set_ylim(1e-14, 10)
    axes[1].plot(th, r["ideal"]["azimuth_error"] / ARCMIN, lw=1, label="ideal (1.5)")
    axes[1].plot(th, r["detuned"]["azimuth_error"] / ARCMIN, lw=1, label=f"detuned {d['detuning']:g}")
    axes[1].plot(th, d["turn_azimuth"] / ARCMIN, lw=1, ls="--", label="detuned: the turn's part")
    for ax in axes:
        ax.axvline(d["turn_at"] / 3600, color="0.5", ls=":", lw=0.8)
        ax.set_xlabel("t [h]")
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("|tilt| [arcmin]")
    axes[1].set_ylabel("azimuth error [arcmin]")
    return _save(fig, outdir, "zhbanov_turn",
                 f"Zhbanov: a {d['turn_angle_deg']:g} deg starboard turn at {d['turn_rate_deg_s']:g} deg/s from "
                 f"t = {d['turn_at'] / 3600:g} h (dotted) at {d['speed']:g} m/s, {d['latitude_deg']:g} deg, ideal "
                 f"start (1.5): the ideal compass stays on the vertical to round-off; one with H/(a m R) off by "
                 f"{d['detuning']:g} swings from the start and again after the turn.")


FIGURES = {
    "smolitsky_fig1": draw_smolitsky_fig1,
    "smolitsky_fig2": draw_smolitsky_fig2,
    "smolitsky_fig3": draw_smolitsky_fig3,
    "smolitsky_day": draw_smolitsky_day,
    "vy_chart": draw_vy_chart,
    "vy_example": draw_vy_example,
    "zhbanov_pulsation": draw_zhbanov_pulsation,
    "zhbanov_drift": draw_zhbanov_drift,
    "zhbanov_turn": draw_zhbanov_turn,
}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 1 or argv[0] in ("-h", "--help"):
        print("usage: python -m gyro.figures OUTDIR [FIGURE ...]\nfigures: " + ", ".join(FIGURES))
        return 0 if argv else 2
    outdir = pathlib.Path(argv[0])
    names = argv[1:] or list(FIGURES)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        print(f"gyro.figures: error: unknown figure {unknown[0]!r}; expected one of {', '.join(FIGURES)}",
              file=sys.stderr)
        return 2
    outdir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    for n in names:
        t = time.perf_counter()
        paths = FIGURES[n](outdir)
        print(f"{n}: {', '.join(str(p) for p in paths)} ({time.perf_counter() - t:.1f} s)")
    print(f"{len(names)} figures in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
