#pragma once
/// @file
/// Local navigation frames on the Earth (sphere or ellipsoid, earth.hpp), a base sample from a navigator's quantities, and a consistency
/// check of any base trajectory (docs/navigation.md).
///
/// Frames. Inertial: z along the Earth's axis, the Earth turning about z at U (base_motion.hpp). Earth-fixed: the
/// inertial frame turned back by U t, so a point at latitude φ, longitude λ has the Earth-fixed unit vector
/// q = (cos φ cos λ, cos φ sin λ, sin φ) and the inertial one r1 = Rz(U t) q. Latitude is geodetic, which on the
/// sphere is also geocentric. At a unit vertical u (q in Earth-fixed components, r1 in inertial ones; the same
/// formulas serve both, since Rz(U t) leaves z alone):
///   east e = ẑ × u / |ẑ × u|, north n = u × e, up u, down d = −u;
///   NED axes = the columns (n, e, d), ENU axes = the columns (e, n, u); both right-handed.
/// Components: v_ned = [n e d]ᵀ v, v = [n e d] v_ned, and v_enu = (v_e, v_n, −v_d).
/// FRD body axes (forward, right, down) from heading ψ (clockwise from north), pitch θ (nose up > 0) and roll ϕ
/// (starboard down > 0), the aerospace z-y-x sequence: C_ned←frd = Rz(ψ) Ry(θ) Rx(ϕ); with θ = ϕ = 0 forward
/// is cos ψ n + sin ψ e and right is −sin ψ n + cos ψ e.
///
/// base_sample_from_ned builds r1, ṙ1, r̈1 from (φ, λ), the Earth-relative NED velocity (v_N, v_E, 0) [m/s] and
/// its rate, the time derivative of those NED components (a_N, a_E, 0) [m/s²] (what a navigation system calls
/// the NED velocity and its derivative; a rhumb line at constant speed has a = 0). With the transport rate
/// w_n = φ̇ = v_N/M, w_e = λ̇ cos φ = v_E/N (M = N = R on the sphere; the principal radii of earth.hpp on an
/// ellipsoid, whose unit normal has the sphere's formula in geodetic latitude):
///   q̇ = w_n n + w_e e,
///   q̈ = (ẇ_n + w_e² tan φ) n + (ẇ_e − w_n w_e tan φ) e − (w_n² + w_e²) q,
///   ẇ_n = a_N/M − w_n² M'/M,  ẇ_e = a_E/N − w_e w_n N'/N  (M' = dM/dφ, N' = dN/dφ)
/// (from ṅ = −φ̇ q − λ̇ sin φ e, ė = −λ̇ (cos φ q − sin φ n)), carried into the inertial frame by
/// detail::inertial_sample.
///
/// check_base_trajectory samples any BaseTrajectory over a span and names what is inconsistent and when: |r1| ≠ 1,
/// ṙ1 not ⊥ r1, a ground speed no vehicle has (a speed in m/s given where V/R in 1/s is wanted), and ṙ1, r̈1
/// against central differences of r1, ṙ1 (a wrong unit in a velocity or an acceleration, a tangent of norm 1/R).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"

namespace gyro {

template <class S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;

/// The Earth-fixed unit vector q of a point (φ, λ) [rad].
template <class S = double>
Vector3<S> earth_fixed_vertical(GeoPoint p) {
  const S cp = std::cos(S(p.latitude)), sp = std::sin(S(p.latitude));
  return {cp * std::cos(S(p.longitude)), cp * std::sin(S(p.longitude)), sp};
}

/// The point (φ, λ) [rad] of an Earth-fixed unit vector q (λ in (−π, π]).
template <class S>
GeoPoint geo_point(const Vector3<S>& q) {
  // atan2 rather than asin: well conditioned up to the poles (asin loses 1/cos φ, 57 ulps at 89°)
  return {static_cast<double>(std::atan2(q.z(), std::hypot(q.x(), q.y()))), static_cast<double>(std::atan2(q.y(), q.x()))};
}

/// Earth-fixed components to inertial ones at t: Rz(U t) v.
template <class S>
Vector3<S> earth_to_inertial(const EarthParameters& earth, S t, const Vector3<S>& v) {
  const S a = S(earth.rotation_rate) * t, c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

/// Inertial components to Earth-fixed ones at t: Rz(−U t) v.
template <class S>
Vector3<S> inertial_to_earth(const EarthParameters& earth, S t, const Vector3<S>& v) {
  const S a = S(earth.rotation_rate) * t, c = std::cos(a), s = std::sin(a);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}

/// The position (φ, λ) at t of the base whose inertial vertical is r1.
template <class S>
GeoPoint geo_point_at(const EarthParameters& earth, S t, const Vector3<S>& r1) {
  return geo_point<S>(inertial_to_earth<S>(earth, t, r1));
}

/// The NED axes at the unit vertical u: the columns north, east, down, in u's components (file comment).
template <class S>
Matrix3<S> ned_axes(const Vector3<S>& u) {
  const auto [e, n] = local_east_north<S>(u);
  Matrix3<S> m;
  m << n, e, -u;
  return m;
}

/// The ENU axes at the unit vertical u: the columns east, north, up.
template <class S>
Matrix3<S> enu_axes(const Vector3<S>& u) {
  const auto [e, n] = local_east_north<S>(u);
  Matrix3<S> m;
  m << e, n, u;
  return m;
}

/// The NED axes of the point p in inertial components at t: Rz(U t) times its Earth-fixed NED axes.
template <class S = double>
Matrix3<S> ned_axes_inertial(const EarthParameters& earth, S t, GeoPoint p) {
  return ned_axes<S>(earth_to_inertial<S>(earth, t, earth_fixed_vertical<S>(p)));
}

/// A vector's NED components at the vertical u (from components in u's frame), and back.
template <class S>
Vector3<S> to_ned(const Vector3<S>& u, const Vector3<S>& v) {
  return ned_axes<S>(u).transpose() * v;
}
template <class S>
Vector3<S> from_ned(const Vector3<S>& u, const Vector3<S>& v_ned) {
  return ned_axes<S>(u) * v_ned;
}
/// A vector's ENU components at the vertical u, and back.
template <class S>
Vector3<S> to_enu(const Vector3<S>& u, const Vector3<S>& v) {
  return enu_axes<S>(u).transpose() * v;
}
template <class S>
Vector3<S> from_enu(const Vector3<S>& u, const Vector3<S>& v_enu) {
  return enu_axes<S>(u) * v_enu;
}
/// NED components to ENU ones (e, n, −d) and back (the same permutation, its own inverse).
template <class S>
Vector3<S> ned_to_enu(const Vector3<S>& v) {
  return {v.y(), v.x(), -v.z()};
}
template <class S>
Vector3<S> enu_to_ned(const Vector3<S>& v) {
  return {v.y(), v.x(), -v.z()};
}

/// The FRD body axes in NED components: C_ned←frd = Rz(ψ) Ry(θ) Rx(ϕ), columns forward, right, down [rad].
template <class S>
Matrix3<S> frd_to_ned(S heading, S pitch = S(0), S roll = S(0)) {
  const S cy = std::cos(heading), sy = std::sin(heading), cp = std::cos(pitch), sp = std::sin(pitch);
  const S cr = std::cos(roll), sr = std::sin(roll);
  Matrix3<S> Rz, Ry, Rx;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  return Rz * Ry * Rx;
}

/// The FRD body axes at the vertical u, in u's components (columns forward, right, down).
template <class S>
Matrix3<S> frd_axes(const Vector3<S>& u, S heading, S pitch = S(0), S roll = S(0)) {
  return ned_axes<S>(u) * frd_to_ned<S>(heading, pitch, roll);
}

/// The heading [rad, (−π, π]] of a body whose forward axis is f (components in u's frame): the azimuth of f's
/// horizontal projection.
template <class S>
S heading_of(const Vector3<S>& u, const Vector3<S>& forward) {
  const Vector3<S> f = to_ned<S>(u, forward);
  return std::atan2(f.y(), f.x());
}

/// The base sample at t of a base at `where` [rad] moving over the sphere with the Earth-relative NED velocity
/// v_ned [m/s] and its rate a_ned [m/s²] (the derivatives of the NED components; file comment). The down
/// components must be 0 within 1e-6 (the base moves on the sphere).
/// @throws InvalidParameter naming the bad value (position, a non-finite or vertical velocity or acceleration).
template <class S = double>
BaseSample<S> base_sample_from_ned(const EarthParameters& earth, S t, GeoPoint where,
                                   const std::type_identity_t<Vector3<S>>& v_ned,
                                   const std::type_identity_t<Vector3<S>>& a_ned) {
  earth.validate();
  detail::require_finite("t", t);
  detail::validate_geo(where);
  for (int i = 0; i < 3; ++i) {
    detail::require_finite("NED velocity", v_ned[i]);
    detail::require_finite("NED acceleration", a_ned[i]);
  }
  if (!(std::abs(v_ned.z()) <= S(1e-6)))
    throw InvalidParameter("NED velocity down", "0 within 1e-6 m/s (the base moves on the sphere)",
                           detail::format_value(v_ned.z()));
  if (!(std::abs(a_ned.z()) <= S(1e-6)))
    throw InvalidParameter("NED acceleration down", "0 within 1e-6 m/s^2 (the base moves on the sphere)",
                           detail::format_value(a_ned.z()));
  const S phi = S(where.latitude);
  const PrincipalRadii<S> rad = earth.radii<S>(phi);
  const S vN = v_ned.x(), vE = v_ned.y(), aN = a_ned.x(), aE = a_ned.y(), tp = std::tan(phi);
  const S wn = vN / rad.meridian, we = vE / rad.normal;  // φ̇ and λ̇ cos φ
  const S wn_dot = aN / rad.meridian - wn * wn * rad.d_meridian / rad.meridian;
  const S we_dot = aE / rad.normal - we * wn * rad.d_normal / rad.normal;
  const Vector3<S> q = earth_fixed_vertical<S>(where);
  const auto [e, n] = local_east_north<S>(q);
  const Vector3<S> qd = wn * n + we * e;
  const Vector3<S> qdd = (wn_dot + we * we * tp) * n + (we_dot - wn * we * tp) * e - (wn * wn + we * we) * q;
  return detail::inertial_sample<S>(S(earth.rotation_rate), t, q, qd, qdd);
}

/// Options of check_base_trajectory.
struct BaseTrajectoryCheckOptions {
  int samples = 1000;  ///< sample times, evenly spread over [t0 + h, t1 - h] (>= 2)
  /// Central-difference step [s]. Its truncation error is h²/6 of the third derivative: for Earth-bound motion
  /// (|r⃛1| ~ U³, or V ω²/R in a turn at ω) ~1e-9 of |ṙ1| and |r̈1| at h = 0.01 s even in a 1°/s turn, while its
  /// round-off, eps/h against |ṙ1| >= U cos φ, stays ~1e-9 up to 89°.
  double h = 0.01;
  double norm_tolerance = 1e-9;        ///< on ||r1| − 1|
  double tangency_tolerance = 1e-9;    ///< on |ṙ1·r1| / |ṙ1|
  double difference_tolerance = 1e-6;  ///< on |ṙ1 − Δr1/2h| / |ṙ1| and |r̈1 − Δṙ1/2h| / |r̈1|
  double max_ground_speed = 1000;      ///< on R |ṙ1 − U ẑ × r1| [m/s] (a ship, an aircraft; raise it for faster)

  void validate() const {
    if (!(samples >= 2)) throw InvalidParameter("samples", "an integer >= 2", std::to_string(samples));
    detail::require_positive("h", h);
    detail::require_positive("norm_tolerance", norm_tolerance);
    detail::require_positive("tangency_tolerance", tangency_tolerance);
    detail::require_positive("difference_tolerance", difference_tolerance);
    detail::require_positive("max_ground_speed", max_ground_speed);
  }
};

/// What check_base_trajectory found: one finding per kind of inconsistency (the first time it showed and the
/// worst value), empty when the trajectory is consistent.
struct BaseTrajectoryCheck {
  struct Finding {
    std::string what;  ///< which check failed, e.g. "r1 is not a unit vector"
    double t_first;    ///< the first sample time where it failed [s]
    double t_worst;    ///< the sample time of the worst value [s]
    double worst;      ///< the worst value of the checked quantity
    double bound;      ///< its bound
    long count;        ///< the number of failing samples
    std::string hint;  ///< a likely cause, when the numbers point at one
  };
  std::vector<Finding> findings;
  int samples = 0;

  bool ok() const { return findings.empty(); }
  /// One line per finding: what, when, how much, and the hint.
  std::string message() const {
    std::ostringstream os;
    os.precision(6);
    for (std::size_t i = 0; i < findings.size(); ++i) {
      const Finding& f = findings[i];
      if (i) os << "; ";
      os << f.what << " at t = " << f.t_first << " s (" << f.count << " of " << samples << " samples; worst "
         << f.worst << " > " << f.bound << " at t = " << f.t_worst << " s)";
      if (!f.hint.empty()) os << ": " << f.hint;
    }
    return os.str();
  }
};

namespace detail {

/// The hint for a derivative that disagrees with the difference of its integral by the factor k = |given| /
/// |differenced| (both with the Earth's rotation removed): a factor R or 1/R is a unit slip.
inline std::string unit_slip_hint(double k, double R, const char* quantity) {
  std::ostringstream os;
  os.precision(4);
  if (std::abs(std::log(k / R)) < 0.1)
    os << quantity << " is R = " << R << " times too large: a speed in m/s given where V/R [1/s] is wanted";
  else if (std::abs(std::log(k * R)) < 0.1)
    os << quantity << " is 1/R times too small: V/R times a tangent of norm 1/R (the tangent must be a unit vector)";
  else if (k > 0 && std::isfinite(k) && std::abs(std::log(k)) > 0.1)  // not a scale: no hint
    os << quantity << " is " << k << " times what the differences give";
  return os.str();
}

}  // namespace detail

/// Checks a base trajectory over [t0, t1] (file comment): at opt.samples times in [t0 + h, t1 − h] (a time
/// within h of a declared breakpoint is moved to its left, so no difference straddles a jump of r̈1).
/// @throws InvalidParameter for a bad span or options.
template <BaseTrajectory B>
BaseTrajectoryCheck check_base_trajectory(const B& base, const EarthParameters& earth, double t0, double t1,
                                          const BaseTrajectoryCheckOptions& opt = {}) {
  using S = typename B::Scalar;
  earth.validate();
  opt.validate();
  detail::require_finite("t0", t0);
  detail::require_finite("t1", t1);
  if (!(t1 - t0 > 2 * opt.h))
    throw InvalidParameter("t1", "a time more than 2 h = " + detail::format_value(2 * opt.h) + " s after t0",
                           detail::format_value(t1));
  std::vector<double> bps;
  if constexpr (HasBreakpoints<B>) bps = base.breakpoints();
  const double R = earth.radius, U = earth.rotation_rate, h = opt.h;
  const auto zx = [](const Vector3<S>& v) { return Vector3<S>(-v.y(), v.x(), S(0)); };

  BaseTrajectoryCheck out;
  out.samples = opt.samples;
  enum { kNorm, kTangent, kSpeed, kVelocity, kAcceleration, kKinds };
  BaseTrajectoryCheck::Finding f[kKinds];
  const char* what[kKinds] = {"r1 is not a unit vector (||r1| - 1|)", "v1 = dr1/dt is not perpendicular to r1 (|v1.r1|/|v1|)",
                              "the ground speed R |v1 - U z x r1| is beyond any vehicle's [m/s]",
                              "v1 disagrees with the central difference of r1 (relative)",
                              "a1 = d2r1/dt2 disagrees with the central difference of v1 (relative)"};
  double ratio[kKinds] = {};  // |given| / |differenced| at the worst sample, Earth's rotation removed
  for (int k = 0; k < kKinds; ++k) f[k] = {what[k], 0, 0, 0, 0, 0, {}};
  const double bound[kKinds] = {opt.norm_tolerance, opt.tangency_tolerance, opt.max_ground_speed,
                                opt.difference_tolerance, opt.difference_tolerance};
  const auto record = [&](int k, double t, double value, double r = 0) {
    if (!(value <= bound[k])) {  // NaN fails too
      if (f[k].count == 0) f[k].t_first = t;
      if (f[k].count == 0 || !(value <= f[k].worst)) f[k].worst = value, f[k].t_worst = t, ratio[k] = r;
      ++f[k].count;
    }
  };
  for (int i = 0; i < opt.samples; ++i) {
    double t = (t0 + h) + (t1 - t0 - 2 * h) * i / (opt.samples - 1);
    for (const double b : bps)
      if (std::abs(t - b) < 1.5 * h && b - 1.5 * h > t0 + h) t = b - 1.5 * h;
    const BaseSample<S> s = base.sample(S(t)), sp = base.sample(S(t + h)), sm = base.sample(S(t - h));
    record(kNorm, t, double(std::abs(s.r1.norm() - S(1))));
    const double v1n = double(s.v1.norm());
    record(kTangent, t, v1n > 0 ? double(std::abs(s.v1.dot(s.r1))) / v1n : 0.0);
    const Vector3<S> w = s.v1 - S(U) * zx(s.r1);  // the Earth-relative part, V/R
    record(kSpeed, t, R * double(w.norm()));
    const Vector3<S> v_fd = (sp.r1 - sm.r1) / S(2 * h), a_fd = (sp.v1 - sm.v1) / S(2 * h);
    const double w_fd = double((v_fd - S(U) * zx(s.r1)).norm());
    record(kVelocity, t, double((s.v1 - v_fd).norm()) / v1n, double(w.norm()) / w_fd);
    // a1 = Rz q̈ + 2U ẑ × w + U² ẑ × (ẑ × r1): the Earth-relative part is Rz q̈
    const Vector3<S> a_earth = S(2 * U) * zx(w) + S(U * U) * zx(zx(s.r1));
    record(kAcceleration, t, double((s.a1 - a_fd).norm() / s.a1.norm()),
           double((s.a1 - a_earth).norm()) / double((a_fd - a_earth).norm()));
  }
  for (int k = 0; k < kKinds; ++k) {
    if (f[k].count == 0) continue;
    f[k].bound = bound[k];
    if (k == kSpeed)
      f[k].hint = "a speed in m/s given where V/R [1/s] is wanted (v1 = V/R along the track plus U z x r1)?";
    else if (k == kVelocity)
      f[k].hint = detail::unit_slip_hint(ratio[k], R, "the Earth-relative part of v1");
    else if (k == kAcceleration)
      f[k].hint = detail::unit_slip_hint(ratio[k], R, "the Earth-relative part of a1");
    out.findings.push_back(f[k]);
  }
  return out;
}

/// check_base_trajectory, throwing when it finds anything.
/// @throws InvalidParameter("base trajectory", "a consistent r1, v1, a1 ...", the findings).
template <BaseTrajectory B>
void require_consistent_base_trajectory(const B& base, const EarthParameters& earth, double t0, double t1,
                                        const BaseTrajectoryCheckOptions& opt = {}) {
  const BaseTrajectoryCheck c = check_base_trajectory(base, earth, t0, t1, opt);
  if (!c.ok())
    throw InvalidParameter("base trajectory",
                           "|r1| = 1, v1 perpendicular to r1, and v1, a1 the derivatives of r1, v1 over [" +
                               detail::format_value(t0) + ", " + detail::format_value(t1) + "] s",
                           c.message());
}

}  // namespace gyro
