#pragma once
/// @file
/// The potential trajectory of seed 000 (Smolitsky 1967, section 1) with its schedule of motion, and the
/// first-order guiding-centre (slow) motion it approximates. The derivation is in docs/cardan.md
/// ("The potential trajectory and its schedule").
///
/// In fast time τ = ωt the equations (1.5)–(1.6) solved for the first derivatives read
///   (cos β + μp) α′ = Φ_β + μΨ_β + μ(P β″ − ½ f′ α′²)
///   (cos β + μp) β′ = −Φ_α − μΨ_α − μ(f α″ + f′ α′ β′)          (μ = ω/Ω, signed: η = sign Ω)
/// Evaluating the inertial brackets J = (P β″ − ½ f′ α′², f α″ + f′ α′ β′) on the kinematic flow (1.9) gives
/// the slow motion to first order in μ (GuidingCentreTrajectory). The potential trajectory keeps only the
/// numerators F_β/Ω = Φ_β + μΨ_β and −F_α/Ω, so it moves on F = F0 exactly, and puts every other first-order
/// effect into a scalar denominator D(α, β) ≈ cos β: the schedule.
///
/// Schedules (PotentialSchedule): the paper's D = cos β + ½μp (r = p; the choice that turns the equations
/// into (1.9) for a = 0 and P = Q = R, S = 0), the "simplified equations" D = cos β + μp, D = cos β, and
/// D matched to the guiding-centre motion's phase rate. `PotentialSign::opposite` reads the printed ∓ the
/// other way (numerators Φ − μΨ, D = cos β − ½μp, ...): that line is ΩΦ − ωΨ = const, not F = F0.

#include <Eigen/Core>
#include <cmath>

#include "gyro/errors.hpp"
#include "gyro/models/cardan_gyro.hpp"

namespace gyro {

/// The denominator D(α, β) of the potential trajectory's schedule.
enum class PotentialSchedule {
  half_p,         ///< cos β + ½μp: the paper's choice (reduces to (1.9) for a = 0, P = Q = R, S = 0)
  full_p,         ///< cos β + μp: the "simplified" (precession) equations
  cos_beta,       ///< cos β: (1.9)'s denominator
  phase_matched,  ///< D making the phase rate along the kinematic levels that of the guiding-centre motion
};

/// The sign with which μ enters the numerators and the denominator: `derived` = +μ with μ = ω/Ω signed
/// (the numerators are F_β/Ω, −F_α/Ω); `opposite` = −μ (the other reading of the printed ∓).
enum class PotentialSign { derived = +1, opposite = -1 };

/// The schedule's name (for messages and tables).
inline const char* schedule_name(PotentialSchedule s) {
  switch (s) {
    case PotentialSchedule::half_p: return "half-p";
    case PotentialSchedule::full_p: return "full-p";
    case PotentialSchedule::cos_beta: return "cos-beta";
    case PotentialSchedule::phase_matched: return "phase-matched";
  }
  return "?";
}

/// The rates (1.9) of the kinematic flow in fast time, (α′, β′) = (Φ_β, −Φ_α)/cos β [1].
template <class S>
Eigen::Matrix<S, 2, 1> kinematic_rates(const CardanGyro<S>& g, S al, S be) {
  const S cb = std::cos(be);
  return {g.Phi_beta(al, be) / cb, -g.Phi_alpha(al, be) / cb};
}

/// The second derivatives (α″, β″) along the kinematic flow (1.9) in fast time: ∇v·v with v = kinematic_rates.
template <class S>
Eigen::Matrix<S, 2, 1> kinematic_accelerations(const CardanGyro<S>& g, S al, S be) {
  const S cb = std::cos(be), sb = std::sin(be);
  const S Pa = g.Phi_alpha(al, be), Pb = g.Phi_beta(al, be);
  const S Paa = g.Phi_alpha_alpha(al, be), Pab = g.Phi_alpha_beta(al, be), Pbb = g.Phi_beta_beta(al, be);
  const S a1 = Pb / cb, b1 = -Pa / cb;
  // ∂(Φ_β/cos β) = (Φ_αβ/cos β, (Φ_ββ cos β + Φ_β sin β)/cos²β); ∂(−Φ_α/cos β) likewise
  const S a2 = Pab / cb * a1 + (Pbb * cb + Pb * sb) / (cb * cb) * b1;
  const S b2 = -Paa / cb * a1 - (Pab * cb + Pa * sb) / (cb * cb) * b1;
  return {a2, b2};
}

/// The inertial brackets of (1.5)–(1.6) on the kinematic flow: (P β″ − ½ f′ α′², f α″ + f′ α′ β′) [1].
template <class S>
Eigen::Matrix<S, 2, 1> kinematic_inertial_terms(const CardanGyro<S>& g, S al, S be) {
  const auto v = kinematic_rates(g, al, be);
  const auto acc = kinematic_accelerations(g, al, be);
  const S f = g.f(be), df = g.df(be);
  return {g.P() * acc[1] - S(0.5) * df * v[0] * v[0], f * acc[0] + df * v[0] * v[1]};
}

/// ∇ψ of the phase ψ = atan2(Ũ, Ṽ) along the kinematic levels (section 2's closed form):
///   Ũ = (Φ⁰² sin β − κΦ)/cos φ,  Ṽ = −Φ⁰ sin α cos β,  Ũ² + Ṽ² = Φ⁰² − Φ²,
/// which turns uniformly on every level: ∇ψ·(kinematic rates) = ±Φ⁰. Needs cos φ ≠ 0 and |Φ| < Φ⁰.
template <class S>
Eigen::Matrix<S, 2, 1> kinematic_phase_gradient(const CardanGyro<S>& g, S al, S be) {
  const S N = g.Phi0_norm(), k = g.kappa(), c = g.cos_phi(), Phi = g.Phi(al, be);
  const S sa = std::sin(al), ca = std::cos(al), sb = std::sin(be), cb = std::cos(be);
  const S U = (N * N * sb - k * Phi) / c, V = -N * sa * cb;
  const Eigen::Matrix<S, 2, 1> dPhi(g.Phi_alpha(al, be), g.Phi_beta(al, be));
  const Eigen::Matrix<S, 2, 1> dU = (Eigen::Matrix<S, 2, 1>(S(0), N * N * cb) - k * dPhi) / c;
  const Eigen::Matrix<S, 2, 1> dV(-N * ca * cb, N * sa * sb);
  return (V * dU - U * dV) / (U * U + V * V);
}

/// The phase ψ itself (for tests and plots): atan2(Ũ, Ṽ) as in kinematic_phase_gradient.
template <class S>
S kinematic_phase(const CardanGyro<S>& g, S al, S be) {
  const S N = g.Phi0_norm();
  return std::atan2((N * N * std::sin(be) - g.kappa() * g.Phi(al, be)) / g.cos_phi(), -N * std::sin(al) * std::cos(be));
}

/// The potential trajectory (section 1) as a model of the common interface, in seconds:
///   α̇ = ω (Φ_β + σμΨ_β)/D,  β̇ = −ω (Φ_α + σμΨ_α)/D,   σ = +1 (derived) or −1 (opposite).
/// With σ = +1 the numerators are F_β/Ω and −F_α/Ω, so F is constant along it for every D: the line F = F0.
/// State (α, β).
template <class S = double>
class PotentialTrajectory {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<S, 2, 1>;

  /// @throws InvalidParameter (see CardanParameters::validate); for `phase_matched`, when cos φ = 0.
  explicit PotentialTrajectory(const CardanParameters& p, PotentialSchedule schedule = PotentialSchedule::half_p,
                               PotentialSign sign = PotentialSign::derived)
      : g_(p), schedule_(schedule), smu_(S(static_cast<int>(sign)) * g_.mu()) {
    if (schedule == PotentialSchedule::phase_matched && !(std::abs(g_.cos_phi()) > 0))
      throw InvalidParameter("phi", "cos(phi) != 0 for the phase-matched schedule", detail::format_value(p.phi));
  }

  /// D(α, β), see PotentialSchedule. For `phase_matched`: D = (cos β + σμp)(∇ψ·w)/(∇ψ·w + σμ∇ψ·J) with
  /// w = (Φ_β + σμΨ_β, −Φ_α − σμΨ_α) and J = (J_α, −J_β) the inertial brackets, so that ∇ψ·(w/D) equals
  /// ∇ψ of the guiding-centre rates; to first order D = cos β + σμ(p − ∇ψ·J/(±Φ⁰)).
  S denominator(S al, S be) const {
    const S cb = std::cos(be);
    switch (schedule_) {
      case PotentialSchedule::half_p: return cb + S(0.5) * smu_ * g_.p(al, be);
      case PotentialSchedule::full_p: return cb + smu_ * g_.p(al, be);
      case PotentialSchedule::cos_beta: return cb;
      case PotentialSchedule::phase_matched: {
        const auto gp = kinematic_phase_gradient(g_, al, be);
        const auto J = kinematic_inertial_terms(g_, al, be);
        const Eigen::Matrix<S, 2, 1> w = numerators(al, be), Jv(J[0], -J[1]);
        const S gw = gp.dot(w);
        return (cb + smu_ * g_.p(al, be)) * gw / (gw + smu_ * gp.dot(Jv));
      }
    }
    return cb;
  }
  /// (Φ_β + σμΨ_β, −Φ_α − σμΨ_α): for σ = +1, (F_β, −F_α)/Ω.
  Eigen::Matrix<S, 2, 1> numerators(S al, S be) const {
    return {g_.Phi_beta(al, be) + smu_ * g_.Psi_beta(al, be), -(g_.Phi_alpha(al, be) + smu_ * g_.Psi_alpha(al, be))};
  }
  void rhs(S, const State& x, State& dx) const {
    const S D = denominator(x[0], x[1]);
    dx = g_.omega() / D * numerators(x[0], x[1]);
  }
  /// Φ + σμΨ, constant along the trajectory (F/Ω for σ = +1).
  S first_integral(S, const State& x) const { return g_.Phi(x[0], x[1]) + smu_ * g_.Psi(x[0], x[1]); }

  PotentialSchedule schedule() const { return schedule_; }
  const CardanGyro<S>& gyro() const { return g_; }

 private:
  CardanGyro<S> g_;
  PotentialSchedule schedule_;
  S smu_;  // σμ
};

/// The guiding-centre (slow) motion of (1.1)–(1.2) to first order in μ, in seconds:
///   α̇ = ω [Φ_β + μ(Ψ_β + J_α)]/(cos β + μp),  β̇ = −ω [Φ_α + μ(Ψ_α + J_β)]/(cos β + μp),
/// J = kinematic_inertial_terms. Its rates differ from the slow manifold's by O(μ²); it keeps
/// Φ + μ(Ψ + ½[f α′² + P β′²]) (the energy (1.4) with the kinematic rates) to O(μ²). State (α, β).
template <class S = double>
class GuidingCentreTrajectory {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<S, 2, 1>;
  explicit GuidingCentreTrajectory(const CardanParameters& p) : g_(p) {}
  void rhs(S, const State& x, State& dx) const {
    const S al = x[0], be = x[1], mu = g_.mu();
    const auto J = kinematic_inertial_terms(g_, al, be);
    const S w = g_.omega() / (std::cos(be) + mu * g_.p(al, be));
    dx[0] = w * (g_.Phi_beta(al, be) + mu * (g_.Psi_beta(al, be) + J[0]));
    dx[1] = -w * (g_.Phi_alpha(al, be) + mu * (g_.Psi_alpha(al, be) + J[1]));
  }
  /// Φ + μ(Ψ + ½[f α′² + P β′²]) with the kinematic rates: constant to O(μ²) along the trajectory.
  S energy_level(const State& x) const {
    const auto v = kinematic_rates(g_, x[0], x[1]);
    return g_.Phi(x[0], x[1]) +
           g_.mu() * (g_.Psi(x[0], x[1]) + S(0.5) * (g_.f(x[1]) * v[0] * v[0] + g_.P() * v[1] * v[1]));
  }
  const CardanGyro<S>& gyro() const { return g_; }

 private:
  CardanGyro<S> g_;
};

}  // namespace gyro
