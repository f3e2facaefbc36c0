#pragma once
/// @file
/// Floquet analysis of any LinearPeriodicModel x′ = A(t) x, A(t + T) = A(t).
///
/// The fundamental matrix X(t) (X′ = A X, X(0) = E, (2.2)–(2.3) of seed 001) is integrated as the N²-dimensional
/// ODE of the column-major vectorised matrix with any driver of the common interface (DOP853 by default: the
/// inlined fixed-size path is the fast one for small N). The monodromy matrix is W = X(T); where the model
/// declares a half-period symmetry S A(t + T/2) S = A(t), X(t + T/2) = S X(t) S X(T/2), so W = (S X(T/2))² at
/// half the cost.
///
/// Stability: the zero solution is stable iff every multiplier lies on the unit circle and is semisimple (for a
/// volume-preserving system; boundary cases with Jordan blocks are reported as stable). For a palindromic
/// quartic λ⁴ − 2aλ³ + 2bλ² − 2aλ + 1 (3.2) the verdict is taken in u = λ + 1/λ, u² − 2au + 2b − 2 = 0: stable
/// iff both roots u are real and in [−2, 2]. This is far better conditioned than |λ| = 1 near a collision
/// (a perturbation ε of W moves colliding multipliers by √ε but u by ε). The paper's criterion (4.1),
/// |Re λ| < 1, is only necessary: it misses complex quadruplets (Krein collisions); it is provided for
/// comparison as `criterion_41_insufficient`.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string_view>
#include <utility>

#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/model.hpp"

namespace gyro {

namespace detail {

/// The matrix ODE X′ = A(t) X as an OdeModel whose state is the column-major vectorised X.
template <LinearPeriodicModel M>
class MatrixOdeModel {
 public:
  using Scalar = typename M::Scalar;
  static constexpr int N = M::kStateSize;
  static constexpr int kStateSize = N * N;
  using State = Eigen::Matrix<Scalar, kStateSize, 1>;
  using Matrix = MatrixOf<M>;

  explicit MatrixOdeModel(M model) : model_(std::move(model)) {}  // a copy: no dangling reference
  /// The same in another scalar type (the Taylor driver records it).
  template <class NewScalar>
  auto cast() const {
    auto m = model_.template cast<NewScalar>();
    return MatrixOdeModel<decltype(m)>(std::move(m));
  }
  void rhs(Scalar t, const State& x, State& dx) const {
    Eigen::Map<const Matrix> X(x.data());
    Eigen::Map<Matrix> dX(dx.data());
    if constexpr (kIsRecordingScalar<Scalar>) {
      // recorded for the Taylor driver: the model's rhs on each column (A(t) x == rhs(t, x), the models'
      // conformance contract), whose products are the model's own terms, not the N² entries of A(t)
      for (int k = 0; k < N; ++k) {
        const typename M::State xk = X.col(k);
        typename M::State dk;
        model_.rhs(t, xk, dk);
        dX.col(k) = dk;
      }
    } else {
      dX.noalias() = model_.A(t) * X;
    }
  }

 private:
  M model_;
};

}  // namespace detail

/// Options of the Floquet analysis, for the driver whose options type is `Driver` (any driver of the common
/// `integrate` interface; only the one named is compiled). Defaults in brackets.
template <class Driver = Dop853Options>
struct BasicFloquetOptions {
  /// The driver and its tolerances [rtol 1e-12, atol 1e-14].
  Driver driver = default_driver();
  /// Use W = (S X(T/2))² where the model declares S [true].
  bool use_half_period_symmetry = true;
  /// Verdict tolerance: |λ| ≤ 1 + tol, or for the quartic, Im u and |u| − 2 within tol [1e-9].
  double stability_tolerance = 1e-9;
  /// Quadrature points of ∫ tr A over a period (trapezoid rule: spectral for a smooth periodic A) [256].
  int liouville_points = 256;

  static Driver default_driver() {
    Driver o;
    o.tolerances.rtol = 1e-12;
    o.tolerances.atol = 1e-14;
    return o;
  }
  void validate() const {
    detail::require_non_negative("stability_tolerance", stability_tolerance);
    if (liouville_points < 2)
      throw InvalidParameter("liouville_points", "an integer >= 2", std::to_string(liouville_points));
  }
};

/// The Floquet options of the default driver, DOP853.
using FloquetOptions = BasicFloquetOptions<>;

/// X(t) with X(0) = E, integrated from 0 to t with the driver of `opt`.
/// @throws InvalidParameter for t < 0 or non-finite; SolverError when the driver fails.
template <LinearPeriodicModel M, class Driver = Dop853Options>
MatrixOf<M> fundamental_matrix(const M& model, typename M::Scalar t, const BasicFloquetOptions<Driver>& opt = {}) {
  using Scalar = typename M::Scalar;
  detail::require_non_negative("t", t);
  detail::MatrixOdeModel<M> mm(model);
  const MatrixOf<M> I = MatrixOf<M>::Identity();
  const typename detail::MatrixOdeModel<M>::State x0 =
      Eigen::Map<const typename detail::MatrixOdeModel<M>::State>(I.data());
  const auto r = integrate(mm, Scalar(0), x0, t, NoObserver{}, opt.driver);
  return Eigen::Map<const MatrixOf<M>>(r.x.data());
}

/// The monodromy matrix W = X(T); (S X(T/2))² where the model has a half-period symmetry and the option is on.
template <LinearPeriodicModel M, class Driver = Dop853Options>
MatrixOf<M> monodromy(const M& model, const BasicFloquetOptions<Driver>& opt = {}) {
  using Scalar = typename M::Scalar;
  const Scalar T = model.period();
  detail::require_positive("period", T);
  if constexpr (HasHalfPeriodSymmetry<M>) {
    if (opt.use_half_period_symmetry) {
      const MatrixOf<M> H = model.half_period_symmetry() * fundamental_matrix(model, T / 2, opt);
      return H * H;
    }
  }
  return fundamental_matrix(model, T, opt);
}

/// The invariants of a palindromic quartic λ⁴ − 2aλ³ + 2bλ² − 2aλ + 1 (3.2): 2a = tr W, 2b = (tr²W − tr W²)/2.
template <class Scalar>
struct PalindromicInvariants {
  Scalar a = 0;
  Scalar b = 0;
};

template <class Derived>
PalindromicInvariants<typename Derived::Scalar> palindromic_invariants(const Eigen::MatrixBase<Derived>& W) {
  using S = typename Derived::Scalar;
  const S t1 = W.trace();
  const S t2 = (W * W).trace();
  return {t1 / 2, (t1 * t1 - t2) / 4};
}

/// How the zero solution behaves.
enum class Stability {
  stable,             ///< all multipliers on the unit circle
  real_pair,          ///< a real multiplier pair λ, 1/λ off the circle: parametric (main or k-th order) resonance
  complex_quadruplet  ///< λ, λ̄, 1/λ, 1/λ̄ off the circle (Krein collision): combination resonance
};

inline std::string_view to_string(Stability s) {
  switch (s) {
    case Stability::stable:
      return "stable";
    case Stability::real_pair:
      return "unstable (real pair: parametric)";
    case Stability::complex_quadruplet:
      return "unstable (complex quadruplet: combination)";
  }
  return "?";
}

/// The roots u = a ± √(a² − 2b + 2) of u² − 2au + 2b − 2 = 0 (4.2), complex when the discriminant is negative.
template <class Scalar>
std::pair<std::complex<Scalar>, std::complex<Scalar>> quartic_u_roots(const PalindromicInvariants<Scalar>& inv) {
  const std::complex<Scalar> s = std::sqrt(std::complex<Scalar>(inv.a * inv.a - 2 * inv.b + 2, 0));
  return {inv.a + s, inv.a - s};
}

/// The correct verdict for the palindromic quartic (3.2): stable iff both u are real and in [−2, 2].
/// `tol` absorbs the integration error of a and b (a negative discriminant above −tol counts as zero).
template <class Scalar>
Stability quartic_stability(const PalindromicInvariants<Scalar>& inv, Scalar tol = Scalar(1e-9)) {
  const Scalar disc = inv.a * inv.a - 2 * inv.b + 2;
  if (disc < -tol) return Stability::complex_quadruplet;
  const Scalar s = std::sqrt(std::max(disc, Scalar(0)));
  const Scalar umax = std::max(std::abs(inv.a + s), std::abs(inv.a - s));
  return umax > 2 + tol ? Stability::real_pair : Stability::stable;
}

/// The paper's criterion (4.1), |Re λ_j| < 1 for all j. Necessary, NOT sufficient: a complex quadruplet with
/// |Re λ| < 1 passes it. For comparison only.
template <class Derived>
bool criterion_41_insufficient(const Eigen::MatrixBase<Derived>& multipliers) {
  for (int i = 0; i < multipliers.size(); ++i)
    if (!(std::abs(multipliers[i].real()) < 1)) return false;
  return true;
}

/// Everything the analysis returns, with its accuracy checks.
template <class Scalar, int N>
struct FloquetResult {
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using ComplexVector = Eigen::Matrix<std::complex<Scalar>, N, 1>;
  Scalar period = 0;
  Matrix W;                       ///< monodromy matrix X(T)
  ComplexVector multipliers;      ///< eigenvalues λ of W, sorted by decreasing |λ|
  ComplexVector exponents;        ///< Floquet exponents log(λ)/T (principal branch)
  Scalar max_abs_multiplier = 0;  ///< max |λ|
  Stability stability = Stability::stable;
  bool criterion_41 = true;                  ///< the paper's (4.1) (insufficient; for comparison)
  PalindromicInvariants<Scalar> invariants;  ///< a, b (meaningful for N = 4; for N = 2, a = tr W/2)
  bool palindromic_verdict = false;          ///< the verdict came from u = λ + 1/λ (N = 2 or 4, palindromic W)
  Scalar liouville_residual = 0;             ///< |det W / exp(∫₀ᵀ tr A) − 1|
  Scalar palindromy_residual = 0;            ///< max_k |c_k − c_{N−k}| of det(λE − W) = Σ c_k λ^k (c_N = 1)
  Scalar symplecticity_residual = std::numeric_limits<Scalar>::quiet_NaN();  ///< ‖WᵀJW − J‖∞/‖J‖∞, if J declared
};

/// The characteristic polynomial det(λE − W) = Σ c_k λ^k, c_N = 1 (Faddeev–LeVerrier; exact in exact arithmetic).
template <class Scalar, int N>
Eigen::Matrix<Scalar, N + 1, 1> characteristic_polynomial(const Eigen::Matrix<Scalar, N, N>& W) {
  Eigen::Matrix<Scalar, N + 1, 1> c;
  c[N] = 1;
  Eigen::Matrix<Scalar, N, N> Mk = Eigen::Matrix<Scalar, N, N>::Zero();
  const Eigen::Matrix<Scalar, N, N> I = Eigen::Matrix<Scalar, N, N>::Identity();
  for (int k = 1; k <= N; ++k) {
    Mk = W * Mk + c[N - k + 1] * I;
    c[N - k] = -(W * Mk).trace() / Scalar(k);
  }
  return c;
}

namespace detail {

/// Diagonal similarity by powers of 2 that equalises row and column norms (Parlett–Reinsch, as LAPACK's gebal):
/// the eigenvalues are unchanged exactly, and the QR iteration converges on badly scaled W (SI units).
template <class Scalar, int N>
Eigen::Matrix<Scalar, N, N> balanced(Eigen::Matrix<Scalar, N, N> A) {
  constexpr Scalar kRadix = 2;
  for (bool done = false; !done;) {
    done = true;
    for (int i = 0; i < N; ++i) {
      Scalar c = 0, r = 0;
      for (int j = 0; j < N; ++j)
        if (j != i) c += std::abs(A(j, i)), r += std::abs(A(i, j));
      if (c == 0 || r == 0) continue;
      const Scalar s = c + r;
      Scalar f = 1, g = r / kRadix;
      while (c < g) f *= kRadix, c *= kRadix * kRadix;
      g = r * kRadix;
      while (c > g) f /= kRadix, c /= kRadix * kRadix;
      if ((c + r) / f < Scalar(0.95) * s) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
      }
    }
  }
  return A;
}

}  // namespace detail

/// Analyses a monodromy matrix already computed (the verdict and residuals; `trace_integral` = ∫₀ᵀ tr A).
template <class Scalar, int N>
FloquetResult<Scalar, N> analyze_monodromy(const Eigen::Matrix<Scalar, N, N>& W, Scalar period, Scalar trace_integral,
                                           Scalar tol) {
  FloquetResult<Scalar, N> r;
  r.period = period;
  r.W = W;
  Eigen::EigenSolver<Eigen::Matrix<Scalar, N, N>> es(detail::balanced<Scalar, N>(W), false);
  if (es.info() != Eigen::Success)
    throw SolverError("EigenSolver", "no convergence", static_cast<double>(period), "eigenvalues of W");
  r.multipliers = es.eigenvalues();
  std::sort(r.multipliers.begin(), r.multipliers.end(), [](const auto& x, const auto& y) {
    return std::abs(x) != std::abs(y) ? std::abs(x) > std::abs(y) : x.imag() > y.imag();
  });
  for (int i = 0; i < N; ++i) r.exponents[i] = std::log(r.multipliers[i]) / period;
  r.max_abs_multiplier = std::abs(r.multipliers[0]);
  r.criterion_41 = criterion_41_insufficient(r.multipliers);
  r.liouville_residual = std::abs(W.determinant() / std::exp(trace_integral) - 1);
  const auto c = characteristic_polynomial<Scalar, N>(W);
  Scalar pal = 0;
  for (int k = 0; k <= N; ++k) pal = std::max(pal, std::abs(c[k] - c[N - k]));
  r.palindromy_residual = pal;
  r.invariants = palindromic_invariants(W);
  const Scalar pal_tol = Scalar(1e-6) * std::max(Scalar(1), c.cwiseAbs().maxCoeff());
  if constexpr (N == 2 || N == 4) {
    if (pal <= pal_tol) {
      r.palindromic_verdict = true;
      if constexpr (N == 2) {
        // λ² − tr W λ + 1: u = tr W, stable iff |tr W| ≤ 2
        r.stability = std::abs(W.trace()) > 2 + tol ? Stability::real_pair : Stability::stable;
      } else {
        r.stability = quartic_stability(r.invariants, tol);
      }
      return r;
    }
  }
  const auto& top = r.multipliers[0];
  if (r.max_abs_multiplier <= 1 + tol)
    r.stability = Stability::stable;
  else
    r.stability = std::abs(top.imag()) <= tol * std::abs(top) ? Stability::real_pair : Stability::complex_quadruplet;
  return r;
}

/// ∫₀ᵀ tr A(t) dt by the trapezoid rule on `n` points (spectrally accurate for a smooth periodic A).
template <LinearPeriodicModel M>
typename M::Scalar trace_integral(const M& model, int n) {
  using S = typename M::Scalar;
  const S T = model.period();
  S sum = 0;
  for (int k = 0; k < n; ++k) sum += model.A(T * S(k) / S(n)).trace();
  return sum * T / S(n);
}

/// Monodromy, multipliers, exponents, invariants, the verdict and its accuracy checks.
/// @throws InvalidParameter for bad options; SolverError when the driver fails.
template <LinearPeriodicModel M, class Driver = Dop853Options>
FloquetResult<typename M::Scalar, M::kStateSize> floquet(const M& model, const BasicFloquetOptions<Driver>& opt = {}) {
  using S = typename M::Scalar;
  opt.validate();
  const auto W = monodromy(model, opt);
  auto r = analyze_monodromy<S, M::kStateSize>(W, model.period(), trace_integral(model, opt.liouville_points),
                                               S(opt.stability_tolerance));
  if constexpr (HasSymplecticForm<M>) {
    const MatrixOf<M> J = model.symplectic_form();
    r.symplecticity_residual =
        (W.transpose() * J * W - J).template lpNorm<Eigen::Infinity>() / J.template lpNorm<Eigen::Infinity>();
  }
  return r;
}

}  // namespace gyro
