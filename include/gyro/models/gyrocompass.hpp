#pragma once
/// @file
/// The double-rotor gyrocompass on a ship in a steady circulation (Vasilenko & Yanishevsky, 1968, seed 001).
///
/// Equations (2.1)/(2.4)–(2.5), x = (Vα, β, γ, 2B sin ε0 g δ/(Pl)) (1.3):
///
///   x′ = A(t) x,   A(t) = A0 + μ ω sin(ωt) K,
///   A0 = [[0, g, 0, 0], [−ν²/g, 0, 0, 0], [0, 0, 0, −p²/g], [0, 0, g, 0]],
///   K  = [[0, 0, 0, −1], [0, 0, −1, 0], [0, 1, 0, 0], [1, 0, 0, 0]],
///
/// with g = ν²R [m/s²], ν the Schuler frequency [rad/s], p = √(Pls)/(2B sin ε0) the compass frequency [rad/s]
/// (1.4), μ = v/(RU cos φ) [-] and ω = 2π/T_c [rad/s] (1.7). (The OCR prints ν as "v" and p as "ρ".)
/// A(t) has period T = 2π/ω and the half-period symmetry S A(t + T/2) S = A(t), S = diag(1, 1, −1, −1)
/// (S commutes with A0 and anticommutes with K). Every A(t) is Hamiltonian for the symplectic form
/// J = [[0, 1, 0, 0], [−1, 0, 0, 0], [0, 0, 0, −1], [0, 0, 1, 0]] (dx1∧dx2 − dx3∧dx4): Aᵀ J + J A = 0.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "gyro/errors.hpp"
#include "gyro/ode/model.hpp"

namespace gyro {

/// The parameters of (2.1), all in SI units.
template <class Scalar = double>
struct GyrocompassParams {
  Scalar g = Scalar(9.81);           ///< gravity [m/s²], g = ν²R
  Scalar nu = Scalar(1.2409e-3);     ///< Schuler frequency ν = √(g/R) [rad/s]
  Scalar p = Scalar(0.02);           ///< compass frequency p = √(Pls)/(2B sin ε0) [rad/s]
  Scalar mu = Scalar(0);             ///< circulation parameter μ = v/(RU cos φ) [-]
  Scalar omega = Scalar(0.0261799);  ///< circulation frequency ω = 2π/T_c [rad/s]
};

/// The physical description of the same problem: ship, manoeuvre, latitude and the compass frequency.
struct GyrocompassPhysical {
  double speed_kn = 30;              ///< ship speed v [knots]
  double circulation_min = 4;        ///< circulation period T_c [min]
  double latitude_deg = 70;          ///< latitude φ [deg], |φ| < 90
  double p = 0.02;                   ///< compass frequency [rad/s] (see compass_frequency)
  double earth_radius = 6.371e6;     ///< R [m]
  double earth_rate = 7.2921150e-5;  ///< U [rad/s]
  double gravity = 9.81;             ///< g [m/s²]
};

/// p = √(P l s)/(2 B sin ε0) (1.4): P [N], l [m], s [N·m], B [N·m·s], ε0 [rad] (sin ε0 ≈ sin φ).
/// @throws InvalidParameter for non-positive P, l, s, B or sin ε0 ≤ 0.
inline double compass_frequency(double P, double l, double s, double B, double eps0) {
  detail::require_positive("P", P);
  detail::require_positive("l", l);
  detail::require_positive("s", s);
  detail::require_positive("B", B);
  detail::require_finite("eps0", eps0);
  if (!(std::sin(eps0) > 0)) throw InvalidParameter("eps0", "sin(eps0) > 0", detail::format_value(eps0));
  return std::sqrt(P * l * s) / (2 * B * std::sin(eps0));
}

/// The model (2.1): a LinearPeriodicModel with a half-period symmetry and a symplectic form.
template <class S = double>
class Gyrocompass {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 4;
  using State = Eigen::Matrix<S, 4, 1>;
  using Matrix = Eigen::Matrix<S, 4, 4>;
  using Params = GyrocompassParams<S>;

  /// @throws InvalidParameter when g, ν, p or ω is not finite and positive, or μ is not finite.
  explicit Gyrocompass(const Params& prm) : prm_(prm) {
    if constexpr (!kIsRecordingScalar<S>) {  // a recording (the Taylor driver's) is cast from a checked model
      detail::require_positive("g", prm.g);
      detail::require_positive("nu", prm.nu);
      detail::require_positive("p", prm.p);
      detail::require_positive("omega", prm.omega);
      detail::require_finite("mu", prm.mu);
    }
    A0_ << 0, prm.g, 0, 0, -prm.nu * prm.nu / prm.g, 0, 0, 0, 0, 0, 0, -prm.p * prm.p / prm.g, 0, 0, prm.g, 0;
    K_ << 0, 0, 0, -1, 0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0;
  }

  /// From the ship's speed, the circulation period and the latitude: μ = v/(RU cos φ), ω = 2π/T_c,
  /// ν = √(g/R) (1.7). @throws InvalidParameter for negative speed, non-positive period, R, U, g, p or |φ| ≥ 90°.
  static Gyrocompass from_physical(const GyrocompassPhysical& ph) { return Gyrocompass(params_of(ph)); }

  /// The (2.1) parameters of a physical description (same validation as from_physical).
  static Params params_of(const GyrocompassPhysical& ph) {
    detail::require_non_negative("speed_kn", ph.speed_kn);
    detail::require_positive("circulation_min", ph.circulation_min);
    detail::require_finite("latitude_deg", ph.latitude_deg);
    if (!(std::abs(ph.latitude_deg) < 90))
      throw InvalidParameter("latitude_deg", "|latitude_deg| < 90", detail::format_value(ph.latitude_deg));
    detail::require_positive("p", ph.p);
    detail::require_positive("earth_radius", ph.earth_radius);
    detail::require_positive("earth_rate", ph.earth_rate);
    detail::require_positive("gravity", ph.gravity);
    const long double v = static_cast<long double>(ph.speed_kn) * 1852.0L / 3600.0L;
    const long double phi = static_cast<long double>(ph.latitude_deg) * std::numbers::pi_v<long double> / 180;
    Params prm;
    prm.g = S(ph.gravity);
    prm.nu = S(std::sqrt(static_cast<long double>(ph.gravity) / ph.earth_radius));
    prm.p = S(ph.p);
    prm.mu = S(v / (static_cast<long double>(ph.earth_radius) * ph.earth_rate * std::cos(phi)));
    prm.omega = S(2 * std::numbers::pi_v<long double> / (60.0L * ph.circulation_min));
    return prm;
  }

  const Params& params() const { return prm_; }
  /// The constant part A0 (2.5).
  const Matrix& A0() const { return A0_; }
  /// The coupling pattern K: A1(t) = ω sin(ωt) K (2.5).
  const Matrix& K() const { return K_; }
  /// A(t) = A0 + μ ω sin(ωt) K.
  Matrix A(S t) const {
    using std::sin;  // unqualified: a recording scalar's own by ADL
    return A0_ + (prm_.mu * prm_.omega * sin(prm_.omega * t)) * K_;
  }
  /// T = 2π/ω.
  S period() const { return 2 * std::numbers::pi_v<S> / prm_.omega; }
  /// S = diag(1, 1, −1, −1): S A(t + T/2) S = A(t).
  Matrix half_period_symmetry() const { return Eigen::Matrix<S, 4, 1>(1, 1, -1, -1).asDiagonal(); }
  /// J with Aᵀ J + J A = 0 for every t (dx1∧dx2 − dx3∧dx4).
  Matrix symplectic_form() const {
    Matrix J;
    J << 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0;
    return J;
  }

  void rhs(S t, const State& x, State& dx) const {
    using std::sin;  // unqualified: a recording scalar's own by ADL (the Taylor driver's monodromy)
    const S f = prm_.mu * prm_.omega * sin(prm_.omega * t);
    dx[0] = prm_.g * x[1] - f * x[3];
    dx[1] = -(prm_.nu * prm_.nu / prm_.g) * x[0] - f * x[2];
    dx[2] = -(prm_.p * prm_.p / prm_.g) * x[3] + f * x[1];
    dx[3] = prm_.g * x[2] + f * x[0];
  }

  /// The same model in another scalar type.
  template <class NewScalar>
  Gyrocompass<NewScalar> cast() const {
    return Gyrocompass<NewScalar>(
        {NewScalar(prm_.g), NewScalar(prm_.nu), NewScalar(prm_.p), NewScalar(prm_.mu), NewScalar(prm_.omega)});
  }

 private:
  Params prm_;
  Matrix A0_, K_;
};

}  // namespace gyro
