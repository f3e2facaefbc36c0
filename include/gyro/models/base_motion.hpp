#pragma once
/// @file
/// The motion of the base (the ship) of a gyroscopic instrument on the rotating Earth.
///
/// Frames. The inertial frame has its origin at the Earth's centre and its z axis along the Earth's
/// rotation axis; the Earth turns about z at the rate U. A point of the Earth-fixed frame with latitude φ
/// and longitude λ has the inertial unit vector r1 = (cos φ cos Λ, cos φ sin Λ, sin φ), Λ = λ + U t.
///
/// A base trajectory gives, at time t [s], the unit local vertical r1 of the base point and its first two
/// inertial time derivatives ṙ1 [1/s] and r̈1 [1/s²] (Zhbanov 1962: r1(t), v1 = ṙ1, r̈1). Anything with
/// `Scalar` and `sample(t) -> BaseSample<Scalar>` is a trajectory (the concept BaseTrajectory): that is how
/// a simulator plugs in its own motion. Optional: `breakpoints()` (times where r̈1 or its derivative jump,
/// so the integrators restart there) and `check_span(t_end)` (throws when the trajectory is not defined up
/// to t_end).
///
/// The trajectories built in here are closed forms: an Earth-fixed path parametrised by arc length
/// (great circle, rhumb line, small circle, or a chain of them with a continuous tangent) traversed with a
/// speed profile (constant, or a smooth change V0 -> V1), carried into the inertial frame by
///   r1 = Rz(Ut) q,  ṙ1 = Rz(Ut) (q' + U ẑ×q),  r̈1 = Rz(Ut) (q'' + 2U ẑ×q' + U² ẑ×(ẑ×q)),
/// where q(t) is the Earth-fixed unit vector of the ship's position.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/earth.hpp"

namespace gyro {

template <class S>
using Vector3 = Eigen::Matrix<S, 3, 1>;

/// r1, ṙ1, r̈1 of the base at one time, inertial components.
template <class S>
struct BaseSample {
  Vector3<S> r1;  ///< unit local vertical of the base point (from the Earth's centre) [1]
  Vector3<S> v1;  ///< ṙ1 [1/s] (the absolute velocity divided by R)
  Vector3<S> a1;  ///< r̈1 [1/s²]
};

/// A base trajectory: `Scalar` and `sample(t)` returning r1, ṙ1, r̈1 at t.
template <class B>
concept BaseTrajectory = requires(const B& b, typename B::Scalar t) {
  requires std::floating_point<typename B::Scalar>;
  { b.sample(t) } -> std::same_as<BaseSample<typename B::Scalar>>;
};

/// A trajectory that names the times where its acceleration is not smooth.
template <class B>
concept HasBreakpoints = BaseTrajectory<B> && requires(const B& b) {
  { b.breakpoints() } -> std::convertible_to<std::vector<double>>;
};

/// A trajectory that can say whether it is defined up to a time (throws InvalidParameter if not).
template <class B>
concept HasSpanCheck = BaseTrajectory<B> && requires(const B& b, double t) {
  b.check_span(t);
};

/// A point on the Earth [rad].
struct GeoPoint {
  double latitude = 0;   ///< φ [rad], |φ| < π/2
  double longitude = 0;  ///< λ [rad]
};

/// Degrees to radians.
constexpr double deg(double degrees) { return degrees * std::numbers::pi / 180; }

/// The local east and north unit vectors at the unit vertical r1 (inertial components; z = Earth axis).
template <class S>
std::pair<Vector3<S>, Vector3<S>> local_east_north(const Vector3<S>& r1) {
  Vector3<S> east(-r1.y(), r1.x(), S(0));  // ẑ × r1
  east.normalize();
  return {east, r1.cross(east)};
}

/// The geographic position of the inertial unit vertical r1 at t, the Earth having turned by U t: latitude and
/// longitude in [-π, π] [rad].
template <class S>
GeoPoint geographic_position(const EarthParameters& earth, S t, const Vector3<S>& r1) {
  const double lon = static_cast<double>(std::atan2(r1.y(), r1.x())) - earth.rotation_rate * static_cast<double>(t);
  return {static_cast<double>(std::asin(std::clamp(r1.z(), S(-1), S(1)))), std::remainder(lon, 2 * std::numbers::pi)};
}

namespace detail {

/// The base sample of an Earth-fixed motion q(t), q̇, q̈ (unit vector and its derivatives, Earth-fixed axes)
/// at t: r1 = Rz(Ut) q, ṙ1 = Rz(Ut) (q̇ + U ẑ×q), r̈1 = Rz(Ut) (q̈ + 2U ẑ×q̇ + U² ẑ×(ẑ×q)).
template <class S>
BaseSample<S> inertial_sample(S U, S t, const Vector3<S>& q, const Vector3<S>& qd, const Vector3<S>& qdd) {
  const auto zx = [](const Vector3<S>& v) { return Vector3<S>(-v.y(), v.x(), S(0)); };  // ẑ × v
  const Vector3<S> v_rel = qd + U * zx(q);
  const Vector3<S> a_rel = qdd + S(2) * U * zx(qd) + U * U * zx(zx(q));
  const S ang = U * t, c = std::cos(ang), sn = std::sin(ang);
  const auto rot = [&](const Vector3<S>& v) { return Vector3<S>(c * v.x() - sn * v.y(), sn * v.x() + c * v.y(), v.z()); };
  return {rot(q), rot(v_rel), rot(a_rel)};
}

/// The base sample at t of a base at geodetic latitude φ and longitude λ [rad] moving at (φ̇, λ̇) with (φ̈, λ̈):
/// q = (cos φ cos λ, cos φ sin λ, sin φ) (the unit normal, sphere or ellipsoid),
/// q̇ = q_φ φ̇ + q_λ λ̇, q̈ = q_φφ φ̇² + 2 q_φλ φ̇ λ̇ + q_λλ λ̇² + q_φ φ̈ + q_λ λ̈, then inertial_sample.
template <class S>
BaseSample<S> geodetic_sample(S U, S t, S lat, S lon, S lat_d, S lon_d, S lat_dd, S lon_dd) {
  const S cp = std::cos(lat), sp = std::sin(lat), cl = std::cos(lon), sl = std::sin(lon);
  const Vector3<S> q(cp * cl, cp * sl, sp);
  const Vector3<S> q_phi(-sp * cl, -sp * sl, cp), q_lam(-cp * sl, cp * cl, S(0));
  const Vector3<S> q_philam(sp * sl, -sp * cl, S(0)), q_lamlam(-cp * cl, -cp * sl, S(0));
  const Vector3<S> qd = q_phi * lat_d + q_lam * lon_d;
  const Vector3<S> qdd = -q * (lat_d * lat_d) + S(2) * q_philam * (lat_d * lon_d) + q_lamlam * (lon_d * lon_d) +
                         q_phi * lat_dd + q_lam * lon_dd;
  return inertial_sample<S>(U, t, q, qd, qdd);
}

inline void validate_geo(const GeoPoint& p) {
  require_finite("latitude", p.latitude);
  if (!(std::abs(p.latitude) < std::numbers::pi / 2))
    throw InvalidParameter("latitude", "|latitude| < pi/2 rad (90 deg)", format_value(p.latitude));
  require_finite("longitude", p.longitude);
}

/// A point of an Earth-fixed path and its first two derivatives with respect to arc length s [m].
template <class S>
struct PathPoint {
  Vector3<S> p, dp, ddp;
};

/// One piece of an Earth-fixed path, started at the unit vector p0 with the unit tangent t0.
template <class S>
class PathSegment {
 public:
  enum class Kind { great_circle, rhumb_line, small_circle };

  /// beta: signed angular radius of a small circle (> 0: centre to starboard, course increasing).
  PathSegment(Kind kind, const Vector3<S>& p0, const Vector3<S>& t0, S radius, S beta = 0)
      : kind_(kind), p0_(p0), t0_(t0), R_(radius), beta_(beta) {
    if (kind_ == Kind::rhumb_line) {
      phi0_ = std::asin(std::clamp(p0.z(), S(-1), S(1)));
      lambda0_ = std::atan2(p0.y(), p0.x());
      const auto [e, n] = local_east_north<S>(p0);
      chi_ = std::atan2(t0.dot(e), t0.dot(n));
    } else if (kind_ == Kind::small_circle) {
      c_ = std::cos(beta_) * p0_ + std::sin(beta_) * t0_.cross(p0_);
      cxp0_ = c_.cross(p0_);
    }
  }

  PathPoint<S> eval(S s) const {
    switch (kind_) {
      case Kind::great_circle: {
        const S th = s / R_, c = std::cos(th), sn = std::sin(th);
        const Vector3<S> p = c * p0_ + sn * t0_;
        return {p, (-sn * p0_ + c * t0_) / R_, -p / (R_ * R_)};
      }
      case Kind::small_circle: {
        // Rodrigues rotation of p0 about the centre c by θ = -s/(R sin β) (clockwise seen from above for β > 0)
        const S dth = -S(1) / (R_ * std::sin(beta_)), th = dth * s, c = std::cos(th), sn = std::sin(th);
        const S cb = std::cos(beta_);
        const Vector3<S> p = c * p0_ + sn * cxp0_ + (S(1) - c) * cb * c_;
        const Vector3<S> pth = -sn * p0_ + c * cxp0_ + sn * cb * c_;
        const Vector3<S> pthth = -c * p0_ - sn * cxp0_ + c * cb * c_;
        return {p, pth * dth, pthth * dth * dth};
      }
      case Kind::rhumb_line:
      default: {
        // φ = φ0 + s cos χ / R; λ = λ0 + tan χ (ψ(φ) - ψ(φ0)), ψ = atanh(sin φ) (Mercator latitude)
        const S cchi = std::cos(chi_), schi = std::sin(chi_);
        const S dphi = s * cchi / R_, phi = phi0_ + dphi;
        S dpsi_over_dphi;  // (ψ(φ) - ψ(φ0)) / (φ - φ0), without cancellation
        if (dphi == S(0)) {
          dpsi_over_dphi = S(1) / std::cos(phi0_);
        } else {
          const S x = S(2) * std::cos(phi0_ + dphi / 2) * std::sin(dphi / 2) / (S(1) - std::sin(phi0_) * std::sin(phi));
          dpsi_over_dphi = std::atanh(x) / dphi;
        }
        const S lambda = lambda0_ + schi * (s / R_) * dpsi_over_dphi;
        const S cp = std::cos(phi), sp = std::sin(phi), cl = std::cos(lambda), sl = std::sin(lambda);
        const S phi_s = cchi / R_, lam_s = schi / (R_ * cp), lam_ss = schi * sp * phi_s / (R_ * cp * cp);
        const Vector3<S> p(cp * cl, cp * sl, sp);
        const Vector3<S> p_phi(-sp * cl, -sp * sl, cp), p_lam(-cp * sl, cp * cl, S(0));
        const Vector3<S> p_philam(sp * sl, -sp * cl, S(0)), p_lamlam(-cp * cl, -cp * sl, S(0));
        return {p, p_phi * phi_s + p_lam * lam_s,
                -p * phi_s * phi_s + S(2) * p_philam * phi_s * lam_s + p_lamlam * lam_s * lam_s + p_lam * lam_ss};
      }
    }
  }

  /// The arc length after which a rhumb line reaches |φ| = 90° - 1e-6 rad (infinite for other kinds).
  S max_length() const {
    if (kind_ != Kind::rhumb_line) return std::numeric_limits<S>::infinity();
    const S cchi = std::cos(chi_);
    if (std::abs(cchi) < S(1e-15)) return std::numeric_limits<S>::infinity();
    const S limit = S(std::numbers::pi / 2 - 1e-6);
    return (cchi > 0 ? limit - phi0_ : limit + phi0_) * R_ / std::abs(cchi);
  }

 private:
  Kind kind_;
  Vector3<S> p0_, t0_, c_ = Vector3<S>::Zero(), cxp0_ = Vector3<S>::Zero();
  S R_, beta_;
  S phi0_ = 0, lambda0_ = 0, chi_ = 0;
};

}  // namespace detail

/// The route of a straight run: a rhumb line (constant course) or a great circle (geodesic).
enum class Route { rhumb_line, great_circle };

/// Speed along the path: V0 until t_start, then the smooth change
///   V(t) = V0 + (V1 - V0) (1 - cos(π x)) / 2,  x = (t - t_start)/duration in [0, 1],
/// then V1 (continuous acceleration, so r̈1 is continuous; its derivative jumps at the two ends).
struct SpeedProfile {
  double speed0 = 0;    ///< V0 [m/s]
  double speed1 = 0;    ///< V1 [m/s]
  double t_start = 0;   ///< start of the change [s]
  double duration = 0;  ///< length of the change [s]; 0 = constant speed V0

  static SpeedProfile constant(double v) { return {v, v, 0, 0}; }

  void validate() const {
    detail::require_non_negative("speed", speed0);
    detail::require_non_negative("final speed", speed1);
    detail::require_finite("speed change start", t_start);
    detail::require_non_negative("speed change duration", duration);
    if (duration == 0 && speed1 != speed0)
      throw InvalidParameter("speed change duration", "a finite value > 0 when the speed changes",
                             detail::format_value(duration));
  }

  /// Arc length s(t) [m] and its first two derivatives.
  template <class S>
  void eval(S t, S& s, S& ds, S& dds) const {
    const S v0 = S(speed0), v1 = S(speed1), ts = S(t_start), tau = S(duration);
    if (duration == 0 || t <= ts) {
      s = v0 * t, ds = v0, dds = 0;
      return;
    }
    const S pi = std::numbers::pi_v<S>;
    const S x = std::min((t - ts) / tau, S(1));
    const S dv = v1 - v0;
    // ∫ from ts: v0 (t - ts) + dv τ (x/2 - sin(πx)/(2π))
    const S s_ramp = v0 * (x * tau) + dv * tau * (x / 2 - std::sin(pi * x) / (2 * pi));
    if (t - ts < tau) {
      s = v0 * ts + s_ramp;
      ds = v0 + dv * (1 - std::cos(pi * x)) / 2;
      dds = dv * pi * std::sin(pi * x) / (2 * tau);
    } else {
      s = v0 * ts + s_ramp + v1 * (t - ts - tau);
      ds = v1, dds = 0;
    }
  }
};

/// A ship on an Earth-fixed path (a chain of great circles, rhumb lines and small circles with a continuous
/// tangent) with a speed profile. Built by the factories below; immutable.
template <class S = double>
class ShipTrajectory {
 public:
  using Scalar = S;
  using Kind = typename detail::PathSegment<S>::Kind;

  /// One leg of the path: its kind, its length [m] (infinite for the last) and, for a small circle, the
  /// signed angular radius β [rad].
  struct Leg {
    Kind kind;
    double length = std::numeric_limits<double>::infinity();
    double beta = 0;
  };

  /// @throws InvalidParameter for a bad start, course, speed profile or leg.
  ShipTrajectory(const EarthParameters& earth, GeoPoint start, double course, SpeedProfile speed, std::vector<Leg> legs)
      : earth_(earth), speed_(speed) {
    earth.validate();
    if (earth.ellipsoidal())  // the closed forms below are the sphere's
      throw InvalidParameter("earth", "the sphere for a closed-form route (on an ellipsoid use a CommandedRoute)",
                             "an ellipsoid of flattening " + detail::format_value(earth.flattening));
    detail::validate_geo(start);
    detail::require_finite("course", course);
    speed.validate();
    if (legs.empty()) throw InvalidParameter("legs", "at least one leg", "none");
    const S R = S(earth.radius);
    const S cp = std::cos(S(start.latitude)), sp = std::sin(S(start.latitude));
    const S cl = std::cos(S(start.longitude)), sl = std::sin(S(start.longitude));
    Vector3<S> p(cp * cl, cp * sl, sp);
    const auto [e, n] = local_east_north<S>(p);
    Vector3<S> t = std::cos(S(course)) * n + std::sin(S(course)) * e;
    S s0 = 0;
    for (std::size_t i = 0; i < legs.size(); ++i) {
      const Leg& leg = legs[i];
      if (!(leg.length > 0)) throw InvalidParameter("leg length", "a value > 0", detail::format_value(leg.length));
      if (leg.kind == Kind::small_circle &&
          !(std::isfinite(leg.beta) && leg.beta != 0 && std::abs(leg.beta) < std::numbers::pi / 2))
        throw InvalidParameter("small circle radius", "0 < |beta| < pi/2 rad", detail::format_value(leg.beta));
      segments_.emplace_back(leg.kind, p, t, R, S(leg.beta));
      starts_.push_back(s0);
      if (i + 1 < legs.size()) {
        if (!std::isfinite(leg.length))
          throw InvalidParameter("leg length", "a finite length for all legs but the last", "inf");
        const auto end = segments_.back().eval(S(leg.length));
        p = end.p.normalized();
        t = (end.dp - p * p.dot(end.dp)).normalized();
        s0 += S(leg.length);
      }
    }
    starts_.push_back(std::numeric_limits<S>::infinity());
  }

  /// r1, ṙ1, r̈1 at t (inertial).
  BaseSample<S> sample(S t) const {
    S s, ds, dds;
    speed_.eval(t, s, ds, dds);
    std::size_t k = 0;
    while (s >= starts_[k + 1]) ++k;
    const auto pp = segments_[k].eval(s - starts_[k]);
    return detail::inertial_sample<S>(S(earth_.rotation_rate), t, pp.p, pp.dp * ds, pp.ddp * (ds * ds) + pp.dp * dds);
  }

  /// The Earth-fixed position (latitude, longitude) at t [rad].
  GeoPoint position(S t) const {
    S s, ds, dds;
    speed_.eval(t, s, ds, dds);
    std::size_t k = 0;
    while (s >= starts_[k + 1]) ++k;
    const Vector3<S> q = segments_[k].eval(s - starts_[k]).p;
    return {static_cast<double>(std::asin(std::clamp(q.z(), S(-1), S(1)))),
            static_cast<double>(std::atan2(q.y(), q.x()))};
  }

  /// Times where the acceleration r̈1 or its derivative is not smooth (leg junctions, speed change ends).
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    if (speed_.duration > 0) {
      out.push_back(speed_.t_start);
      out.push_back(speed_.t_start + speed_.duration);
    }
    for (std::size_t k = 1; k + 1 < starts_.size(); ++k) out.push_back(time_at_length(static_cast<double>(starts_[k])));
    std::sort(out.begin(), out.end());
    return out;
  }

  /// @throws InvalidParameter if a rhumb-line leg reaches a pole before t_end.
  void check_span(double t_end) const {
    S s, ds, dds;
    speed_.eval(S(t_end), s, ds, dds);
    for (std::size_t k = 0; k < segments_.size(); ++k) {
      const S len = std::min(s, starts_[k + 1]) - starts_[k];
      if (len > 0 && len >= segments_[k].max_length())
        throw InvalidParameter("t_end", "a time before the rhumb line reaches a pole", detail::format_value(t_end));
    }
  }

  const EarthParameters& earth() const { return earth_; }
  const SpeedProfile& speed_profile() const { return speed_; }

 private:
  /// The first time at which the arc length reaches s (the speed profile is monotone): bisection down to adjacent
  /// doubles, so that a breakpoint is the time where sample() switches legs, not a time near it (a step ending a
  /// fraction of a microsecond early straddles the jump of r̈1 and costs a cascade of rejected steps).
  double time_at_length(double s_target) const {
    double lo = 0, hi = 1;
    const auto s_at = [&](double t) {
      double s, ds, dds;
      speed_.eval(t, s, ds, dds);
      return s;
    };
    while (s_at(hi) < s_target && hi < 1e12) hi *= 2;
    for (int i = 0; i < 2100; ++i) {  // ~1100 halvings reach adjacent doubles from any [0, hi]
      const double mid = lo + (hi - lo) / 2;
      if (mid <= lo || mid >= hi) break;
      (s_at(mid) < s_target ? lo : hi) = mid;
    }
    return hi;
  }

  EarthParameters earth_;
  SpeedProfile speed_;
  std::vector<detail::PathSegment<S>> segments_;
  std::vector<S> starts_;
};

namespace detail {
template <class S>
typename ShipTrajectory<S>::Kind route_kind(Route r) {
  return r == Route::rhumb_line ? ShipTrajectory<S>::Kind::rhumb_line : ShipTrajectory<S>::Kind::great_circle;
}
/// Signed angular radius β of the small circle traced at `speed` [m/s] turning at `turn_rate` [rad/s]:
/// geodesic curvature κ = turn_rate / speed = cot β / R.
inline double small_circle_beta(const EarthParameters& earth, double speed, double turn_rate) {
  require_positive("speed", speed);
  require_finite("turn rate", turn_rate);
  if (turn_rate == 0) throw InvalidParameter("turn rate", "a finite value != 0", "0");
  return std::atan(speed / (earth.radius * turn_rate));
}
}  // namespace detail

/// A base at rest on the Earth at `where`.
template <class S = double>
ShipTrajectory<S> at_rest(const EarthParameters& earth, GeoPoint where) {
  return {earth, where, 0, SpeedProfile::constant(0), {{ShipTrajectory<S>::Kind::great_circle}}};
}

/// A constant course [rad, from north, clockwise] and speed [m/s] along a rhumb line or a great circle.
template <class S = double>
ShipTrajectory<S> straight_run(const EarthParameters& earth, GeoPoint start, double course, double speed,
                               Route route = Route::rhumb_line) {
  return {earth, start, course, SpeedProfile::constant(speed), {{detail::route_kind<S>(route)}}};
}

/// A straight run whose speed changes smoothly from speed0 to speed1 over [t_start, t_start + duration].
template <class S = double>
ShipTrajectory<S> speed_change(const EarthParameters& earth, GeoPoint start, double course, double speed0,
                               double speed1, double t_start, double duration, Route route = Route::rhumb_line) {
  detail::require_positive("speed change duration", duration);
  return {earth, start, course, SpeedProfile{speed0, speed1, t_start, duration}, {{detail::route_kind<S>(route)}}};
}

/// A straight run, at t_start a turn through `turn_angle` [rad] (> 0: to starboard) at the constant
/// `turn_rate` magnitude [rad/s] along a small circle, then a straight run again (same route kind).
/// The turn angle is measured by parallel transport (κ × arc length); the tangent is continuous.
template <class S = double>
ShipTrajectory<S> turn(const EarthParameters& earth, GeoPoint start, double course, double speed, double t_start,
                       double turn_angle, double turn_rate, Route route = Route::rhumb_line) {
  detail::require_positive("speed", speed);
  detail::require_non_negative("turn start", t_start);
  detail::require_finite("turn angle", turn_angle);
  if (turn_angle == 0) throw InvalidParameter("turn angle", "a finite value != 0", "0");
  detail::require_positive("turn rate", turn_rate);
  const double signed_rate = turn_angle > 0 ? turn_rate : -turn_rate;
  const double beta = detail::small_circle_beta(earth, speed, signed_rate);
  const double arc = std::abs(turn_angle) * speed / turn_rate;
  const auto kind = detail::route_kind<S>(route);
  std::vector<typename ShipTrajectory<S>::Leg> legs;
  if (t_start > 0) legs.push_back({kind, speed * t_start});
  legs.push_back({ShipTrajectory<S>::Kind::small_circle, arc, beta});
  legs.push_back({kind});
  return {earth, start, course, SpeedProfile::constant(speed), std::move(legs)};
}

/// A steady circulation from t = 0: a small circle at `speed` [m/s] and `turn_rate` [rad/s] (> 0 clockwise
/// seen from above), starting at `start` on `course`.
template <class S = double>
ShipTrajectory<S> circulation(const EarthParameters& earth, GeoPoint start, double course, double speed,
                              double turn_rate) {
  const double beta = detail::small_circle_beta(earth, speed, turn_rate);
  return {earth,
          start,
          course,
          SpeedProfile::constant(speed),
          {{ShipTrajectory<S>::Kind::small_circle, std::numeric_limits<double>::infinity(), beta}}};
}

/// A type-erased base trajectory (for choosing the motion at run time). Holds a shared immutable copy.
template <class S = double>
class AnyBaseTrajectory {
 public:
  using Scalar = S;
  template <BaseTrajectory B>
  requires(!std::same_as<std::decay_t<B>, AnyBaseTrajectory> && std::same_as<typename B::Scalar, S>)
      AnyBaseTrajectory(B b)
      : impl_(std::make_shared<Model<B>>(std::move(b))) {}  // NOLINT: implicit on purpose

  BaseSample<S> sample(S t) const { return impl_->sample(t); }
  std::vector<double> breakpoints() const { return impl_->breakpoints(); }
  void check_span(double t_end) const { impl_->check_span(t_end); }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual BaseSample<S> sample(S t) const = 0;
    virtual std::vector<double> breakpoints() const = 0;
    virtual void check_span(double t_end) const = 0;
  };
  template <class B>
  struct Model final : Concept {
    explicit Model(B b) : b_(std::move(b)) {}
    BaseSample<S> sample(S t) const override { return b_.sample(t); }
    std::vector<double> breakpoints() const override {
      if constexpr (HasBreakpoints<B>)
        return b_.breakpoints();
      else
        return {};
    }
    void check_span(double t_end) const override {
      if constexpr (HasSpanCheck<B>) b_.check_span(t_end);
    }
    B b_;
  };
  std::shared_ptr<const Concept> impl_;
};

}  // namespace gyro
