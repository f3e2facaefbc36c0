#pragma once
/// @file
/// What a gyrohorizoncompass shows: the deviation of its vertical (tilt) and its azimuth error.
///
/// Definitions (all vectors inertial; e, n the local east and north at r1, see local_east_north):
///  - compass-vertical deviation ρ = r - (r·r1) r1 (the projection (3.3) of r on the horizontal plane Γ);
///    tilt_n = ρ·n, tilt_e = ρ·e [rad]; |ρ| is the sine of the angle between r and r1, positive tilt_n means
///    the compass vertical leans to the north of the true one.
///  - east axis of the compass v = H × r/(amR) (3.1), its horizontal projection u = v - (v·r1) r1;
///    azimuth_error = atan2(r1·(v1 × u), v1·u) [rad], the signed angle from v1 = ṙ1 to u about the upward
///    local vertical (counter-clockwise seen from above is positive). It vanishes for the ideal compass
///    (r = r1, v = v1), on any manoeuvre. The compass north H/|H| = r × v/|v| turns by the same angle.

#include <Eigen/Core>
#include <cmath>

#include "gyro/models/base_motion.hpp"

namespace gyro {

/// The observables at one time [rad].
template <class S>
struct HorizonObservables {
  S tilt_n;         ///< ρ·n
  S tilt_e;         ///< ρ·e
  S azimuth_error;  ///< signed angle from v1 to u about r1
};

/// The observables from a horizontal tilt vector ρ and a horizontal east-axis vector u (both ⊥ r1 or
/// projected here). Used by the nonlinear model and the linearised ones alike.
template <class S>
HorizonObservables<S> horizon_observables_from(const BaseSample<S>& b, const Vector3<S>& rho, const Vector3<S>& u) {
  const auto [e, n] = local_east_north<S>(b.r1);
  const Vector3<S> uh = u - b.r1 * b.r1.dot(u), v1h = b.v1 - b.r1 * b.r1.dot(b.v1);
  return {rho.dot(n), rho.dot(e), std::atan2(b.r1.dot(v1h.cross(uh)), v1h.dot(uh))};
}

/// The observables of a compass state x = (H, r) over the base sample b.
template <class S, class State>
HorizonObservables<S> horizon_observables(const BaseSample<S>& b, const State& x) {
  const Vector3<S> H = x.template head<3>(), r = x.template tail<3>();
  const Vector3<S> rho = r - b.r1 * r.dot(b.r1);
  return horizon_observables_from<S>(b, rho, H.cross(r));  // u ∝ H × r; the scale amR does not matter
}

}  // namespace gyro
