#pragma once
/// @file
/// The small-parameter series of seed 001 for the gyrocompass (2.1): X(t, μ) = X0 + μX1 + μ²X2 + … (2.6),
/// X0′ = A0 X0, Xk′ = A0 Xk + A1 Xk−1 (2.8), X0(0) = E, Xk(0) = 0 (2.7); A1(t) = ω sin(ωt) K.
///
///  - X0 (2.9) and X1 (2.10)–(2.11) in closed form, as printed but with two OCR repairs: the entry printed x34 in
///    (2.10) is x24, and the garbled x31 line reads
///    x31 = ω/(2gp) {[ν(ω−ν) − p²]/[(ω−ν)² − p²] [(ω−ν) sin pt − p sin(ω−ν)t]
///                 − [ν(ω+ν) + p²]/[(ω+ν)² − p²] [(ω+ν) sin pt − p sin(ω+ν)t]}.
///  - Xk for any k by integrating the recursion (2.8) numerically (`series_terms<K>`).
///  - W1 = X1(T) and W2 = X2(T) in closed form in the eigenbasis of A0 (exponential divided differences), and
///    the invariants to O(μ²): the paper's (3.3)–(3.4), which are those of the truncated W0 + μW1 (no μ² term
///    in a; the μ² bracket of b equals tr(W1²)/4), and the correct ones
///      a2 = tr W2 / 2,   b2 = [tr W0 tr W2 − tr(W0 W2)]/2 − tr(W1²)/4.
///    All formulas assume no resonance: ω ≠ 2ν/k, 2p/k, (ν ± p)/k for the denominators that appear.

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <utility>

#include "gyro/analysis/floquet.hpp"
#include "gyro/models/gyrocompass.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro {

/// X0(t) = exp(A0 t) (2.9).
template <class S>
Eigen::Matrix<S, 4, 4> gyrocompass_x0(const GyrocompassParams<S>& q, S t) {
  using std::cos;
  using std::sin;
  const S g = q.g, nu = q.nu, p = q.p;
  Eigen::Matrix<S, 4, 4> X;
  X << cos(nu * t), g / nu * sin(nu * t), 0, 0,  //
      -nu / g * sin(nu * t), cos(nu * t), 0, 0,  //
      0, 0, cos(p * t), -p / g * sin(p * t),     //
      0, 0, g / p * sin(p * t), cos(p * t);
  return X;
}

/// X1(t) (2.10)–(2.11), with x24 in place of the printed x34 and the x31 line repaired (see the file comment).
template <class S>
Eigen::Matrix<S, 4, 4> gyrocompass_x1(const GyrocompassParams<S>& q, S t) {
  using std::cos;
  using std::sin;
  const S g = q.g, nu = q.nu, p = q.p, w = q.omega;
  const S wmn = w - nu, wpn = w + nu, wmp = w - p, wpp = w + p;
  const S Dnm = wmn * wmn - p * p, Dnp = wpn * wpn - p * p;      // (ω ∓ ν)² − p²
  const S Dpm = wmp * wmp - nu * nu, Dpp = wpp * wpp - nu * nu;  // (ω ∓ p)² − ν²
  // the building blocks of (2.11)
  const S sn_m = wmn * sin(p * t) - p * sin(wmn * t), sn_p = wpn * sin(p * t) - p * sin(wpn * t);
  const S cn_m = cos(p * t) - cos(wmn * t), cn_p = cos(p * t) - cos(wpn * t);
  const S sp_m = wmp * sin(nu * t) - nu * sin(wmp * t), sp_p = wpp * sin(nu * t) - nu * sin(wpp * t);
  const S cp_m = cos(nu * t) - cos(wmp * t), cp_p = cos(nu * t) - cos(wpp * t);

  const S x31 = w / (2 * g * p) * ((nu * wmn - p * p) / Dnm * sn_m - (nu * wpn + p * p) / Dnp * sn_p);
  const S x41 = w / 2 * ((w - 2 * nu) / Dnm * cn_m + (w + 2 * nu) / Dnp * cn_p);
  const S x32 = w / (2 * nu) * ((w * nu - nu * nu - p * p) / Dnm * cn_m + (w * nu + nu * nu + p * p) / Dnp * cn_p);
  const S x42 = w * g / (2 * p * nu) * ((2 * nu + w) / Dnp * sn_p + (2 * nu - w) / Dnm * sn_m);
  const S x13 = w * g / (2 * p * nu) * ((w - 2 * p) / Dpm * sp_m - (w + 2 * p) / Dpp * sp_p);
  const S x23 = w / (2 * p) * ((nu * nu - p * w + p * p) / Dpm * cp_m - (nu * nu + p * w + p * p) / Dpp * cp_p);
  const S x14 = w / 2 * ((w - 2 * p) / Dpm * (-cp_m) + (w + 2 * p) / Dpp * (-cp_p));
  const S x24 = w / (2 * g * nu) * ((nu * nu - w * p + p * p) / Dpm * sp_m + (nu * nu + w * p + p * p) / Dpp * sp_p);
  Eigen::Matrix<S, 4, 4> X;
  X << 0, 0, x13, x14,  //
      0, 0, x23, x24,   //
      x31, x32, 0, 0,   //
      x41, x42, 0, 0;
  return X;
}

namespace detail {

/// The recursion (2.8) for X0..XK as one ODE: state = the K + 1 vectorised 4×4 matrices.
template <class S, int K>
class GyrocompassSeriesOde {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 16 * (K + 1);
  using State = Eigen::Matrix<S, kStateSize, 1>;
  using Matrix = Eigen::Matrix<S, 4, 4>;
  explicit GyrocompassSeriesOde(Gyrocompass<S> m) : m_(std::move(m)) {}  // a copy: no dangling reference
  void rhs(S t, const State& x, State& dx) const {
    const S f = m_.params().omega * std::sin(m_.params().omega * t);
    for (int k = 0; k <= K; ++k) {
      Eigen::Map<const Matrix> Xk(x.data() + 16 * k);
      Eigen::Map<Matrix> dXk(dx.data() + 16 * k);
      dXk.noalias() = m_.A0() * Xk;
      if (k > 0) dXk.noalias() += f * (m_.K() * Eigen::Map<const Matrix>(x.data() + 16 * (k - 1)));
    }
  }

 private:
  Gyrocompass<S> m_;
};

/// φ(α, β; T) = ∫₀ᵀ e^{α(T−s)} e^{βs} ds = e^{αT} T (e^z − 1)/z, z = (β − α)T (Taylor near z = 0).
template <class S>
std::complex<S> exp_divided(std::complex<S> alpha, std::complex<S> beta, S T) {
  const std::complex<S> z = (beta - alpha) * T;
  std::complex<S> e1;
  if (std::abs(z) < S(1e-3))
    e1 = S(1) + z * (S(1) / 2 + z * (S(1) / 6 + z * (S(1) / 24 + z / S(120))));
  else
    e1 = (std::exp(z) - S(1)) / z;
  return std::exp(alpha * T) * T * e1;
}

/// A0 = V D V⁻¹ with D = diag(iν, −iν, ip, −ip).
template <class S>
struct GyrocompassEigenbasis {
  Eigen::Matrix<std::complex<S>, 4, 4> V, Vinv;
  Eigen::Matrix<std::complex<S>, 4, 1> d;
  explicit GyrocompassEigenbasis(const GyrocompassParams<S>& q) {
    using C = std::complex<S>;
    const C i(0, 1);
    V.setZero();
    V(0, 0) = q.g, V(1, 0) = i * q.nu;  // A0 (g, iν, 0, 0) = iν (g, iν, 0, 0)
    V(0, 1) = q.g, V(1, 1) = -i * q.nu;
    V(2, 2) = 1, V(3, 2) = -i * q.g / q.p;  // A0 (0, 0, 1, −ig/p) = ip (…)
    V(2, 3) = 1, V(3, 3) = i * q.g / q.p;
    d << i * q.nu, -i * q.nu, i * q.p, -i * q.p;
    Vinv = V.inverse();
  }
};

}  // namespace detail

/// X0(t), …, XK(t) by integrating the recursion (2.8) with the driver in `opt` (the reference for the closed forms).
template <int K, class S, class Driver = Dop853Options>
std::array<Eigen::Matrix<S, 4, 4>, K + 1> series_terms(const Gyrocompass<S>& model, S t,
                                                       const Driver& opt = BasicFloquetOptions<Driver>::default_driver()) {
  static_assert(K >= 0);
  detail::require_non_negative("t", t);
  using Ode = detail::GyrocompassSeriesOde<S, K>;
  Ode ode(model);
  typename Ode::State x0 = Ode::State::Zero();
  for (int i = 0; i < 4; ++i) x0[5 * i] = 1;  // X0(0) = E, Xk(0) = 0
  const auto r = integrate(ode, S(0), x0, t, NoObserver{}, opt);
  std::array<Eigen::Matrix<S, 4, 4>, K + 1> out;
  for (int k = 0; k <= K; ++k)
    out[static_cast<std::size_t>(k)] = Eigen::Map<const Eigen::Matrix<S, 4, 4>>(r.x.data() + 16 * k);
  return out;
}

/// W1 = X1(T) and W2 = X2(T) in closed form: in the eigenbasis of A0, with f(s) = ω sin ωs = Σσ cσ e^{iσωs},
///   (Ỹ1)jl = K̃jl Σσ cσ φ(dj, dl + iσω),
///   (Ỹ2)jl = Σk K̃jk K̃kl Σσ,σ′ cσ cσ′ [φ(dj, dl + i(σ + σ′)ω) − φ(dj, dk + iσω)] / (dl + iσ′ω − dk),
/// K̃ = V⁻¹ K V, φ as in detail::exp_divided, T = 2π/ω; W = V Ỹ V⁻¹.
template <class S>
std::array<Eigen::Matrix<S, 4, 4>, 2> gyrocompass_w1_w2(const GyrocompassParams<S>& q) {
  using C = std::complex<S>;
  const Gyrocompass<S> m(q);
  const detail::GyrocompassEigenbasis<S> eb(q);
  const Eigen::Matrix<C, 4, 4> Kt = eb.Vinv * m.K().template cast<C>() * eb.V;
  const S w = q.omega, T = m.period();
  const C i(0, 1);
  const std::array<int, 2> sig = {+1, -1};
  const auto c = [&](int s) { return C(S(s)) * w / (S(2) * i); };
  Eigen::Matrix<C, 4, 4> Y1 = Eigen::Matrix<C, 4, 4>::Zero(), Y2 = Eigen::Matrix<C, 4, 4>::Zero();
  for (int j = 0; j < 4; ++j)
    for (int l = 0; l < 4; ++l) {
      for (int s : sig) Y1(j, l) += Kt(j, l) * c(s) * detail::exp_divided(eb.d[j], eb.d[l] + i * S(s) * w, T);
      for (int k = 0; k < 4; ++k) {
        const C kk = Kt(j, k) * Kt(k, l);
        if (kk == C(0)) continue;
        for (int s : sig)
          for (int s2 : sig) {
            const C beta = eb.d[l] + i * S(s2) * w;
            Y2(j, l) += kk * c(s) * c(s2) *
                        (detail::exp_divided(eb.d[j], beta + i * S(s) * w, T) -
                         detail::exp_divided(eb.d[j], eb.d[k] + i * S(s) * w, T)) /
                        (beta - eb.d[k]);
          }
      }
    }
  return {(eb.V * Y1 * eb.Vinv).real(), (eb.V * Y2 * eb.Vinv).real()};
}

/// The invariants (a, b) of (3.2) to O(μ²): a ≈ a0 + μ²a2, b ≈ b0 + μ²b2 (a1 = b1 = 0).
template <class S>
struct InvariantSeries {
  S a0, a2, b0, b2;
  PalindromicInvariants<S> at(S mu) const { return {a0 + mu * mu * a2, b0 + mu * mu * b2}; }
};

/// The paper's (3.3)–(3.4) as printed: a2 = 0 and b2 = −[(ν/p m² + p/ν n²) sin θ sin φ + mn(cos φ − cos θ)²
/// − mn(sin²θ + sin²φ)], θ = 2πν/ω, φ = 2πp/ω. These are the invariants of W0 + μW1 only.
template <class S>
InvariantSeries<S> gyrocompass_invariants_paper(const GyrocompassParams<S>& q) {
  const S nu = q.nu, p = q.p, w = q.omega, tp = 2 * std::numbers::pi_v<S>;
  const S th = tp * nu / w, ph = tp * p / w;
  const S den = (w * w - (nu + p) * (nu + p)) * (w * w - (nu - p) * (nu - p));
  const S m = w * w * (w * w - 3 * p * p - nu * nu) / den;
  const S n = w * w * (w * w - 3 * nu * nu - p * p) / den;
  const S bracket = (nu / p * m * m + p / nu * n * n) * std::sin(th) * std::sin(ph) +
                    m * n * (std::cos(ph) - std::cos(th)) * (std::cos(ph) - std::cos(th)) -
                    m * n * (std::sin(th) * std::sin(th) + std::sin(ph) * std::sin(ph));
  return {std::cos(th) + std::cos(ph), 0, 1 + 2 * std::cos(th) * std::cos(ph), -bracket};
}

/// The correct O(μ²) invariants: a2 = tr W2/2, b2 = [tr W0 tr W2 − tr(W0W2)]/2 − tr(W1²)/4 (W1, W2 closed form).
template <class S>
InvariantSeries<S> gyrocompass_invariants_corrected(const GyrocompassParams<S>& q) {
  const S T = 2 * std::numbers::pi_v<S> / q.omega;
  const Eigen::Matrix<S, 4, 4> W0 = gyrocompass_x0(q, T);
  const auto w12 = gyrocompass_w1_w2(q);
  const auto& W1 = w12[0];
  const auto& W2 = w12[1];
  const S t0 = W0.trace(), t2 = W2.trace();
  return {t0 / 2, t2 / 2, (t0 * t0 - (W0 * W0).trace()) / 4, (t0 * t2 - (W0 * W2).trace()) / 2 - (W1 * W1).trace() / 4};
}

}  // namespace gyro
