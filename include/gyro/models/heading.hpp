#pragma once
/// @file
/// What a navigator reads from a gyrohorizoncompass: the indicated heading against true north, the true heading,
/// the heading error and the classical speed error (docs/navigation.md has the definitions with figures).
///
/// Definitions (all vectors inertial; e, n the local east and north at r1, see local_east_north; angles clockwise
/// from true north seen from above, as a compass card):
///  - ground velocity v_g = R (ṙ1 − U ẑ × r1) [m/s], the Earth-relative velocity of the base, and the ground
///    speed v = |v_g|.
///  - true heading ψ = course over ground C = atan2(v_g·e, v_g·n) in [0, 2π). The models have no heading of their
///    own (a BaseTrajectory gives r1, ṙ1, r̈1 only), so the ship is taken to head where it goes (no drift angle).
///    Below kMinCourseSpeed the base is at rest: its speed is taken as 0 and ψ is the caller's heading at rest.
///  - compass north azimuth α = atan2(H·e, H·n) in (−π, π]: the azimuth of the compass's north axis H/|H|
///    projected on the local horizontal (H·e and H·n do not see its vertical part).
///  - indicated heading ψ_i = ψ − α wrapped to [0, 2π): the ship's heading read against the compass's north axis.
///  - heading error ψ_i − ψ wrapped to (−π, π] (= −α): > 0 when the compass reads high.
///  - speed error δ = atan2(v cos C, R U cos φ + v sin C) [rad] (sphere; φ the latitude): the closed form of the
///    ideal compass's heading error. The ideal compass keeps H ∥ r1 × ṙ1 (horizon_observables.hpp: its
///    north axis is ⊥ v1, not ⊥ the Earth's rotation), and ṙ1 = (v sin C / R + U cos φ) e + (v cos C / R) n,
///    so H ∥ (v sin C / R + U cos φ) n − (v cos C / R) e: α = −δ exactly. On northerly courses δ > 0 (the north
///    axis lies west of true north and the compass reads high), on southerly ones δ < 0, on east or west 0;
///    the navigator's correction is −δ. For v < R U cos φ the denominator is positive and δ is the textbook
///    atan(v cos C / (R U cos φ + v sin C)).
///  - rate of turn of the indicated heading dψ_i/dt = dψ/dt − dα/dt [rad/s] (> 0: the bow turns to starboard),
///    from r̈1 and Ḣ (azimuth_rate), not from differences.
/// `azimuth_error` (horizon_observables.hpp) stays what it was: the angle from v1, not from true north; for the
/// ideal compass it is 0 while the heading error is δ.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"

namespace gyro {

/// Ground speeds below this [m/s] have no course over ground: the true heading is the caller's heading at rest.
/// It is far above the round-off of R (ṙ1 − U ẑ × r1) (R·U·1e-16 ~ 5e-14 m/s, which gives a random course at rest)
/// and far below any ship's speed.
inline constexpr double kMinCourseSpeed = 1e-6;

/// An angle [rad] wrapped to [0, 2π).
template <class S>
S wrap_two_pi(S a) {
  const S two_pi = 2 * std::numbers::pi_v<S>;
  S r = std::fmod(a, two_pi);
  if (r < 0) r += two_pi;
  return r >= two_pi ? S(0) : r;  // -1e-20 + 2π rounds to 2π
}

/// An angle [rad] wrapped to (−π, π].
template <class S>
S wrap_pi(S a) {
  const S pi = std::numbers::pi_v<S>;
  const S r = std::remainder(a, 2 * pi);  // in [−π, π]
  return r <= -pi ? r + 2 * pi : r;
}

/// An angle [deg] wrapped to [0, 360) (360 is exact in binary, so this is exact).
inline double wrap_360(double a) {
  double r = std::fmod(a, 360.0);
  if (r < 0) r += 360;
  return r >= 360 ? 0.0 : r;
}

/// An angle [deg] wrapped to (−180, 180].
inline double wrap_180(double a) {
  const double r = std::remainder(a, 360.0);
  return r <= -180 ? r + 360 : r;
}

/// The ground velocity v_g = R (ṙ1 − U ẑ × r1) [m/s], inertial components. On an ellipsoid (earth.hpp) the
/// Earth-relative rate w = ṙ1 − U ẑ × r1 of the unit normal is the transport rate (v_N/M) n + (v_E/N) e, so
/// v_g = M (w·n) n + N (w·e) e.
template <class S>
Vector3<S> ground_velocity(const EarthParameters& earth, const BaseSample<S>& b) {
  const S U = S(earth.rotation_rate);
  const Vector3<S> w = b.v1 - U * Vector3<S>(-b.r1.y(), b.r1.x(), S(0));
  if (!earth.ellipsoidal()) return S(earth.radius) * w;
  const auto [e, n] = local_east_north<S>(b.r1);
  const PrincipalRadii<S> rad = earth.radii<S>(std::asin(std::clamp(b.r1.z(), S(-1), S(1))));
  return rad.meridian * w.dot(n) * n + rad.normal * w.dot(e) * e;
}

/// The azimuth of the horizontal projection of d at r1: atan2(d·e, d·n) in (−π, π] [rad], clockwise from north.
template <class S>
S azimuth(const Vector3<S>& r1, const Vector3<S>& d) {
  const auto [e, n] = local_east_north<S>(r1);
  return std::atan2(d.dot(e), d.dot(n));
}

namespace detail {
/// d·n, d·e and their time derivatives, the local frame moving with the base b (azimuth_rate's comment).
template <class S>
std::array<S, 4> north_east_rates(const BaseSample<S>& b, const Vector3<S>& d, const Vector3<S>& d_dot) {
  const auto zx = [](const Vector3<S>& v) { return Vector3<S>(-v.y(), v.x(), S(0)); };
  const Vector3<S> u = zx(b.r1), u_dot = zx(b.v1);
  const S c = u.norm();
  const Vector3<S> e = u / c;
  const S c_dot = e.dot(u_dot);
  const Vector3<S> e_dot = (u_dot - e * c_dot) / c;
  const Vector3<S> n = b.r1.cross(e), n_dot = b.v1.cross(e) + b.r1.cross(e_dot);
  return {d.dot(n), d.dot(e), d_dot.dot(n) + d.dot(n_dot), d_dot.dot(e) + d.dot(e_dot)};
}
}  // namespace detail

/// The time derivative [rad/s] of azimuth(r1(t), d(t)) for a vector d(t) with derivative d_dot, the local
/// frame moving with the base b: with y = d·e, x = d·n, dα/dt = (x ẏ − y ẋ)/(x² + y²), where
/// ẏ = ḋ·e + d·ė, ẋ = ḋ·n + d·ṅ and, for e = ẑ × r1 / c (c = |ẑ × r1|) and n = r1 × e,
/// ė = (ẑ × ṙ1 − e ċ)/c, ċ = e·(ẑ × ṙ1), ṅ = ṙ1 × e + r1 × ė.
template <class S>
S azimuth_rate(const BaseSample<S>& b, const Vector3<S>& d, const Vector3<S>& d_dot) {
  const auto [x, y, x_dot, y_dot] = detail::north_east_rates<S>(b, d, d_dot);
  return (x * y_dot - y * x_dot) / (x * x + y * y);
}

/// Ground speed v [m/s], course over ground C [rad, [0, 2π)] and latitude φ [rad] of a base sample.
template <class S>
struct GroundTrack {
  S speed;     ///< |v_g| [m/s]; 0 below kMinCourseSpeed (at rest: no round-off speed, no round-off speed error)
  S course;    ///< C [rad], the caller's heading at rest when speed < kMinCourseSpeed
  S latitude;  ///< φ = asin(r1·ẑ) [rad]
  bool moving;  ///< speed >= kMinCourseSpeed (the course is the ground velocity's)
};

/// The ground track of b; heading_at_rest [rad] is the course when the base does not move.
template <class S>
GroundTrack<S> ground_track(const EarthParameters& earth, const BaseSample<S>& b, S heading_at_rest) {
  const Vector3<S> vg = ground_velocity<S>(earth, b);
  const S v = vg.norm();
  const bool moving = v >= S(kMinCourseSpeed);
  const S course = wrap_two_pi(moving ? azimuth<S>(b.r1, vg) : heading_at_rest);
  return {moving ? v : S(0), course, std::asin(std::clamp(b.r1.z(), S(-1), S(1))), moving};
}

/// The rate of the course over ground dC/dt [rad/s] (0 at rest): azimuth_rate of v_g/R = ṙ1 − U ẑ × r1, whose
/// derivative is r̈1 − U ẑ × ṙ1.
template <class S>
S course_rate(const EarthParameters& earth, const BaseSample<S>& b) {
  const Vector3<S> vg = ground_velocity<S>(earth, b);
  if (!(vg.norm() >= S(kMinCourseSpeed))) return S(0);
  const S U = S(earth.rotation_rate);
  const Vector3<S> w_dot = b.a1 - U * Vector3<S>(-b.v1.y(), b.v1.x(), S(0));
  if (!earth.ellipsoidal()) return azimuth_rate<S>(b, Vector3<S>(vg / S(earth.radius)), w_dot);
  // C = atan2(N w_e, M w_n) with the radii's rates M' φ̇, N' φ̇ and φ̇ = w_n (ground_velocity's comment)
  const Vector3<S> w = b.v1 - U * Vector3<S>(-b.r1.y(), b.r1.x(), S(0));
  const auto [wn, we, wn_dot, we_dot] = detail::north_east_rates<S>(b, w, w_dot);
  const PrincipalRadii<S> rad = earth.radii<S>(std::asin(std::clamp(b.r1.z(), S(-1), S(1))));
  const S x = rad.meridian * wn, y = rad.normal * we;
  const S x_dot = rad.d_meridian * wn * wn + rad.meridian * wn_dot, y_dot = rad.d_normal * wn * we + rad.normal * we_dot;
  return (x * y_dot - y * x_dot) / (x * x + y * y);
}

/// The classical speed error δ = atan2(v cos C, R U cos φ + v sin C) [rad] on the sphere (file comment), on an
/// ellipsoid δ = atan2(v cos C / M, U cos φ + v sin C / N) (M, N the radii at φ, earth.hpp):
/// latitude φ [rad], ground speed v [m/s] >= 0, course C [rad].
/// @throws InvalidParameter for a latitude with |φ| >= π/2, a negative speed or a non-finite value.
template <class S = double>
S speed_error(const EarthParameters& earth, S latitude, S speed, S course) {
  earth.validate();
  detail::require_finite("latitude", latitude);
  if (!(std::abs(latitude) < std::numbers::pi_v<S> / 2))
    throw InvalidParameter("latitude", "|latitude| < pi/2 rad (90 deg)", detail::format_value(latitude));
  detail::require_non_negative("speed", speed);
  detail::require_finite("course", course);
  if (earth.ellipsoidal()) {  // ṙ1 = (v cos C / M) n + (v sin C / N + U cos φ) e (earth.hpp's transport rate)
    const PrincipalRadii<S> rad = earth.radii<S>(latitude);
    return std::atan2(speed * std::cos(course) / rad.meridian,
                      S(earth.rotation_rate) * std::cos(latitude) + speed * std::sin(course) / rad.normal);
  }
  const S RU = S(earth.radius) * S(earth.rotation_rate);
  return std::atan2(speed * std::cos(course), RU * std::cos(latitude) + speed * std::sin(course));
}

/// The heading observables at one time [rad] (file comment).
template <class S>
struct HeadingObservables {
  S indicated;              ///< ψ_i = ψ − α in [0, 2π)
  S true_heading;           ///< ψ = course over ground in [0, 2π)
  S error;                  ///< ψ_i − ψ in (−π, π]
  S speed_error;            ///< δ(φ, v, C), the closed form
  S compass_north_azimuth;  ///< α in (−π, π]
};

/// The heading observables of a compass whose north axis is along H, over the base sample b.
template <class S>
HeadingObservables<S> heading_observables_from(const EarthParameters& earth, const BaseSample<S>& b,
                                               const Vector3<S>& H, S heading_at_rest) {
  const GroundTrack<S> g = ground_track<S>(earth, b, heading_at_rest);
  const S alpha = azimuth<S>(b.r1, H);
  const S indicated = wrap_two_pi(g.course - alpha);
  return {indicated, g.course, wrap_pi(indicated - g.course),
          speed_error<S>(earth, g.latitude, g.speed, g.course), alpha};
}

/// The heading observables of a compass state x = (H, r, ...) over the base sample b.
template <class S, class State>
HeadingObservables<S> heading_observables(const EarthParameters& earth, const BaseSample<S>& b, const State& x,
                                          S heading_at_rest) {
  return heading_observables_from<S>(earth, b, Vector3<S>(x.template head<3>()), heading_at_rest);
}

/// The rate of turn of the indicated heading dψ_i/dt = dC/dt − dα/dt [rad/s] (> 0: to starboard) of a compass
/// whose north axis H moves at Ḣ (the model's rhs), over the base sample b.
template <class S>
S indicated_heading_rate(const EarthParameters& earth, const BaseSample<S>& b, const Vector3<S>& H,
                         const Vector3<S>& H_dot) {
  return course_rate<S>(earth, b) - azimuth_rate<S>(b, H, H_dot);
}

/// Headings within this of 360° from below [deg] are written as 0 by heading_deg: a course due north, whose east
/// component is round-off (~1e-15 rad), would otherwise flicker between 0 and 359.99999999999994. 1e-9° is far
/// below what the headings are good for (the integration's error, ~1e-10 rad ~ 6e-9°).
inline constexpr double kHeadingWrapSnapDeg = 1e-9;

/// Radians to degrees of a heading in [0, 360): converted, then wrapped, then snapped to 0 within
/// kHeadingWrapSnapDeg of 360.
inline double heading_deg(double rad) {
  const double d = wrap_360(rad * 180 / std::numbers::pi);
  return d > 360 - kHeadingWrapSnapDeg ? 0.0 : d;
}
/// Radians to degrees of a signed angle in (−180, 180].
inline double signed_deg(double rad) { return wrap_180(rad * 180 / std::numbers::pi); }

}  // namespace gyro
