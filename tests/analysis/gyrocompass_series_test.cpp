#include "gyro/analysis/gyrocompass_series.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "support/matchers.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::Gyrocompass;
using gyro::GyrocompassParams;
using gyro::testing::IsApprox;

namespace {

// Nondimensional, non-resonant (2ν, 2p, ν ± p not multiples of ω); g ≠ 1 so that g-factors are exercised.
const GyrocompassParams<double> kBase{1.3, 0.3, 0.8, 0.0, 1.0};

/// max |A − B| / max |B| over the entries.
double rel_err(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B) {
  return (A - B).lpNorm<Eigen::Infinity>() / B.lpNorm<Eigen::Infinity>();
}

/// Matches A with rel_err(A, B) <= rel_tol: every entry within rel_tol · max |B| of B's (max-abs norm).
gyro::testing::IsApproxMatcher<Eigen::Matrix4d> IsRelApprox(const Eigen::Matrix4d& B, double rel_tol) {
  const double abs_tol = rel_tol * B.lpNorm<Eigen::Infinity>();
  return IsApprox(B, abs_tol);
}

/// Least-squares slope of log y against log x.
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(std::abs(y[i]));
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST_CASE("the closed forms X0 (2.9) and X1 (2.10)-(2.11) match the recursion (2.8)", "[analysis][series]") {
  // (2.8) integrated by DOP853 at rtol 1e-12: the reference is good to ~1e-13 relative, so 1e-10 (the
  // acceptance bound) would catch any wrong coefficient, sign or frequency in the printed formulas.
  constexpr double kClosedFormTol = 1e-10;
  for (const auto& q : {kBase, GyrocompassParams<double>{9.81, 0.45, 0.2, 0.0, 1.0},
                        GyrocompassParams<double>{1.0, 1.7, 0.35, 0.0, 1.0}}) {
    const Gyrocompass<double> m(q);
    for (double t : {0.37, 2.9, 6.0, 11.5}) {
      CAPTURE(q.g, q.nu, q.p, t);
      const auto X = gyro::series_terms<1>(m, t);
      CHECK_THAT(gyro::gyrocompass_x0(q, t), IsRelApprox(X[0], kClosedFormTol));
      CHECK_THAT(gyro::gyrocompass_x1(q, t), IsRelApprox(X[1], kClosedFormTol));
    }
  }
}

TEST_CASE("the printed x31 line and the x34 label of (2.10) are OCR slips", "[analysis][series]") {
  // Reading the garbled x31 literally, as (ω/(2g)) (…)/(p (…)) on the first bracket only, fails; the entry
  // printed x34 sits at (2,4): X1 has zero diagonal blocks, and x34 is in one.
  const Gyrocompass<double> m(kBase);
  const double t = 2.9;
  const auto X = gyro::series_terms<1>(m, t);
  CHECK_THAT(X[1](2, 3), WithinAbs(0, 1e-14));  // x34 ≡ 0 (diagonal block of X1)
  CHECK(std::abs(X[1](1, 3)) > 0.1);            // x24 ≠ 0
  const auto& q = kBase;
  const double w = q.omega, nu = q.nu, p = q.p, wmn = w - nu, wpn = w + nu;
  const double literal = 1 / (2 * q.g) * (w * nu * wmn - p * p) / (p * wmn * wmn - p * p) *
                             (wmn * std::sin(p * t) - p * std::sin(wmn * t)) -
                         (nu * wpn + p * p) / (wpn * wpn - p * p) * (wpn * std::sin(p * t) - p * std::sin(wpn * t));
  CHECK(std::abs(literal - X[1](2, 0)) > 1e-3 * std::abs(X[1](2, 0)));
  CHECK_THAT(gyro::gyrocompass_x1(q, t)(2, 0), WithinAbs(X[1](2, 0), 1e-12));
}

TEST_CASE("W1 and W2 in closed form match the recursion at t = T", "[analysis][series]") {
  const Gyrocompass<double> m(kBase);
  const auto X = gyro::series_terms<2>(m, m.period());
  const auto w = gyro::gyrocompass_w1_w2(kBase);
  CHECK_THAT(w[0], IsRelApprox(X[1], 1e-11));  // rtol 1e-12 reference
  CHECK_THAT(w[1], IsRelApprox(X[2], 1e-11));
  CHECK_THAT(w[0], IsRelApprox(gyro::gyrocompass_x1(kBase, m.period()), 1e-12));  // two closed forms agree
}

TEST_CASE("the paper's (3.3)-(3.4) are the invariants of the truncated W0 + mu W1", "[analysis][series]") {
  for (const auto& q : {kBase, GyrocompassParams<double>{1.0, 0.45, 0.2, 0.0, 1.0}}) {
    const auto paper = gyro::gyrocompass_invariants_paper(q);
    const auto corr = gyro::gyrocompass_invariants_corrected(q);
    const auto w = gyro::gyrocompass_w1_w2(q);
    CHECK_THAT(paper.a0, WithinAbs(corr.a0, 1e-14));  // the μ⁰ terms are right
    CHECK_THAT(paper.b0, WithinAbs(corr.b0, 1e-14));
    CHECK(paper.a2 == 0);            // printed: no μ² term in a
    CHECK(std::abs(corr.a2) > 0.1);  // but tr W2 ≠ 0
    // printed b2 = −tr(W1²)/4: the X2 contribution is missing
    CHECK_THAT(paper.b2, WithinRel(-(w[0] * w[0]).trace() / 4, 1e-12));
    CHECK(std::abs(paper.b2 - corr.b2) > 0.1);
  }
}

TEST_CASE("the corrected O(mu^2) invariants err like mu^4, the printed ones like mu^2", "[analysis][series]") {
  // a, b are even in μ, so a − (a0 + μ²a2) = O(μ⁴). Numerical invariants at rtol 1e-12 are good to ~1e-12, far
  // below the smallest truncation error here (~4e-8 at μ = 0.01). Slopes are fitted over μ = 0.01 … 0.08.
  const auto paper = gyro::gyrocompass_invariants_paper(kBase);
  const auto corr = gyro::gyrocompass_invariants_corrected(kBase);
  std::vector<double> mus, ea_c, eb_c, ea_p, eb_p;
  for (double mu : {0.01, 0.02, 0.04, 0.08}) {
    auto q = kBase;
    q.mu = mu;
    const auto num = gyro::floquet(Gyrocompass<double>(q)).invariants;
    mus.push_back(mu);
    ea_c.push_back(num.a - corr.at(mu).a);
    eb_c.push_back(num.b - corr.at(mu).b);
    ea_p.push_back(num.a - paper.at(mu).a);
    eb_p.push_back(num.b - paper.at(mu).b);
  }
  // the next term is c4 μ⁴ + c6 μ⁶: over this range the fitted slope is within 0.1 of 4
  CHECK_THAT(loglog_slope(mus, ea_c), WithinAbs(4, 0.1));
  CHECK_THAT(loglog_slope(mus, eb_c), WithinAbs(4, 0.1));
  CHECK_THAT(loglog_slope(mus, ea_p), WithinAbs(2, 0.1));
  CHECK_THAT(loglog_slope(mus, eb_p), WithinAbs(2, 0.1));
}

TEST_CASE("the recursion's series sums to the monodromy matrix", "[analysis][series]") {
  // X(T, μ) = Σ μ^k X_k(T): with K = 5 and μ = 0.05 the remainder is ~ μ⁶ |X6| ≈ 1e-8·|X6|/|X0|.
  auto q = kBase;
  q.mu = 0.05;
  const Gyrocompass<double> m(q);
  const auto X = gyro::series_terms<5>(m, m.period());
  Eigen::Matrix4d sum = Eigen::Matrix4d::Zero();
  double pw = 1;
  for (const auto& Xk : X) {
    sum += pw * Xk;
    pw *= q.mu;
  }
  const auto W = gyro::monodromy(m);
  CHECK_THAT(sum, IsRelApprox(W, 1e-6));
  CHECK(rel_err(sum, W) > 1e-13);  // a truncated series is not exact: the remainder is visible
}
