#pragma once
/// @file
/// The gyrohorizoncompass on a ship a simulator steers step by step: its base motion comes from inputs, the
/// commanded speed over ground and course (a Helm, models/helm.hpp), and the ship's position is integrated
/// on the sphere together with the compass. State x = (H [kg m²/s], r [1], φ [rad], λ [rad]), 8 numbers:
/// H and r obey the compass equations (4.1)/(6.1) of models/horizon_compass.hpp over the base sample that
/// the helm and (φ, λ) give, and (φ̇, λ̇) are the helm's kinematics. For a base known in advance use
/// HorizonCompass over a BaseTrajectory (the routes of models/base_motion.hpp, or a CommandedRoute).
///
/// The ideal compass stays ideal here too: with the start (1.5) r = r1 for any helm, because V and χ are
/// continuous (the helm ramps them), so ṙ1 is, and H = a m R r1 × ṙ1 needs no jump.
///
/// Stepping (a simulator's loop at its own clock):
///   const SteeredHorizonCompass compass(p, Helm::steady(v, course));
///   const auto x0 = compass.ideal_start(0, {lat, lon});
///   Dop853Integrator in(compass, steered_compass_options(1e-11, x0));
///   in.reset(0, x0);
///   for (t = 0; t < t_end; t += dt) {
///     steer_to(in, t + dt);                                            // exactly onto t + dt
///     in.set_inputs(in.model().inputs().command(t + dt, v, course, smoothing));  // the autopilot's new orders
///   }

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <utility>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/helm.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro {

/// The gyrohorizoncompass with its base steered by a Helm (an OdeModel with inputs and the first integral |r|²).
template <class S = double, class Perturbation = NoPerturbation>
class SteeredHorizonCompass {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 8;
  using State = Eigen::Matrix<S, 8, 1>;
  using Inputs = Helm;

  /// @throws InvalidParameter for bad parameters.
  SteeredHorizonCompass(HorizonCompassParameters p, Helm helm, Perturbation perturbation = {})
      : p_(std::move(p)), helm_(helm), perturbation_(std::move(perturbation)) {
    p_.validate();
  }

  void rhs(S t, const State& x, State& dxdt) const {
    const SteeredMotion<S> m = steered_motion<S>(p_.earth, helm_, t, x[6], x[7]);
    Vector3<S> Hdot, rdot;
    detail::horizon_compass_rate(p_, perturbation_, t, Vector3<S>(x.template head<3>()),
                                 Vector3<S>(x.template segment<3>(3)), m.base, Hdot, rdot);
    dxdt.template head<3>() = Hdot;
    dxdt.template segment<3>(3) = rdot;
    dxdt[6] = m.latitude_rate;
    dxdt[7] = m.longitude_rate;
  }

  const Helm& inputs() const { return helm_; }
  void set_inputs(const Helm& h) { helm_ = h; }

  /// r1, ṙ1, r̈1 of the base in state x at t.
  BaseSample<S> base_sample(S t, const State& x) const { return steered_motion<S>(p_.earth, helm_, t, x[6], x[7]).base; }
  /// The ship's Earth-fixed position in state x [rad].
  static GeoPoint position(const State& x) {
    return {static_cast<double>(x[6]), std::remainder(static_cast<double>(x[7]), 2 * std::numbers::pi)};
  }

  /// The ideal start (1.5) at t0 with the ship at `where`: r = r1, H = a m R r1 × ṙ1.
  /// @throws InvalidParameter for a bad position.
  State ideal_start(S t0, GeoPoint where) const { return tilted_start(t0, where, 0, 0); }
  /// As HorizonCompass::tilted_start, with the ship at `where`.
  State tilted_start(S t0, GeoPoint where, S tilt_n, S tilt_e) const {
    detail::validate_geo(where);
    const S lat = S(where.latitude), lon = S(where.longitude);
    State x = detail::tilted_compass_start<S, State>(p_, t0, steered_motion<S>(p_.earth, helm_, t0, lat, lon).base,
                                                      tilt_n, tilt_e);
    x[6] = lat;
    x[7] = lon;
    return x;
  }

  /// |r|², a first integral (equal to 1).
  S first_integral(S, const State& x) const { return x.template segment<3>(3).squaredNorm(); }

  const HorizonCompassParameters& parameters() const { return p_; }

 private:
  HorizonCompassParameters p_;
  Helm helm_;
  Perturbation perturbation_;
};

/// DOP853 options for the steered compass at `rtol` from the start x0, scaled as integrate_horizon scales them:
/// H is of order |H(0)| = a·m·R·|ṙ1|, r is a unit vector, φ and λ are angles of order 1.
/// @throws InvalidParameter for rtol <= 0 or a start with H = 0.
template <class State>
Dop853Options steered_compass_options(double rtol, const State& x0) {
  detail::require_positive("rtol", rtol);
  const double h = rtol * static_cast<double>(x0.template head<3>().norm());
  if (!(h > 0)) throw InvalidParameter("x0", "a start with H != 0", "H = 0");
  Dop853Options o;
  o.tolerances.rtol = rtol;
  o.tolerances.atol_vector = {h, h, h, rtol, rtol, rtol, rtol, rtol};
  return o;
}

}  // namespace gyro
