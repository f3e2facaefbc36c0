#pragma once
/// @file
/// A ship steered by commands: the speed over ground V [m/s] and the course χ [rad, from north, clockwise]
/// that a simulator (its autopilot) sets between steps, and the base motion they produce.
///
/// Smoothing. A commanded change is not applied as a step: a step of V or χ is a jump of ṙ1, an impulse on
/// an instrument (the ideal compass's H = a m R r1 × ṙ1 would have to jump with it). It is applied as a
/// linear ramp over the smoothing time τ, from the values at the command's time to the commanded ones: V and
/// χ stay continuous, V̇ and χ̇ are piecewise constant, and the acceleration r̈1 jumps at the ramp's two ends
/// (breakpoints: steer_to stops on them). A course change takes the short way round (350° → 10° turns 20° to
/// starboard); a command during a ramp starts a new ramp from where the old one has got to.
///
/// Kinematics on the sphere, in the ship's Earth-fixed latitude φ and longitude λ (on an ellipsoid R is the
/// meridian radius M(φ) in φ̇ and the normal radius N(φ) in λ̇, earth.hpp):
///   φ̇ = V cos χ / R,   λ̇ = V sin χ / (R cos φ),
/// so q = (cos φ cos λ, cos φ sin λ, sin φ) moves at q̇ = (V/R)(cos χ n + sin χ e), and
///   q̈ = q_φφ φ̇² + 2 q_φλ φ̇ λ̇ + q_λλ λ̇² + q_φ φ̈ + q_λ λ̈,
///   φ̈ = (V̇ cos χ − V χ̇ sin χ)/R,   λ̈ = (V̇ sin χ + V χ̇ cos χ)/(R cos φ) + λ̇ φ̇ tan φ.
/// A held course is a rhumb line (ShipTrajectory's rhumb legs in closed form). The course is undefined at the
/// poles: the kinematics hold for |φ| < 90°.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro {

/// The commanded speed and course, ramped linearly (see the file comment). Trivially copyable: it is a
/// model's inputs (HasInputs), saved with an integrator's state.
class Helm {
 public:
  /// Holding `speed` [m/s] >= 0 and `course` [rad] from the start. @throws InvalidParameter naming the value.
  static Helm steady(double speed, double course) {
    detail::require_non_negative("speed", speed);
    detail::require_finite("course", course);
    Helm h;
    h.speed_ref_ = h.speed_target_ = speed;
    h.course_ref_ = h.course_target_ = h.course_order_ = course;
    return h;
  }

  /// The helm after the command (speed, course) given at t: a ramp over `smoothing` [s] > 0 from the values
  /// at t, or the same helm when the command is the one in force (its ramp goes on). @throws InvalidParameter for a negative or non-finite
  /// speed, a non-finite course or smoothing <= 0, or t before the current ramp began.
  Helm command(double t, double speed, double course, double smoothing) const {
    detail::require_finite("command time", t);
    detail::require_non_negative("speed", speed);
    detail::require_finite("course", course);
    detail::require_positive("smoothing", smoothing);
    if (t < t_ref_) throw InvalidParameter("command time", "a time >= the last command's", detail::format_value(t));
    // the order in force (re-issued every tick by an autopilot) continues the current ramp
    if (speed == speed_target_ && (course == course_order_ || std::remainder(course - course_order_, 2 * std::numbers::pi) == 0))
      return *this;
    const double v0 = this->speed(t), c0 = this->course(t);
    const double dc = std::remainder(course - c0, 2 * std::numbers::pi);  // the short way round
    Helm h;
    h.t_ref_ = t;
    h.speed_ref_ = v0;
    h.course_ref_ = c0;
    h.speed_target_ = speed;
    h.course_target_ = c0 + dc;
    h.course_order_ = course;
    h.speed_rate_ = (speed - v0) / smoothing;
    h.course_rate_ = dc / smoothing;
    h.ramp_end_ = t + smoothing;
    return h;
  }

  /// At the ramp's end: holding the commanded values from there on.
  Helm settled() const {
    if (!ramping()) return *this;
    Helm h;
    h.t_ref_ = ramp_end_;
    h.speed_ref_ = h.speed_target_ = speed_target_;
    h.course_ref_ = h.course_target_ = course_target_;
    h.course_order_ = course_order_;
    return h;
  }

  /// V(t) [m/s] and χ(t) [rad] of this phase (a ramp is continued past its end only by round-off: steer_to
  /// settles it there).
  template <class S>
  S speed(S t) const {
    return S(speed_ref_) + S(speed_rate_) * (t - S(t_ref_));
  }
  template <class S>
  S course(S t) const {
    return S(course_ref_) + S(course_rate_) * (t - S(t_ref_));
  }
  double speed_rate() const { return speed_rate_; }    ///< V̇ [m/s²]
  double course_rate() const { return course_rate_; }  ///< χ̇ [rad/s]
  double speed_target() const { return speed_target_; }
  double course_target() const { return course_target_; }
  /// The end of the current ramp (+inf when holding).
  double ramp_end() const { return ramp_end_; }
  bool ramping() const { return ramp_end_ < std::numeric_limits<double>::infinity(); }
  bool operator==(const Helm&) const = default;

 private:
  double t_ref_ = 0, speed_ref_ = 0, course_ref_ = 0, speed_rate_ = 0, course_rate_ = 0;
  double speed_target_ = 0, course_target_ = 0;
  double course_order_ = 0;  // the course as commanded (course_target_ is the ramp's end, the short way round)
  double ramp_end_ = std::numeric_limits<double>::infinity();
};

/// The base sample of a steered ship at (φ, λ) and the position's rates (φ̇, λ̇) [rad/s].
template <class S>
struct SteeredMotion {
  BaseSample<S> base;
  S latitude_rate, longitude_rate;
  S latitude_acceleration, longitude_acceleration;  ///< φ̈, λ̈ [rad/s²]
};

/// r1, ṙ1, r̈1 and (φ̇, λ̇) of the ship at latitude φ, longitude λ [rad] at t under `helm` (file comment).
template <class S>
SteeredMotion<S> steered_motion(const EarthParameters& earth, const Helm& helm, S t, S lat, S lon) {
  // on an ellipsoid φ̇ = V cos χ / M(φ), λ̇ = V sin χ / (N(φ) cos φ) (earth.hpp); the radii's rates add
  // −φ̇² M'/M to φ̈ and −λ̇ φ̇ N'/N to λ̈ (0 on the sphere, whose numbers stay those of R)
  const PrincipalRadii<S> rad = earth.radii<S>(lat);
  const S M = rad.meridian, N = rad.normal;
  const S V = helm.speed(t), chi = helm.course(t), Vd = S(helm.speed_rate()), chid = S(helm.course_rate());
  const S cp = std::cos(lat), sp = std::sin(lat);
  const S cc = std::cos(chi), sc = std::sin(chi);
  const S phid = V * cc / M, lamd = V * sc / (N * cp);
  const S phidd = (Vd * cc - V * chid * sc) / M - phid * phid * rad.d_meridian / M;
  const S lamdd = (Vd * sc + V * chid * cc) / (N * cp) + lamd * phid * sp / cp - lamd * phid * rad.d_normal / N;
  return {detail::geodetic_sample<S>(S(earth.rotation_rate), t, lat, lon, phid, lamd, phidd, lamdd), phid, lamd, phidd,
          lamdd};
}

namespace detail {
/// @throws InvalidParameter once the ship comes within 1e-6 rad of a pole, where the course is undefined.
inline void require_off_pole(double lat) {
  if (!(std::abs(lat) < std::numbers::pi / 2 - 1e-6))
    throw InvalidParameter("latitude", "|latitude| < 90 deg (the course is undefined at a pole)", format_value(lat));
}
}  // namespace detail

/// Advances `in`, an integrator (Dop853Integrator) of a model whose inputs are a Helm, exactly onto t (made its
/// stop time), stopping on each ramp end on the way and settling the helm there, so no step straddles a jump
/// of r̈1. A simulator's loop is: steer_to(in, t + dt); read in.state(); in.set_inputs(helm.command(...)).
/// @throws InvalidParameter when t is before time() or the integrator already went past a ramp end.
template <class Integrator>
const typename Integrator::State& steer_to(Integrator& in, double t) {
  detail::require_finite("t", t);
  if (t < static_cast<double>(in.time()))
    throw InvalidParameter("t", "a time >= the integrator's time " + detail::format_value(double(in.time())),
                           detail::format_value(t));
  for (;;) {
    const double b = in.model().inputs().ramp_end();
    if (!(b <= t)) break;
    if (b < static_cast<double>(in.time()))
      throw InvalidParameter("helm ramp end", "a time the integrator has not passed", detail::format_value(b));
    if (b > static_cast<double>(in.time())) {
      in.set_stop_time(b);
      in.advance_to(b);
    }
    in.set_inputs(in.model().inputs().settled());
  }
  in.set_stop_time(t);
  in.advance_to(t);
  return in.state();
}

/// One timed command of a CommandedRoute: at `t` [s], speed [m/s] and course [rad].
struct HelmCommand {
  double t = 0;
  double speed = 0;
  double course = 0;
};

/// The ship's latitude and longitude alone, steered by a Helm (the kinematics of the file comment).
template <class S = double>
class HelmKinematics {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<S, 2, 1>;
  using Inputs = Helm;
  HelmKinematics(const EarthParameters& earth, const Helm& helm) : earth_(earth), helm_(helm) { earth.validate(); }
  void rhs(S t, const State& x, State& dx) const {
    const PrincipalRadii<S> rad = earth_.radii<S>(x[0]);
    const S V = helm_.speed(t), chi = helm_.course(t);
    dx[0] = V * std::cos(chi) / rad.meridian;
    dx[1] = V * std::sin(chi) / (rad.normal * std::cos(x[0]));
  }
  const Helm& inputs() const { return helm_; }
  void set_inputs(const Helm& h) { helm_ = h; }

 private:
  EarthParameters earth_;
  Helm helm_;
};

/// A base trajectory from a schedule of helm commands known in advance (the route API's view of what a
/// simulator's autopilot does step by step): the helm's phases in time, and the position tabulated by
/// integrating the kinematics with DOP853 at rtol 1e-14, stopping at every command and ramp end, with knots
/// at most `knot_spacing` apart; between knots φ and λ are quintic Hermite interpolants of the values and of
/// their first two derivatives (from the kinematics), and ṙ1, r̈1 come from the kinematics at the interpolated
/// position. Knot spacing 10 s keeps the interpolation error ~ h⁶ max|φ⁽⁶⁾| / 46080 below 1e-15 rad for the
/// turn rates of ships (φ⁽ᵏ⁾ ~ (V/R) χ̇ᵏ⁻¹).
template <class S = double>
class CommandedRoute {
 public:
  using Scalar = S;

  /// @throws InvalidParameter for a bad start, command (unsorted times, bad speed/course), smoothing, span,
  ///         or a route reaching a pole before t_end.
  CommandedRoute(const EarthParameters& earth, GeoPoint start, Helm initial, std::vector<HelmCommand> commands,
                 double smoothing, double t_end, double knot_spacing = 10)
      : earth_(earth) {
    earth.validate();
    detail::validate_geo(start);
    detail::require_positive("t_end", t_end);
    detail::require_positive("knot spacing", knot_spacing);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      detail::require_non_negative("command time", commands[i].t);
      if (i > 0 && commands[i].t < commands[i - 1].t)
        throw InvalidParameter("command time", "times in ascending order", detail::format_value(commands[i].t));
    }
    Dop853Options opt;
    opt.tolerances.rtol = 1e-14;
    opt.tolerances.atol = 1e-16;  // φ, λ are of order 1 rad
    Dop853Integrator<HelmKinematics<double>> in(HelmKinematics<double>(earth, initial), opt);
    in.reset(0, Eigen::Vector2d(start.latitude, start.longitude));
    std::size_t next = 0;
    double t = 0;
    while (true) {
      // this phase runs from t to the next command or ramp end (or t_end)
      const Helm h = in.model().inputs();
      double t_next = std::min(t_end, h.ramp_end());
      if (next < commands.size()) t_next = std::min(t_next, commands[next].t);
      if (t_next > t) {  // (a command at a ramp's end, or two at one time, make a phase of no length)
        Phase ph{t, h, {}};
        const int n = std::max(1, static_cast<int>(std::ceil((t_next - t) / knot_spacing)));
        for (int k = 0; k <= n; ++k) {
          const double tk = k == n ? t_next : t + (t_next - t) * k / n;
          if (tk > static_cast<double>(in.time())) {
            in.set_stop_time(tk);
            in.advance_to(tk);
          }
          const Eigen::Vector2d x = in.state();
          detail::require_off_pole(x[0]);
          ph.knots.push_back(knot(h, tk, x[0], x[1]));
        }
        phases_.push_back(std::move(ph));
      }
      t = t_next;
      if (t >= t_end) break;
      if (h.ramping() && h.ramp_end() <= t) in.set_inputs(h.settled());
      while (next < commands.size() && commands[next].t <= t) {
        const auto& c = commands[next++];
        in.set_inputs(in.model().inputs().command(c.t, c.speed, c.course, smoothing));
      }
    }
    t_end_ = t_end;
  }

  BaseSample<S> sample(S t) const { return motion(t).base; }

  /// The Earth-fixed position at t [rad].
  GeoPoint position(S t) const {
    const auto [ph, lat, lon] = locate(t);
    return {static_cast<double>(lat), static_cast<double>(lon)};
  }

  /// The commands' times and the ramps' ends: where r̈1 jumps.
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    for (std::size_t i = 1; i < phases_.size(); ++i) out.push_back(phases_[i].t0);
    return out;
  }

  /// @throws InvalidParameter for t_end beyond the tabulated span.
  void check_span(double t_end) const {
    if (!(t_end <= t_end_))
      throw InvalidParameter("t_end", "a time <= the route's span " + detail::format_value(t_end_),
                             detail::format_value(t_end));
  }

 private:
  struct Knot {
    double t, lat, lon, lat_d, lon_d, lat_dd, lon_dd;
  };
  struct Phase {
    double t0;
    Helm helm;
    std::vector<Knot> knots;
  };

  Knot knot(const Helm& h, double t, double lat, double lon) const {
    const auto m = steered_motion<double>(earth_, h, t, lat, lon);  // φ̈, λ̈ from the kinematics (file comment)
    return {t, lat, lon, m.latitude_rate, m.longitude_rate, m.latitude_acceleration, m.longitude_acceleration};
  }

  /// Quintic Hermite interpolation on [0, h] of (y, y', y'') at both ends, at s in [0, 1].
  static S hermite5(S s, S h, double y0, double d0, double dd0, double y1, double d1, double dd1) {
    const S s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    const S h00 = 1 - 10 * s3 + 15 * s4 - 6 * s5, h10 = s - 6 * s3 + 8 * s4 - 3 * s5;
    const S h20 = (s2 - 3 * s3 + 3 * s4 - s5) / 2, h01 = 10 * s3 - 15 * s4 + 6 * s5;
    const S h11 = -4 * s3 + 7 * s4 - 3 * s5, h21 = (s3 - 2 * s4 + s5) / 2;
    return h00 * S(y0) + h10 * h * S(d0) + h20 * h * h * S(dd0) + h01 * S(y1) + h11 * h * S(d1) +
           h21 * h * h * S(dd1);
  }

  std::tuple<const Phase*, S, S> locate(S t) const {
    // the phase: the last one starting at or before t (right-continuous at a breakpoint)
    auto it = std::upper_bound(phases_.begin(), phases_.end(), static_cast<double>(t),
                               [](double v, const Phase& p) { return v < p.t0; });
    const Phase& ph = it == phases_.begin() ? phases_.front() : *std::prev(it);
    const auto& ks = ph.knots;
    auto kt = std::upper_bound(ks.begin(), ks.end(), static_cast<double>(t),
                               [](double v, const Knot& k) { return v < k.t; });
    std::size_t i = kt == ks.begin() ? 0 : static_cast<std::size_t>(kt - ks.begin()) - 1;
    i = std::min(i, ks.size() - 2);
    const Knot &a = ks[i], &b = ks[i + 1];
    const S h = S(b.t - a.t), s = (t - S(a.t)) / h;
    return {&ph, hermite5(s, h, a.lat, a.lat_d, a.lat_dd, b.lat, b.lat_d, b.lat_dd),
            hermite5(s, h, a.lon, a.lon_d, a.lon_dd, b.lon, b.lon_d, b.lon_dd)};
  }

  SteeredMotion<S> motion(S t) const {
    const auto [ph, lat, lon] = locate(t);
    return steered_motion<S>(earth_, ph->helm, t, lat, lon);
  }

  EarthParameters earth_;
  std::vector<Phase> phases_;
  double t_end_ = 0;
};

}  // namespace gyro
