#pragma once
/// @file
/// The linearised gyrohorizoncompass of Zhbanov (1962), as models of the common interface.
///
/// Both with the state (ρ, u) in inertial components (vectors of the horizontal plane Γ; d/dt in a frame not
/// rotating about r1 is x' = ẋ + r1 (v1·x) for x ⊥ r1):
///   (3.7)  dρ/dt = u - v1,                          du/dt = dv1/dt - (g/R) ρ
///   (6.4)  dρ/dt = u - v1 + (δ/u) r1 × (dv1/dt - (g/R) ρ),   du/dt = dv1/dt - (g/R) ρ
///   optionally with the θv1 term of (3.6) kept: du/dt += v1 (v1·ρ)  (θ = -u·ρ/k, the corrected sign)
/// and the corrected (6.5), state (w, w') with w = u - v1:
///   w'' + (g/R) w + (g/R)(δ/u) r1 × w' = -(g/R)(δ/u) r1 × dv1/dt     (both δ terms carry g/R)
/// Here u = |v1| (first order) and dv1/dt = r̈1 - r1 (r1·r̈1) (3.4). The closed-form results they are checked
/// against are in gyro/analysis/horizon_analysis.hpp.

#include <Eigen/Core>
#include <cmath>
#include <concepts>
#include <utility>

#include "gyro/models/horizon_observables.hpp"
#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"

namespace gyro {

/// The horizontal part of r̈1: dv1/dt of (3.4) [1/s²].
template <class S>
Vector3<S> horizontal_acceleration(const BaseSample<S>& b) {
  return b.a1 - b.r1 * b.r1.dot(b.a1);
}

/// Options of the linearised models.
struct LinearHorizonOptions {
  double delta = 0;            ///< δ of (6.4) [rad]; 0 gives (3.7)
  bool theta_v1_term = false;  ///< keep the θv1 term of (3.6) (dropped by (3.7) and (6.4))
};

/// The linearised compass (3.7)/(6.4), state (ρ, u) in inertial components [rad, 1/s].
template <class S = double, BaseTrajectory Base = AnyBaseTrajectory<S>>
requires std::same_as<typename Base::Scalar, S>
class LinearHorizonCompass {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<S, 6, 1>;

  /// @throws InvalidParameter for bad Earth parameters or δ.
  LinearHorizonCompass(const EarthParameters& earth, Base base, LinearHorizonOptions opt = {})
      : earth_(earth), base_(std::move(base)), opt_(opt) {
    earth.validate();
    detail::require_finite("delta", opt.delta);
  }

  void rhs(S t, const State& x, State& dxdt) const {
    const BaseSample<S> b = base_.sample(t);
    const Vector3<S> rho = x.template head<3>(), u = x.template tail<3>();
    const S gR = S(earth_.gravity / earth_.radius);
    const Vector3<S> A = horizontal_acceleration(b) - gR * rho;  // dv1/dt - (g/R) ρ
    Vector3<S> drho = u - b.v1, du = A;
    if (opt_.delta != 0) drho += (S(opt_.delta) / b.v1.norm()) * b.r1.cross(A);
    if (opt_.theta_v1_term) du += b.v1 * b.v1.dot(rho);
    // back from the frame not rotating about r1 to inertial components
    dxdt.template head<3>() = drho - b.r1 * b.v1.dot(rho);
    dxdt.template tail<3>() = du - b.r1 * b.v1.dot(u);
  }

  /// (ρ, u) of a nonlinear compass state x = (H, r) at t: ρ = r - (r·r1) r1, u = horizontal part of H×r/(amR).
  template <class CompassState>
  State state_from_compass(S t, const CompassState& x, S amR) const {
    const BaseSample<S> b = base_.sample(t);
    const Vector3<S> H = x.template head<3>(), r = x.template tail<3>();
    const Vector3<S> v = H.cross(r) / amR;
    State out;
    out.template head<3>() = r - b.r1 * b.r1.dot(r);
    out.template tail<3>() = v - b.r1 * b.r1.dot(v);
    return out;
  }

  /// Tilt and azimuth error of a state (same definitions as the nonlinear model).
  HorizonObservables<S> observables(S t, const State& x) const {
    return horizon_observables_from<S>(base_.sample(t), x.template head<3>(), x.template tail<3>());
  }

  const Base& base() const { return base_; }

 private:
  EarthParameters earth_;
  Base base_;
  LinearHorizonOptions opt_;
};

/// The corrected (6.5): the second-order equation of w = u - v1, state (w, w') [1/s, 1/s²].
template <class S = double, BaseTrajectory Base = AnyBaseTrajectory<S>>
requires std::same_as<typename Base::Scalar, S>
class ImbalanceEllipseModel {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<S, 6, 1>;

  ImbalanceEllipseModel(const EarthParameters& earth, Base base, double delta)
      : earth_(earth), base_(std::move(base)), delta_(delta) {
    earth.validate();
    detail::require_finite("delta", delta);
  }

  void rhs(S t, const State& x, State& dxdt) const {
    const BaseSample<S> b = base_.sample(t);
    const Vector3<S> w = x.template head<3>(), wp = x.template tail<3>();
    const S gR = S(earth_.gravity / earth_.radius), k = gR * S(delta_) / b.v1.norm();
    const Vector3<S> wpp = -gR * w - k * b.r1.cross(wp) - k * b.r1.cross(horizontal_acceleration(b));
    dxdt.template head<3>() = wp - b.r1 * b.v1.dot(w);
    dxdt.template tail<3>() = wpp - b.r1 * b.v1.dot(wp);
  }

  /// (w, w') from a state (ρ, u) of (6.4): w = u - v1, w' = -(g/R) ρ.
  State from_linear(S t, const Eigen::Matrix<S, 6, 1>& rho_u) const {
    const BaseSample<S> b = base_.sample(t);
    State out;
    out.template head<3>() = rho_u.template tail<3>() - b.v1;
    out.template tail<3>() = -S(earth_.gravity / earth_.radius) * rho_u.template head<3>();
    return out;
  }

  const Base& base() const { return base_; }

 private:
  EarthParameters earth_;
  Base base_;
  double delta_;
};

}  // namespace gyro
