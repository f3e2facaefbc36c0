#pragma once
/// @file
/// The gyrohorizoncompass (Zhbanov, PMTF 1962): a two-gyro pendulum whose compass vertical r follows the
/// local vertical r1 of a manoeuvring base.
///
/// Equations (inertial frame, dot = d/dt there), state x = (H [kg m²/s], r [1]), 6 numbers:
///   f  = r̈1 + (g/R) r1                                                   (specific force / R)
/// (g/R: the Schuler tuning of the Earth model, earth.hpp; on an ellipsoid γ(φ)/√(MN) at the base's latitude)
///   Ḣ  = a m R r × (f + F) + r a m R M_z  [+ (ȧ/a) H, the compensating moment, when a = a(t)]   (4.1)
///   ω  = H × Ḣ / H² + (1 + ε) H / (a m R) + Δ H / |H|                     (4.1), ε = detuning
///   ṙ  = ω × r.
/// With Δ = F = M_z = 0, ε = 0 and H·r = 0 this is the ideal compass (1.2): ṙ = H × r/(amR), because
/// (H × Ḣ) × r = -H (Ḣ·r) + Ḣ (H·r) = 0 there. The generalized imbalance δ (6.3) enters through (6.1),
/// with g/R for the misprinted "∂/R" and H1 ≈ |H| (first order in δ):
///   Δ = -δ a m R (f·H)/H²,   M_z = -δ f·(H × r)/|H|,   F = 0.
/// Invariants: |r| = 1 exactly (ṙ = ω × r) and H·r = 0 (d(H·r)/dt = (H·r)(H·Ḣ)/H²).
/// The variable metacentric height is a(t) = a (1 + η sin(2π t/T_a)); the ideal property survives it only
/// with the moment (ȧ/a) H (section 1 of the paper).
/// With the start (1.5), r(0) = r1(0), H(0) = a m R r1 × ṙ1(0), the ideal compass keeps r = r1 for any
/// manoeuvre (1.6).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/piecewise.hpp"
#include "gyro/ode/model.hpp"

namespace gyro {

/// Parameters of the gyrohorizoncompass. Realistic defaults (physics notes §3): m = 10 kg, a = 0.95 mm.
struct HorizonCompassParameters {
  EarthParameters earth;                 ///< R, U, g
  double mass = 10;                      ///< m [kg]
  double metacentric_height = 0.95e-3;   ///< a [m] (mean value when it varies)
  double delta = 0;                      ///< generalized imbalance δ (6.3) [rad]
  double detuning = 0;                   ///< ε: the rate about H is (1 + ε) H/(amR) instead of (2) [1]
  double height_variation = 0;           ///< η: a(t) = a (1 + η sin(2π t / T_a)), |η| < 1 [1]
  double height_variation_period = 600;  ///< T_a [s]
  bool compensate_height_rate = true;    ///< apply the moment (ȧ/a) H when a varies

  /// @throws InvalidParameter naming the first bad field.
  void validate() const {
    earth.validate();
    detail::require_positive("mass", mass);
    detail::require_positive("metacentric_height", metacentric_height);
    detail::require_finite("delta", delta);
    if (!(std::abs(delta) < 0.1)) throw InvalidParameter("delta", "|delta| < 0.1 rad", detail::format_value(delta));
    detail::require_finite("detuning", detuning);
    if (!(std::abs(detuning) < 1)) throw InvalidParameter("detuning", "|detuning| < 1", detail::format_value(detuning));
    detail::require_finite("height_variation", height_variation);
    if (!(std::abs(height_variation) < 1))
      throw InvalidParameter("height_variation", "|height_variation| < 1", detail::format_value(height_variation));
    detail::require_positive("height_variation_period", height_variation_period);
  }
  /// a m R at the mean height [kg m²].
  double amR() const { return metacentric_height * mass * earth.radius; }
};

/// Extra perturbations of (4.1) returned by a user perturbation: Δ [1/s], F [1/s²] (⊥ r), M_z [1/s²].
template <class S>
struct PerturbationTerms {
  S Delta = 0;
  Vector3<S> F = Vector3<S>::Zero();
  S Mz = 0;
};

/// The default: no perturbation beyond those in HorizonCompassParameters.
struct NoPerturbation {
  template <class S>
  PerturbationTerms<S> operator()(S, const Vector3<S>&, const Vector3<S>&, const BaseSample<S>&) const {
    return {};
  }
};

namespace detail {

/// a(t)/a and ȧ/a(t) of the variable metacentric height a(t) = a (1 + η sin(2π t/T_a)).
template <class S>
void height_ratio(const HorizonCompassParameters& p, S t, S& a_rel, S& a_rate) {
  if (p.height_variation == 0) {
    a_rel = 1, a_rate = 0;
    return;
  }
  const S w = S(2) * std::numbers::pi_v<S> / S(p.height_variation_period), eta = S(p.height_variation);
  a_rel = S(1) + eta * std::sin(w * t);
  a_rate = eta * w * std::cos(w * t) / a_rel;
}

/// The compass's equations (4.1)/(6.1) over one base sample b = (r1, ṙ1, r̈1) at t: Ḣ and ṙ. Shared by the
/// compass on a given trajectory (HorizonCompass) and the one whose base is steered by inputs.
template <class S, class Perturbation>
void horizon_compass_rate(const HorizonCompassParameters& p, const Perturbation& perturbation, S t, const Vector3<S>& H,
                          const Vector3<S>& r, const BaseSample<S>& b, Vector3<S>& Hdot, Vector3<S>& rdot) {
  // the Schuler tuning g/R at the base's latitude (earth.hpp: γ(φ)/√(MN) on an ellipsoid), sin φ = r1·ẑ
  const S g_over_R = p.earth.schuler_rate_squared_at_sin<S>(b.r1.z());
  const Vector3<S> f = b.a1 + g_over_R * b.r1;
  S a_rel, a_rate;
  height_ratio(p, t, a_rel, a_rate);
  const S amR = S(p.amR()) * a_rel;
  const S H2 = H.squaredNorm(), Hn = std::sqrt(H2);

  PerturbationTerms<S> pt = perturbation(t, H, r, b);
  if (p.delta != 0) {  // (6.1)
    const S d = S(p.delta);
    pt.Delta += -d * amR * f.dot(H) / H2;
    pt.Mz += -d * f.dot(H.cross(r)) / Hn;
  }
  Hdot = amR * r.cross(f + pt.F) + r * (amR * pt.Mz);
  if (p.compensate_height_rate) Hdot += a_rate * H;
  const Vector3<S> omega = H.cross(Hdot) / H2 + (S(1) + S(p.detuning)) * H / amR + pt.Delta * H / Hn;
  rdot = omega.cross(r);
}

/// The compass state (H, r) with r tilted by (tilt_n, tilt_e) [rad] from r1 (rotated by the angle
/// √(tilt_n² + tilt_e²) towards north/east) and H = a(t0) m R r × ṙ1; (0, 0) is the ideal start (1.5).
template <class S, class State>
State tilted_compass_start(const HorizonCompassParameters& p, S t0, const BaseSample<S>& b, S tilt_n, S tilt_e) {
  const auto [e, n] = local_east_north<S>(b.r1);
  const S ang = std::hypot(tilt_n, tilt_e);
  Vector3<S> r = b.r1;
  if (ang > 0) r = std::cos(ang) * b.r1 + std::sin(ang) * (tilt_n * n + tilt_e * e) / ang;
  S a_rel, a_rate;
  height_ratio(p, t0, a_rel, a_rate);
  State x = State::Zero();
  x.template head<3>() = S(p.amR()) * a_rel * r.cross(b.v1);
  x.template segment<3>(3) = r;
  return x;
}

}  // namespace detail

/// The gyrohorizoncompass model (an OdeModel with a first integral |r|²).
/// @tparam Base a BaseTrajectory; @tparam Perturbation callable (t, H, r, base) -> PerturbationTerms.
template <class S = double, BaseTrajectory Base = AnyBaseTrajectory<S>, class Perturbation = NoPerturbation>
requires std::same_as<typename Base::Scalar, S>
class HorizonCompass {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<S, 6, 1>;

  /// @throws InvalidParameter for bad parameters.
  HorizonCompass(HorizonCompassParameters p, Base base, Perturbation perturbation = {})
      : p_(std::move(p)), base_(std::move(base)), perturbation_(std::move(perturbation)) {
    p_.validate();
  }

  void rhs(S t, const State& x, State& dxdt) const {
    Vector3<S> Hdot, rdot;
    detail::horizon_compass_rate(p_, perturbation_, t, Vector3<S>(x.template head<3>()), Vector3<S>(x.template tail<3>()),
                                 base_.sample(t), Hdot, rdot);
    dxdt.template head<3>() = Hdot;
    dxdt.template tail<3>() = rdot;
  }

  /// |r|², a first integral (equal to 1).
  S first_integral(S, const State& x) const { return x.template tail<3>().squaredNorm(); }

  /// The two monitors: |r| - 1 and H·r/|H| (both 0 on the compass's manifold).
  std::pair<S, S> monitors(const State& x) const {
    const Vector3<S> H = x.template head<3>(), r = x.template tail<3>();
    return {r.norm() - S(1), H.dot(r) / H.norm()};
  }

  /// The ideal start (1.5)/(1.3) at t0: r = r1, H = a(t0) m R r1 × ṙ1.
  State ideal_start(S t0) const { return tilted_start(t0, 0, 0); }

  /// The quasi-steady start of the imbalanced compass on a steady course (first order in δ), from (6.4):
  /// the forced response to the slow turning of v1 at ω_v = (r1 × v1)·(dv1/dt)/v1² about r1 is
  ///   w = u - v1 = -(δ/|v1|) r1 × dv1/dt   (on a fixed base δ tan φ v1, along v1),
  ///   ρ = -(R/g) dw/dt = -(R/g) ω_v r1 × w   (w turns with v1).
  /// Unlike (1.5) it excites no Schuler oscillation of order δ.
  State steady_start(S t0) const {
    const BaseSample<S> b = base_.sample(t0);
    const Vector3<S> dv1 = b.a1 - b.r1 * b.r1.dot(b.a1);
    const S v1n = b.v1.norm();
    const Vector3<S> w = -(S(p_.delta) / v1n) * b.r1.cross(dv1);
    const S omega_v = b.r1.cross(b.v1).dot(dv1) / (v1n * v1n);
    const Vector3<S> rho = -(S(1) / p_.earth.schuler_rate_squared_at_sin<S>(b.r1.z())) * omega_v * b.r1.cross(w);
    const Vector3<S> r = (b.r1 + rho).normalized();
    S a_rel, a_rate;
    detail::height_ratio(p_, t0, a_rel, a_rate);
    State x;
    x.template head<3>() = S(p_.amR()) * a_rel * r.cross(b.v1 + w);
    x.template tail<3>() = r;
    return x;
  }

  /// A start with the compass vertical tilted by (tilt_n, tilt_e) [rad] from r1 (rotated by the angle
  /// √(tilt_n² + tilt_e²) towards north/east), ṙ = ṙ1 projected: H = a m R r × ṙ1.
  State tilted_start(S t0, S tilt_n, S tilt_e) const {
    return detail::tilted_compass_start<S, State>(p_, t0, base_.sample(t0), tilt_n, tilt_e);
  }

  const HorizonCompassParameters& parameters() const { return p_; }
  const Base& base() const { return base_; }

 private:
  HorizonCompassParameters p_;
  Base base_;
  Perturbation perturbation_;
};

/// Options of integrate_horizon.
struct HorizonIntegrationOptions {
  double rtol = 1e-12;  ///< relative tolerance; H components get atol = rtol·a m R·|ṙ1(t0)|, r gets rtol
  double dt_out = 60;   ///< output spacing [s]; outputs at t0 + k dt_out and t_end
  long max_steps = 100'000'000;
};

/// Integrates a compass (any OdeModel whose base() is a BaseTrajectory) from (t0, x0) to t_end with DOP853,
/// restarting at the trajectory's breakpoints (integrate_piecewise), calling observer(t, x) at t0 + k dt_out
/// and t_end. The observer may return false to stop. Returns the number of outputs written.
/// The tolerances are scaled to the state: H is of order a·m·R·|ṙ1|, r is a unit vector. `checkpoints`: see
/// integrate_piecewise (x0 is still the start of the run when it resumes one).
/// @throws InvalidParameter for bad options or a trajectory not defined up to t_end.
template <class Model, class Observer>
long integrate_horizon(const Model& model, double t0, const typename Model::State& x0, double t_end,
                       Observer&& observer, const HorizonIntegrationOptions& opt = {},
                       const ScheduleCheckpoints* checkpoints = nullptr) {
  using Base = std::decay_t<decltype(model.base())>;
  detail::validate_span(t0, x0, t_end);  // before the trajectory is asked about t_end
  if constexpr (HasSpanCheck<Base>) model.base().check_span(t_end);
  std::vector<double> bps;
  if constexpr (HasBreakpoints<Base>) bps = model.base().breakpoints();
  std::sort(bps.begin(), bps.end());

  Dop853Options dop;
  dop.tolerances.rtol = opt.rtol;
  const double hscale = static_cast<double>(x0.template head<3>().norm());
  dop.tolerances.atol_vector = {opt.rtol * hscale, opt.rtol * hscale, opt.rtol * hscale, opt.rtol, opt.rtol, opt.rtol};
  dop.max_steps = opt.max_steps;
  using S = typename Model::Scalar;
  return integrate_piecewise(model, S(t0), x0, S(t_end), opt.dt_out, std::forward<Observer>(observer), dop, bps,
                             checkpoints);
}

}  // namespace gyro
