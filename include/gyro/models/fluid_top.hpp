#pragma once
/// @file
/// The heavy symmetric top with a fluid-filled cavity, linearised about the sleeping (vertical, spinning) motion:
/// the fragment that opens seed 002 (after Sobolev 1960 and Ishlinsky & Temchenko 1960).
///
/// With P = p + iq, Ω = ω1 + iω2, Γ = γ1 + iγ2 the variational equations are
///   A P′ = iω (C + C2 − A − A2 μ) P − iω A2 (1 − μ) Ω − iR Γ,
///   Ω′ = iωμ (P − Ω),   Γ′ = iP − iωΓ,
/// i.e. z′ = iB z with z = (P, Ω, Γ). Solutions e^{iλt}: λ are the eigenvalues of B, and with λ1 = λ/ω
///   A λ1³ + [A(2 + μ) + A2μ − C − C2] λ1² + [R/ω² + A(1 + 2μ) + 2A2μ − (C + C2)(1 + μ)] λ1
///     + μ [R/ω² + A + A2 − C − C2] = 0,
/// which is A det(λ1 E − B/ω) exactly. Stable ⇔ all three roots real (cubic discriminant ≥ 0).
/// At μ = 0 one root is 0 and the rest reduce to the sleeping-top condition (C + C2)² ω² ≥ 4AR.
///
/// The fragment defines none of its symbols. Adopted meanings (consistent with the equations and with the μ = 0
/// limit): A, C the equatorial and polar moments of inertia of the shell about the fixed point [kg·m²]; A2, C2
/// those of the fluid as if frozen [kg·m²]; μ ≥ 0 a dimensionless cavity-shape parameter (the fluid's vortex
/// relaxes to the shell's rotation at rate ωμ); R the gravity-moment parameter (m g l for a top whose centre of
/// mass is a distance l above the fixed point) [N·m]; ω the spin rate [rad/s]; p, q the equatorial angular
/// velocity of the shell, ω1, ω2 the fluid's mean vorticity, γ1, γ2 the equatorial direction cosines of the
/// vertical. The real state is (Re P, Re Ω, Re Γ, Im P, Im Ω, Im Γ).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>

#include "gyro/errors.hpp"
#include "gyro/ode/model.hpp"

namespace gyro {

struct FluidTopParams {
  double A = 1.0;      ///< equatorial moment of inertia of the shell [kg·m²] (> 0)
  double C = 1.5;      ///< polar moment of inertia of the shell [kg·m²] (> 0)
  double A2 = 0.2;     ///< equatorial moment of the fluid [kg·m²] (>= 0)
  double C2 = 0.3;     ///< polar moment of the fluid [kg·m²] (>= 0)
  double mu = 0.1;     ///< cavity parameter [-] (>= 0)
  double R = 1.0;      ///< gravity-moment parameter [N·m] (finite)
  double omega = 3.0;  ///< spin rate [rad/s] (> 0)
};

class FluidTop {
 public:
  using Scalar = double;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<double, 6, 1>;

  /// @throws InvalidParameter for A, C, ω not > 0, A2, C2, μ not >= 0, a non-finite R, or parameters whose
  /// cubic overflows (a coefficient or the discriminant not finite: no verdict can be given).
  explicit FluidTop(const FluidTopParams& q) : q_(q) {
    detail::require_positive("A", q.A);
    detail::require_positive("C", q.C);
    detail::require_non_negative("A2", q.A2);
    detail::require_non_negative("C2", q.C2);
    detail::require_non_negative("mu", q.mu);
    detail::require_finite("R", q.R);
    detail::require_positive("omega", q.omega);
    const double Cs = q.C + q.C2;
    B_ << q.omega * (Cs - q.A - q.A2 * q.mu) / q.A, -q.omega * q.A2 * (1 - q.mu) / q.A, -q.R / q.A,  //
        q.omega * q.mu, -q.omega * q.mu, 0,                                                          //
        1, 0, -q.omega;
    // overflow (a tiny omega makes R/omega^2 huge; huge moments overflow the discriminant's fourth powers) would
    // leave a NaN discriminant, and with it any verdict
    const Eigen::Vector4d k = cubic();
    const double d = discriminant();
    if (!k.allFinite() || !std::isfinite(d))
      throw InvalidParameter("A, C, A2, C2, mu, R, omega", "values whose cubic has a finite discriminant",
                             "a discriminant of " + detail::format_value(d) + " with R/omega^2 = " +
                                 detail::format_value(q.R / (q.omega * q.omega)));
  }

  const FluidTopParams& params() const { return q_; }
  /// z′ = iB z (the variational equations).
  const Eigen::Matrix3d& B() const { return B_; }

  /// The printed cubic's coefficients (c3, c2, c1, c0) in λ1 = λ/ω.
  Eigen::Vector4d cubic() const {
    const double A = q_.A, A2 = q_.A2, mu = q_.mu, Cs = q_.C + q_.C2, r = q_.R / (q_.omega * q_.omega);
    return {A, A * (2 + mu) + A2 * mu - Cs, r + A * (1 + 2 * mu) + 2 * A2 * mu - Cs * (1 + mu), mu * (r + A + A2 - Cs)};
  }

  /// The cubic's discriminant 18abcd − 4b³d + b²c² − 4ac³ − 27a²d² (≥ 0 ⇔ three real roots).
  double discriminant() const {
    const Eigen::Vector4d k = cubic();
    const double a = k[0], b = k[1], c = k[2], d = k[3];
    return 18 * a * b * c * d - 4 * b * b * b * d + b * b * c * c - 4 * a * c * c * c - 27 * a * a * d * d;
  }

  /// The roots λ1 of the cubic (eigenvalues of its companion matrix).
  Eigen::Vector3cd cubic_roots() const {
    const Eigen::Vector4d k = cubic();
    Eigen::Matrix3d comp = Eigen::Matrix3d::Zero();
    comp(1, 0) = comp(2, 1) = 1;
    // companion of λ³ + (c2/c3)λ² + (c1/c3)λ + c0/c3: last column (−c0, −c1, −c2)/c3
    comp(0, 2) = -k[3] / k[0];
    comp(1, 2) = -k[2] / k[0];
    comp(2, 2) = -k[1] / k[0];
    return sort(Eigen::EigenSolver<Eigen::Matrix3d>(comp, false).eigenvalues());
  }

  /// λ/ω from the eigenvalues of B (the independent route).
  Eigen::Vector3cd eigen_roots() const {
    return sort(Eigen::EigenSolver<Eigen::Matrix3d>(B_ / q_.omega, false).eigenvalues());
  }

  /// Stable ⇔ all roots real ⇔ discriminant ≥ 0.
  bool stable() const { return discriminant() >= 0; }

  /// The sleeping-top margin (C + C2)² ω² − 4AR (the μ = 0 condition: stable iff ≥ 0).
  double sleeping_top_margin() const {
    const double Cs = q_.C + q_.C2;
    return Cs * Cs * q_.omega * q_.omega - 4 * q_.A * q_.R;
  }

  /// The real form of z′ = iBz: x′ = −B y, y′ = B x for z = x + iy.
  void rhs(double, const State& s, State& ds) const {
    ds.head<3>() = -B_ * s.tail<3>();
    ds.tail<3>() = B_ * s.head<3>();
  }

 private:
  static Eigen::Vector3cd sort(Eigen::Vector3cd v) {
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
      return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return v;
  }
  FluidTopParams q_;
  Eigen::Matrix3d B_;
};

}  // namespace gyro
