#pragma once
/// @file
/// Umbrella header: everything gyro provides.

#include "gyro/errors.hpp"
#include "gyro/version.hpp"

// the common ODE interface and its drivers
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/dop853_ensemble.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/piecewise.hpp"
#include "gyro/ode/polled_model.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/taylor.hpp"  // its kernels: gyro/generated/taylor_kernels.hpp (target gyro::taylor)
#include "gyro/ode/taylor_ensemble.hpp"

// the instruments
#include "gyro/models/base_motion.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/models/earth.hpp"
#include "gyro/models/fluid_top.hpp"
#include "gyro/models/gyrocompass.hpp"
#include "gyro/models/heading.hpp"
#include "gyro/models/helm.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/horizon_observables.hpp"
#include "gyro/models/linear_horizon_compass.hpp"
#include "gyro/models/local_frames.hpp"
#include "gyro/models/steered_horizon_compass.hpp"
#include "gyro/models/track.hpp"

// the papers' analyses
#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/analysis/floquet.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/analysis/gyrocompass_series.hpp"
#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/analysis/level_curves.hpp"
#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/analysis/potential_trajectory.hpp"
#include "gyro/analysis/resonance.hpp"
