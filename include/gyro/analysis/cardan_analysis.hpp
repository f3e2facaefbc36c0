#pragma once
/// @file
/// The analyses of seed 000 (Smolitsky 1967) over a CardanGyro: the kinematic trajectory's closed
/// forms (section 2), the first-order nutation solution (3.1) (section 3), the potential well, the
/// error estimates of section 1, the function K of the energy trajectory (section 4) and the
/// velocities (4.1) at a marked point. Corrections to the printed formulas are in docs/cardan.md.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/cardan_gyro.hpp"

namespace gyro {

/// Second derivatives of F = ΩΦ + ωΨ (needed by K and by d²F/dt²).
template <class S>
struct FHessian {
  S aa, ab, bb;
};
template <class S>
FHessian<S> F_hessian(const CardanGyro<S>& g, S al, S be) {
  const S cphi = g.cos_phi(), sphi = g.sin_phi();
  const S c = g.cos_gamma(al, be);
  const S ca = -cphi * std::sin(al) * std::cos(be), cb = sphi * std::cos(be) - cphi * std::cos(al) * std::sin(be);
  const S caa = -cphi * std::cos(al) * std::cos(be), cab = cphi * std::sin(al) * std::sin(be), cbb = -c;
  const S R = g.R(), Sc = g.S_coef(), W = g.omega(), O = g.Omega();
  const S Psi_aa = R * (ca * ca + c * caa) + Sc * cphi * cphi * std::cos(2 * al);
  const S Psi_ab = R * (ca * cb + c * cab), Psi_bb = R * (cb * cb + c * cbb);
  return {O * g.Phi_alpha_alpha(al, be) + W * Psi_aa, O * g.Phi_alpha_beta(al, be) + W * Psi_ab,
          O * g.Phi_beta_beta(al, be) + W * Psi_bb};
}

/// d²F/dt² along the real trajectory at state x, from the equations of motion.
template <class S>
S d2F_dt2(const CardanGyro<S>& g, const typename CardanGyro<S>::State& x) {
  typename CardanGyro<S>::State dx;
  g.rhs(S(0), x, dx);
  const auto h = F_hessian(g, x[0], x[1]);
  return h.aa * x[2] * x[2] + 2 * h.ab * x[2] * x[3] + h.bb * x[3] * x[3] + g.F_alpha(x[0], x[1]) * dx[2] +
         g.F_beta(x[0], x[1]) * dx[3];
}

// ---------------------------------------------------------------- section 2: kinematic trajectory

enum class StationaryType { minimum, maximum, saddle };
template <class S>
struct StationaryPoint {
  S alpha, beta, Phi;
  StationaryType type;
};

/// The stationary points of Φ in |β| ≤ π/2, −π/2 < α ≤ π (section 2; needs cos φ > 0).
template <class S>
std::vector<StationaryPoint<S>> stationary_points(const CardanGyro<S>& g) {
  const S k = g.kappa(), c = g.cos_phi(), h = std::numbers::pi_v<S> / 2;
  if (!(c > 0))
    throw InvalidParameter("phi", "cos(phi) > 0 for the stationary points of section 2", detail::format_value(c));
  const S b = std::atan(k / c);
  return {{S(0), -b, -g.Phi0_norm(), StationaryType::minimum},
          {std::numbers::pi_v<S>, b, g.Phi0_norm(), StationaryType::maximum},
          {h, h, k, StationaryType::saddle},
          {h, -h, -k, StationaryType::saddle}};
}

/// The level line Φ = Φ0 is open if |Φ0| < |κ|, closed if |κ| ≤ |Φ0| < Φ⁰ (section 2).
template <class S>
bool level_line_is_open(const CardanGyro<S>& g, S Phi0) {
  return std::abs(Phi0) < std::abs(g.kappa());
}

/// Time [s] along the kinematic trajectory Φ = Φ0 between the points with sin β1 and sin β2 on an arc
/// where sin α keeps the sign `sign_sin_alpha` (section 2, with the corrected numerator Φ⁰² sin β − κΦ0):
///   ω(t2 − t1) = −sign(sin α)/Φ⁰ · [arcsin(u(β2)) − arcsin(u(β1))],  u = (Φ⁰² sin β − κΦ0)/(cos φ √(Φ⁰² − Φ0²)).
template <class S>
S kinematic_segment_time(const CardanGyro<S>& g, S Phi0, S beta1, S beta2, int sign_sin_alpha) {
  const S N = g.Phi0_norm(), k = g.kappa();
  const S den = g.cos_phi() * std::sqrt(N * N - Phi0 * Phi0);
  const auto u = [&](S be) { return std::clamp((N * N * std::sin(be) - k * Phi0) / den, S(-1), S(1)); };
  return -S(sign_sin_alpha) / N * (std::asin(u(beta2)) - std::asin(u(beta1))) / g.omega();
}

// ---------------------------------------------------------------- section 3: first-order solution

/// The first-order solution (3.1): α ≈ α0 + ωα1(t), β ≈ β0 + ωβ1(t) with
///   α1 = χ1* t + [M1 sin At − M2 (1 − cos At)]/(A√f0),  β1 = χ2* t + [M2 sin At + M1 (1 − cos At)]/(A√P),
///   M1 = √f0 (χ1 − χ1*), M2 = √P (χ2 − χ2*), A = Ω cos β0/√(P f0)  (Ω cos β0: constant coefficients).
template <class S>
struct FirstOrderNutation {
  S alpha0, beta0, omega, A, M1, M2, chi1_star, chi2_star, sqrt_f0, sqrt_P;

  FirstOrderNutation(const CardanGyro<S>& g, const CardanInitial& ic)
      : alpha0(S(ic.alpha0)), beta0(S(ic.beta0)), omega(g.omega()), A(g.nutation_frequency(S(ic.beta0))) {
    ic.validate();
    const auto star = CardanInitial::compensating(g, ic.alpha0, ic.beta0);
    chi1_star = S(star.chi1), chi2_star = S(star.chi2);
    sqrt_f0 = std::sqrt(g.f(beta0)), sqrt_P = std::sqrt(g.P());
    M1 = sqrt_f0 * (S(ic.chi1) - chi1_star);
    M2 = sqrt_P * (S(ic.chi2) - chi2_star);
  }
  S alpha(S t) const {
    return alpha0 + omega * (chi1_star * t + (M1 * std::sin(A * t) - M2 * (1 - std::cos(A * t))) / (A * sqrt_f0));
  }
  S beta(S t) const {
    return beta0 + omega * (chi2_star * t + (M2 * std::sin(A * t) + M1 * (1 - std::cos(A * t))) / (A * sqrt_P));
  }
  /// Semi-axis of the nutation ellipse along α: ω√(M1² + M2²)/(|A|√f0) (the printed "f0" lacks the root).
  S semi_axis_alpha() const { return omega * std::hypot(M1, M2) / (std::abs(A) * sqrt_f0); }
  /// Semi-axis along β: ω√(M1² + M2²)/(|A|√P).
  S semi_axis_beta() const { return omega * std::hypot(M1, M2) / (std::abs(A) * sqrt_P); }
};

// ---------------------------------------------------------------- section 1: well and estimates

/// The potential well G_ω from (1.4): F0 − F + ½ω[f0χ1² + Pχ2²] ≥ 0. Returns that left side [rad/s].
template <class S>
S potential_well_margin(const CardanGyro<S>& g, const CardanInitial& ic, S al, S be) {
  const S a0 = S(ic.alpha0), b0 = S(ic.beta0);
  return g.F(a0, b0) - g.F(al, be) +
         S(0.5) * g.omega() * (g.f(b0) * S(ic.chi1) * S(ic.chi1) + g.P() * S(ic.chi2) * S(ic.chi2));
}

/// The first-order estimate of cos γ0 − cos γ from (1.8) with the kinematic rates, valid for any a:
///   μ{Ψ0 − Ψ + ½[f0χ1² + Pχ2²] − ½[f (Φ_β/cos β)² + P (Φ_α/cos β)²]} at the kinematic point (α, β).
template <class S>
S cos_gamma_error_estimate(const CardanGyro<S>& g, const CardanInitial& ic, S al, S be) {
  const S a0 = S(ic.alpha0), b0 = S(ic.beta0), cb = std::cos(be);
  const S ad = g.Phi_beta(al, be) / cb, bd = -g.Phi_alpha(al, be) / cb;
  return g.mu() * (g.Psi(a0, b0) - g.Psi(al, be) +
                   S(0.5) * (g.f(b0) * S(ic.chi1) * S(ic.chi1) + g.P() * S(ic.chi2) * S(ic.chi2)) -
                   S(0.5) * (g.f(be) * ad * ad + g.P() * bd * bd));
}

/// The paper's closed form (1.10) of cos γ0 − cos γ for a = 0 and the compensating push.
template <class S>
S cos_gamma_error_1_10(const CardanGyro<S>& g, S a0, S b0, S al, S be) {
  const S sp = g.sin_phi(), cp = g.cos_phi(), Q = g.Q(), R = g.R(), P = g.P();
  const auto W = [&](S a, S b) { return sp * std::cos(b) - cp * std::cos(a) * std::sin(b); };
  const auto sq = [](S v) { return v * v; };
  return g.mu() / 2 *
         (g.S_coef() * cp * cp * (sq(std::sin(a0)) - sq(std::sin(al))) +
          ((Q - R) / sq(std::cos(b0)) - (P - R)) * sq(W(a0, b0)) -
          ((Q - R) / sq(std::cos(be)) - (P - R)) * sq(W(al, be)));
}

/// The lower bounds of section 1 for the released, balanced gyro (a = 0, χ = 0):
/// case (a) S > 0, α0 = 0:   η(cos γ − cos γ0) ≥ ½|μ| S cos²φ sin²α;
/// case (b) S < 0, α0 = π/2: η(cos γ − cos γ0) ≥ ½|μ S| cos²φ cos²α.
template <class S>
S released_error_lower_bound(const CardanGyro<S>& g, S al, bool case_b) {
  const S cp2 = g.cos_phi() * g.cos_phi();
  return case_b ? S(0.5) * std::abs(g.mu() * g.S_coef()) * cp2 * std::cos(al) * std::cos(al)
                : S(0.5) * std::abs(g.mu()) * g.S_coef() * cp2 * std::sin(al) * std::sin(al);
}

// ---------------------------------------------------------------- section 4: K and (4.1)

/// B of section 4: √{(2ω[F0 − F] + ω²(f0χ1² + Pχ2²))/H}, H = f F_β² + P F_α²; 0 outside the well.
template <class S>
S marked_point_speed_factor(const CardanGyro<S>& g, const CardanInitial& ic, S al, S be) {
  const S Fa = g.F_alpha(al, be), Fb = g.F_beta(al, be);
  const S H = g.f(be) * Fb * Fb + g.P() * Fa * Fa;
  const S num = 2 * g.omega() * potential_well_margin(g, ic, al, be);
  return num > 0 ? std::sqrt(num / H) : S(0);
}

/// The rates (4.1) at a first-kind marked point (α, β): α̇ = ηB F_β, β̇ = −ηB F_α.
template <class S>
Eigen::Matrix<S, 2, 1> marked_point_rates(const CardanGyro<S>& g, const CardanInitial& ic, S al, S be) {
  const S eta = g.Omega() > 0 ? S(1) : S(-1), B = marked_point_speed_factor(g, ic, al, be);
  return {eta * B * g.F_beta(al, be), -eta * B * g.F_alpha(al, be)};
}

/// K(α, β) = 2P f d²F/dt² at a first-kind marked point with the rates (4.1) (section 4, with the last
/// bracket corrected to [2P F_α² + f F_β²]). K = 0 is the energy trajectory; K > 0 at first-kind points.
template <class S>
S energy_function_K(const CardanGyro<S>& g, const CardanInitial& ic, S al, S be) {
  const S Fa = g.F_alpha(al, be), Fb = g.F_beta(al, be), f = g.f(be), P = g.P();
  const S H = f * Fb * Fb + P * Fa * Fa, B = marked_point_speed_factor(g, ic, al, be);
  const S eta = g.Omega() > 0 ? S(1) : S(-1);
  const auto h = F_hessian(g, al, be);
  const S G = g.Omega() * std::cos(be) + g.omega() * g.p(al, be);
  return -2 * g.omega() * H + 2 * eta * G * H * B +
         B * B *
             (2 * P * f * (h.aa * Fb * Fb - 2 * h.ab * Fa * Fb + h.bb * Fa * Fa) +
              g.df(be) * Fb * (2 * P * Fa * Fa + f * Fb * Fb));
}

}  // namespace gyro
