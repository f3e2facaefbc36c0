"""gyro: classical gyroscopic instruments (the C++ library gyro, from Python).

The functions are the CLI's subcommands, run in-process: keyword arguments are the long options with '-' -> '_'
(the same defaults, checks, drivers and messages: the CLI's own code runs them); each returns a Result with
``.columns`` (the CSV's column names -> numpy float64 arrays, the numbers ``gyro <subcommand>`` writes) and
``.summary`` (the summary's machine keys and values).

    cardan(...)          the Cardan gyro on a rotating base (Smolitsky 1967): a direct run (driver="auto", "dop853",
                         "taylor", "cvode-bdf", ...), the averaged driver (driver="averaged") or a traced curve
                         (curve="kinematic" | "potential" | "energy")
    horizon(...)         the gyrohorizoncompass on a manoeuvring ship (Zhbanov 1962)
    estimate_delta(...)  the imbalance delta from a fixed-base azimuth record (gyro horizon --estimate-delta)
    gyrocompass(...)     the double-rotor gyrocompass in a circulation: a trajectory (t_end=...) or Floquet stability
    fluid_top(...)       the fluid-filled top's cubic and stability verdict
    sweep(spec=...)      one subcommand over a grid and/or Monte Carlo draws (a TOML spec): its rows as columns

A bad value raises ValueError with gyro's own message ("beta0: expected |beta0| < pi/2, got 1.7"); a solver
failure raises gyro.SolverError (a RuntimeError). Runs release the GIL and answer Ctrl-C (KeyboardInterrupt)
within about 0.05 s. Units: SI (s, rad, rad/s, m, m/s) unless a name ends in _deg, _arcmin, _kn or _min.
The library underneath: the models as classes (CardanParameters, CardanGyro, CardanInitial, GyrocompassParams,
Gyrocompass, FluidTopParams, FluidTop), the Cardan analyses (stationary_points, potential_well_margin,
energy_function_K, marked_point_rates, marked_point_average), the horizon compass (BaseTrajectory: a ship track
or a Python callable; HorizonCompass), Floquet (floquet -> FloquetResult; stability_chart for 2-D charts) and
the closed forms of Zhbanov (schuler_period, pulsation_period, pulsation_node_spacing, antinode_drift,
delta_from_pulsation_period). The papers' figures: ``python -m gyro.figures OUTDIR`` (needs matplotlib).
"""

from . import _commands, _gyro
from ._chart import stability_chart
from ._commands import *  # noqa: F403 (the subcommands and their Result)
from ._gyro import *  # noqa: F403 (the extension's public names, listed in __all__)

__version__ = "0.1.0"

__all__ = sorted([n for n in dir(_gyro) if not n.startswith("_")] + _commands.__all__ + ["stability_chart"])
