#pragma once
/// @file
/// Closed-form results of Zhbanov (1962) for the gyrohorizoncompass.
///
/// Periods (R, U, g from EarthParameters; φ the latitude; v1 = |ṙ1| [1/s]):
///   Schuler period                 T_s = 2π √(R/g)                                             (3.8)
///   along v1, with the θv1 term    T_s∥ = 2π / √(g/R - v1²)   (the term (3.7) drops; across v1: T_s)
///   fixed-base pulsation           T_0 = 2π / |U sin φ|
///   with the imbalance δ           T = 2π / |U sin φ + δ g/(2uR)|,  u = U cos φ               (6.6)
///                                  (the printed "24 h" is 2π/U = 23.934 h, "144" is g/(2RU²) = 144.8)
///   nodes and antinodes of the pulsation recur every T/2.
///   antinode azimuth drift after a short change Δv of the absolute velocity v1:
///                                  Δα_m = (√(g/R)/U) δ Δv / (v1 cos φ)                        (6.7)
///                                  ("17" is √(g/R)/U = 17.02; first order in Δv/v1)
///
/// The linearised models (3.7), (6.4) and the corrected (6.5) are in gyro/models/linear_horizon_compass.hpp.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "gyro/models/horizon_observables.hpp"
#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/linear_horizon_compass.hpp"

namespace gyro {

namespace detail {
inline void validate_latitude(double latitude) { validate_geo({latitude, 0}); }
}  // namespace detail

/// 2π √(R/g) [s] (3.8).
inline double schuler_period(const EarthParameters& earth) {
  earth.validate();
  return 2 * std::numbers::pi * std::sqrt(earth.radius / earth.gravity);
}

/// The Schuler period of the tilt oscillation along v1 with the θv1 term kept: 2π/√(g/R - v1²) [s].
/// @param v1 |ṙ1| [1/s] (U cos φ at rest). @throws InvalidParameter if v1 < 0 or v1² >= g/R.
inline double schuler_period_along_v1(const EarthParameters& earth, double v1) {
  earth.validate();
  detail::require_non_negative("v1", v1);
  const double k = earth.gravity / earth.radius - v1 * v1;
  if (!(k > 0)) throw InvalidParameter("v1", "v1² < g/R", detail::format_value(v1));
  return 2 * std::numbers::pi / std::sqrt(k);
}

/// The two Schuler mode frequencies with the θv1 term kept: across v1 √(g/R), along v1 √(g/R - v1²) [rad/s].
struct SchulerModes {
  double across = 0;  ///< √(g/R)
  double along = 0;   ///< √(g/R - v1²)
  /// The mean (ω_across + ω_along)/2: the centre of the azimuth record's two lines.
  double mean() const { return (across + along) / 2; }
  /// Half the split (ω_across - ω_along)/2 ≈ v1²/(4√(g/R)).
  double half_split() const { return (across - along) / 2; }
};
inline SchulerModes schuler_modes(const EarthParameters& earth, double v1) {
  return {2 * std::numbers::pi / schuler_period(earth), 2 * std::numbers::pi / schuler_period_along_v1(earth, v1)};
}

/// 2π/|U sin φ| [s]: the azimuth pulsation period of an ideal compass on a fixed base.
inline double fixed_base_pulsation_period(const EarthParameters& earth, double latitude) {
  earth.validate();
  detail::validate_latitude(latitude);
  return 2 * std::numbers::pi / std::abs(earth.rotation_rate * std::sin(latitude));
}

/// The pulsation rate U sin φ + δ g/(2uR), u = U cos φ [rad/s] (signed; its modulus is 2π/T).
inline double imbalance_pulsation_rate(const EarthParameters& earth, double latitude, double delta) {
  earth.validate();
  detail::validate_latitude(latitude);
  detail::require_finite("delta", delta);
  const double u = earth.rotation_rate * std::cos(latitude);
  return earth.rotation_rate * std::sin(latitude) + delta * earth.gravity / (2 * u * earth.radius);
}

/// (6.6) with exact constants: T = 2π/|U sin φ + δ g/(2uR)| [s].
inline double imbalance_pulsation_period(const EarthParameters& earth, double latitude, double delta) {
  return 2 * std::numbers::pi / std::abs(imbalance_pulsation_rate(earth, latitude, delta));
}

/// The pulsation rate with the θv1 refinement: √(Ω² + κ²), Ω of (6.6), κ = SchulerModes::half_split() at
/// v1 = U cos φ [rad/s] (the anisotropic Schuler oscillator turning at Ω relative to v1: its two lines in
/// the azimuth record lie at the mean ± √(Ω² + κ²)).
inline double refined_pulsation_rate(const EarthParameters& earth, double latitude, double delta) {
  const double Om = imbalance_pulsation_rate(earth, latitude, delta);
  const double k = schuler_modes(earth, earth.rotation_rate * std::cos(latitude)).half_split();
  return std::sqrt(Om * Om + k * k);
}

/// (6.6) as printed, in hours: 24/|sin φ + 144 δ/cos φ| (rounded constants; for comparison only).
inline double imbalance_pulsation_period_printed_hours(double latitude, double delta) {
  detail::validate_latitude(latitude);
  return 24 / std::abs(std::sin(latitude) + 144 * delta / std::cos(latitude));
}

/// The spacing of the pulsation's nodes (and antinodes): T/2 [s].
inline double pulsation_node_spacing(const EarthParameters& earth, double latitude, double delta) {
  return imbalance_pulsation_period(earth, latitude, delta) / 2;
}

/// Inverts (6.6): δ from the pulsation period T [s], on the branch where U sin φ + δ g/(2uR) keeps the sign
/// of sin φ (the imbalance does not reverse the pulsation: |δ| g/(2uR) < U |sin φ|, i.e.
/// |δ| < 2RU² sin φ cos φ / g, 3.5e-3 at 45°).
/// @throws InvalidParameter for a latitude on the equator or a bad period.
/// With `refined`, the period is taken as the θv1-refined one (refined_pulsation_rate) and Ω = √(ω_T² - κ²).
inline double delta_from_pulsation_period(const EarthParameters& earth, double latitude, double period,
                                          bool refined = false) {
  earth.validate();
  detail::validate_latitude(latitude);
  detail::require_positive("pulsation period", period);
  if (std::sin(latitude) == 0) throw InvalidParameter("latitude", "a latitude off the equator", "0");
  const double u = earth.rotation_rate * std::cos(latitude);
  double wT = 2 * std::numbers::pi / period;
  if (refined) {
    const double k = schuler_modes(earth, u).half_split();
    wT = std::sqrt(std::max(0.0, wT * wT - k * k));
  }
  const double rate = std::copysign(wT, std::sin(latitude));
  return (rate - earth.rotation_rate * std::sin(latitude)) * 2 * u * earth.radius / earth.gravity;
}

/// (6.7) with the exact constant: Δα_m = (√(g/R)/U) δ (Δv/v1) / cos φ [rad] (magnitude for Δv/v1 > 0).
inline double antinode_drift(const EarthParameters& earth, double latitude, double delta, double dv_over_v1) {
  earth.validate();
  detail::validate_latitude(latitude);
  detail::require_finite("delta", delta);
  detail::require_finite("dv_over_v1", dv_over_v1);
  return std::sqrt(earth.gravity / earth.radius) / earth.rotation_rate * delta * dv_over_v1 / std::cos(latitude);
}

}  // namespace gyro
