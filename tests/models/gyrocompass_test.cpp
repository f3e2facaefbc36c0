#include "gyro/models/gyrocompass.hpp"

#include <catch2/catch.hpp>

#include "gyro/ode/cvode.hpp"
#include <cmath>
#include <limits>
#include <numbers>

#include "gyro/analysis/floquet.hpp"
#include "support/matchers.hpp"

// The generic model checks (A(t) x is the RHS, the half-period symmetry, the symplectic form, both scalar
// types, the capabilities, bad parameters) are in tests/models/conformance_test.cpp.

using Catch::Matchers::WithinAbs;
using gyro::Gyrocompass;
using gyro::GyrocompassParams;
using gyro::GyrocompassPhysical;
using gyro::testing::IsApprox;

namespace {
// Nondimensional (ω = 1, g = 1) and away from every resonance: 2ν, 2p, ν ± p not integers.
const GyrocompassParams<double> kBase{1.0, 0.3, 0.8, 0.1, 1.0};
}  // namespace

TEST_CASE("the paper's example gives mu = 0.097 and a 4-minute circulation period", "[models][gyrocompass]") {
  // 30 kn, T_c = 4 min, φ = 70° (section 2): μ = v/(RU cos φ) = 15.433/(6.371e6 · 7.292e-5 · 0.342) = 0.0971
  const auto q = Gyrocompass<double>::params_of(GyrocompassPhysical{});
  CHECK_THAT(q.mu, WithinAbs(0.097, 5e-4));  // the paper prints three decimals
  const double mu_exact = 15.4333333333333 / (6.371e6 * 7.2921150e-5 * std::cos(70 * std::numbers::pi / 180));
  CHECK_THAT(q.mu, WithinAbs(mu_exact, 1e-12));
  CHECK_THAT(q.omega, WithinAbs(2 * std::numbers::pi / 240, 1e-15));
  CHECK_THAT(q.nu, WithinAbs(std::sqrt(9.81 / 6.371e6), 1e-18));  // g = ν²R
}

TEMPLATE_TEST_CASE("the right-hand side is (2.1) written out, in both scalar types", "[models][gyrocompass]", double,
                   long double) {
  // (2.1) with g = ω = 1, ν = 0.3, p = 0.8, μ = 0.1: x1′ = g x2 − μω sin ωt x4, x2′ = −(ν²/g) x1 − μω sin ωt x3,
  // x3′ = −(p²/g) x4 + μω sin ωt x2, x4′ = g x3 + μω sin ωt x1. Each component is a sum of two products below
  // 1.5 in size: 4 ulps of the scalar type (8.9e-16 in double, 4.3e-19 in long double; the former checks
  // allowed 1e-15 and, in long double at x = (1, 0, 0, 0), 1e-18).
  using S = TestType;
  using M = Gyrocompass<S>;
  const S g = 1, nu = S(0.3L), p = S(0.8L), mu = S(0.1L), omega = 1;
  const M m(GyrocompassParams<S>{g, nu, p, mu, omega});
  const S tol = 4 * std::numeric_limits<S>::epsilon();
  using State = typename M::State;
  for (const State& x : {State(S(0.3L), S(-1.2L), S(0.7L), S(2.1L)), State(1, 0, 0, 0)})
    for (S t : {S(0), S(0.4L), S(0.5L), S(2.5L), S(5.1L)}) {
      State dx;
      m.rhs(t, x, dx);
      const S f = mu * omega * std::sin(omega * t);
      const State expected(g * x[1] - f * x[3], -(nu * nu / g) * x[0] - f * x[2], -(p * p / g) * x[3] + f * x[1],
                           g * x[2] + f * x[0]);
      CAPTURE(t);
      CHECK_THAT(dx, IsApprox(expected, tol));
    }
  // T = 2π/ω, to the rounding of 2π in the scalar type
  const double eps = static_cast<double>(std::numeric_limits<S>::epsilon());
  CHECK_THAT(static_cast<double>(m.period() - 2 * std::numbers::pi_v<S>), WithinAbs(0, eps));
}

TEST_CASE("the monodromy matrix has det 1, a palindromic polynomial and is symplectic", "[models][gyrocompass]") {
  // rtol 1e-12 per step over one period: the residuals are a few hundred ulps.
  constexpr double kResidual = 1e-12;
  for (double mu : {0.05, 0.1, 0.3}) {
    auto q = kBase;
    q.mu = mu;
    const auto r = gyro::floquet(Gyrocompass<double>(q));
    CAPTURE(mu);
    CHECK_THAT(r.W.determinant(), WithinAbs(1, kResidual));
    CHECK(r.liouville_residual < kResidual);
    CHECK(r.palindromy_residual < kResidual);
    CHECK(r.symplecticity_residual < kResidual);
  }
  // the paper's example in SI units (entries of W from 1e-4 to 1e4): the invariants are scale-free
  const auto ex = gyro::floquet(Gyrocompass<double>::from_physical(GyrocompassPhysical{}));
  CHECK_THAT(ex.W.determinant(), WithinAbs(1, 1e-10));
  CHECK(ex.palindromy_residual < 1e-10);
}

TEST_CASE("the invariants a and b are even in mu", "[models][gyrocompass]") {
  // (2.2) is unchanged by μ → −μ, t → t + T/2, so W(−μ) is similar to W(μ): same a, b.
  for (double mu : {0.07, 0.2}) {
    auto qp = kBase, qm = kBase;
    qp.mu = mu;
    qm.mu = -mu;
    const auto ip = gyro::floquet(Gyrocompass<double>(qp)).invariants;
    const auto im = gyro::floquet(Gyrocompass<double>(qm)).invariants;
    CHECK_THAT(ip.a, WithinAbs(im.a, 1e-12));  // integration error of tr W
    CHECK_THAT(ip.b, WithinAbs(im.b, 1e-12));
  }
}

TEST_CASE("the invariants do not depend on g (a diagonal similarity removes it)", "[models][gyrocompass]") {
  // D = diag(ν/g, 1, 1, p/g) maps A(t) to a g-free matrix, so W's invariants are the same for every g.
  auto q2 = kBase;
  q2.g = 9.81;
  const auto i1 = gyro::floquet(Gyrocompass<double>(kBase)).invariants;
  const auto i2 = gyro::floquet(Gyrocompass<double>(q2)).invariants;
  CHECK_THAT(i1.a, WithinAbs(i2.a, 1e-11));
  CHECK_THAT(i1.b, WithinAbs(i2.b, 1e-11));
}

TEST_CASE("the compass frequency follows from P, l, s, B and eps0 (1.4)", "[models][gyrocompass]") {
  CHECK_THAT(gyro::compass_frequency(100, 0.01, 4, 5, std::numbers::pi / 6), WithinAbs(2.0 / 5.0, 1e-15));
}

TEST_CASE("at the paper's example the verdict agrees across paths, drivers and precisions",
          "[models][gyrocompass][example]") {
  // 30 kn, 4 min, 70°, p = 2.5 ω: W's entries span 1e-4 … 1e4 (SI units); without balancing, the long double
  // QR iteration did not converge here. Four independent routes give the same max |λ|.
  auto q = Gyrocompass<double>::params_of(GyrocompassPhysical{});
  q.p = 2.5 * q.omega;
  const Gyrocompass<double> m(q);
  const auto half = gyro::floquet(m);
  gyro::FloquetOptions full;
  full.use_half_period_symmetry = false;
  gyro::BasicFloquetOptions<gyro::CvodeOptions> cv;
  cv.use_half_period_symmetry = false;
  cv.driver.tolerances = {1e-12, 1e-16, {}};  // Adams, Newton
  gyro::FloquetOptions ld;
  gyro::Dop853Options d;
  d.tolerances.rtol = 1e-16;
  d.tolerances.atol = 1e-20;
  ld.driver = d;
  const auto lr = gyro::floquet(m.cast<long double>(), ld);
  CHECK(half.stability == gyro::Stability::real_pair);
  CHECK(half.max_abs_multiplier > 1.4);
  CHECK_THAT(gyro::floquet(m, full).max_abs_multiplier, WithinAbs(half.max_abs_multiplier, 1e-10));
  CHECK_THAT(gyro::floquet(m, cv).max_abs_multiplier, WithinAbs(half.max_abs_multiplier, 1e-8));  // CVODE at 1e-12
  CHECK_THAT(static_cast<double>(lr.max_abs_multiplier), WithinAbs(half.max_abs_multiplier, 1e-10));
}
