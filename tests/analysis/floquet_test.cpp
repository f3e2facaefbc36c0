#include "gyro/analysis/floquet.hpp"

#include <catch2/catch.hpp>

#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include <cmath>
#include <complex>
#include <numbers>

#include "gyro/models/gyrocompass.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/generated/taylor_kernels.hpp"
#include "support/matchers.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::FloquetOptions;
using gyro::Stability;
using gyro::testing::IsApprox;

namespace {

constexpr double kPi = std::numbers::pi;

/// y″ + (δ + ε cos t) y = 0 as (y, y′): period 2π.
struct Mathieu {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  double delta, eps;
  Eigen::Matrix2d A(double t) const {
    Eigen::Matrix2d a;
    a << 0, 1, -(delta + eps * std::cos(t)), 0;
    return a;
  }
  double period() const { return 2 * kPi; }
  void rhs(double t, const State& x, State& dx) const { dx = A(t) * x; }
};

/// A damped, non-symmetric 2×2 periodic system with tr A(t) = −0.3 + 0.5 cos t (Liouville: det W = e^{−0.3·2π}).
struct Damped {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  Eigen::Matrix2d A(double t) const {
    Eigen::Matrix2d a;
    a << -0.1 + 0.5 * std::cos(t), 1 + 0.3 * std::sin(2 * t), -2, -0.2;
    return a;
  }
  double period() const { return 2 * kPi; }
  void rhs(double t, const State& x, State& dx) const { dx = A(t) * x; }
};

/// The transition curve δ(ε) where tr W = target (±2), by bisection in a bracket [δ* − h, δ* + h].
double transition_delta(double eps, double guess, double target, double h) {
  const auto f = [&](double d) { return gyro::monodromy(Mathieu{d, eps}).trace() - target; };
  double lo = guess - h, hi = guess + h, flo = f(lo);
  const double fhi = f(hi);
  REQUIRE(flo * fhi < 0);  // the curve crosses the bracket
  for (int it = 0; it < 60 && hi - lo > 1e-15 * std::max(1.0, std::abs(lo)); ++it) {
    const double mid = 0.5 * (lo + hi), fm = f(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("the Floquet code reproduces the Mathieu transition curves from the characteristic values",
          "[analysis][floquet][mathieu]") {
  // y″ + (δ + ε cos t) y = 0 is the Mathieu equation w″ + (a − 2q cos 2z) w = 0 with t = 2z, a = 4δ, q = −2ε;
  // a_r(−q) = a_r(q) for even r and a_r(−q) = b_r(q) for odd r, and {a1, b1} is the same set, so the curves are
  // δ = a_r(q)/4, b_r(q)/4 with q = 2ε. a0, b2, a2: period π in z = 2π in t (multiplier +1, tr W = 2);
  // a1, b1: period 4π in t (multiplier −1, tr W = −2).
  // Reference values: 20 digits from the Fourier–matrix eigenvalue method (40×40 tridiagonal, 40-digit mpmath);
  // they agree with Abramowitz & Stegun Table 20.1 (8 decimals) at q = 5 and 10 (checked below).
  struct Row {
    double q, a0, b1, a1, b2, a2;
  };
  const Row rows[] = {
      {1, -0.45513860410741354823, -0.11024881699209516991, 1.8591080725143634723, 3.9170247729984711867,
       4.3713009827350856612},
      {2, -1.5139568850565202542, -1.390676501225322895, 2.3791998804886860298, 3.6722327064971908969,
       5.1726651333582941932},
      {5, -5.8000460208515084191, -5.7900805986377710438, 1.8581875415477508852, 2.099460445486665364,
       7.4491097395291778125},
      {10, -13.936979956658925814, -13.936552479250088354, -2.3991424000362641057, -2.3821582359569557153,
       7.7173698497796226416},
  };
  // A&S Table 20.1, q = 5: a0 −5.80004602, b1 −5.79008060, a1 1.85818754, b2 2.09946045, a2 7.44910974;
  // q = 10: a0 −13.93697996, b1 −13.93655248, a1 −2.39914240, b2 −2.38215824, a2 7.71736985.
  constexpr double kTableRounding = 5.1e-9;  // half a unit in the 8th decimal
  CHECK_THAT(rows[2].a0, WithinAbs(-5.80004602, kTableRounding));
  CHECK_THAT(rows[2].b1, WithinAbs(-5.79008060, kTableRounding));
  CHECK_THAT(rows[2].a1, WithinAbs(1.85818754, kTableRounding));
  CHECK_THAT(rows[2].b2, WithinAbs(2.09946045, kTableRounding));
  CHECK_THAT(rows[2].a2, WithinAbs(7.44910974, kTableRounding));
  CHECK_THAT(rows[3].a0, WithinAbs(-13.93697996, kTableRounding));
  CHECK_THAT(rows[3].b1, WithinAbs(-13.93655248, kTableRounding));
  CHECK_THAT(rows[3].a1, WithinAbs(-2.39914240, kTableRounding));
  CHECK_THAT(rows[3].b2, WithinAbs(-2.38215824, kTableRounding));
  CHECK_THAT(rows[3].a2, WithinAbs(7.71736985, kTableRounding));

  // DOP853 at rtol 1e-12 gives tr W to ~1e-12·|W|; dtrW/dδ ~ |W|·T, so δ is located to ~1e-12: 1e-9 is the
  // acceptance bound with three decades of margin.
  constexpr double kDeltaTol = 1e-9;
  for (const Row& r : rows) {
    const double eps = r.q / 2;
    CAPTURE(r.q);
    CHECK_THAT(transition_delta(eps, r.a0 / 4, 2, 1e-6), WithinAbs(r.a0 / 4, kDeltaTol));
    CHECK_THAT(transition_delta(eps, r.b2 / 4, 2, 1e-6), WithinAbs(r.b2 / 4, kDeltaTol));
    CHECK_THAT(transition_delta(eps, r.a2 / 4, 2, 1e-6), WithinAbs(r.a2 / 4, kDeltaTol));
    CHECK_THAT(transition_delta(eps, r.b1 / 4, -2, 1e-6), WithinAbs(r.b1 / 4, kDeltaTol));
    CHECK_THAT(transition_delta(eps, r.a1 / 4, -2, 1e-6), WithinAbs(r.a1 / 4, kDeltaTol));
  }
}

TEST_CASE("Mathieu points inside and outside the first tongue get the right verdict", "[analysis][floquet][mathieu]") {
  // q = 2 (ε = 1): the first tongue is b1/4 < δ < a1/4 = (−0.34767, 0.59480); δ = 0.1 is inside, δ = 0.8 outside.
  const auto in = gyro::floquet(Mathieu{0.1, 1.0});
  CHECK(in.stability == Stability::real_pair);
  CHECK(in.palindromic_verdict);
  CHECK(in.multipliers[0].real() < -1);  // the 4π-periodic tongue: negative real multiplier
  const auto out = gyro::floquet(Mathieu{0.8, 1.0});
  CHECK(out.stability == Stability::stable);
  CHECK_THAT(out.max_abs_multiplier, WithinAbs(1, 1e-10));  // |λ| = 1 to the integration accuracy
}

TEST_CASE("the monodromy of a constant system is exp(A T)", "[analysis][floquet]") {
  // Mathieu with ε = 0, δ = w²: W = [[cos wT, sin wT / w], [−w sin wT, cos wT]], multipliers e^{±iwT}.
  const double w = 0.7, T = 2 * kPi;
  const auto r = gyro::floquet(Mathieu{w * w, 0});
  Eigen::Matrix2d exact;
  exact << std::cos(w * T), std::sin(w * T) / w, -w * std::sin(w * T), std::cos(w * T);
  CHECK_THAT(r.W, IsApprox(exact, 1e-11));  // rtol 1e-12 over 0.7 periods of oscillation
  CHECK_THAT(std::abs(std::arg(r.multipliers[0])), WithinAbs(std::abs(std::remainder(w * T, 2 * kPi)), 1e-11));
  CHECK_THAT(r.exponents[0].real(), WithinAbs(0, 1e-12));
}

TEST_CASE("det W equals exp of the integrated trace for a non-conservative system (Liouville)", "[analysis][floquet]") {
  const auto r = gyro::floquet(Damped{});
  const double expected = std::exp(-0.3 * 2 * kPi);
  CHECK_THAT(r.W.determinant(), WithinRel(expected, 1e-11));  // DOP853 at rtol 1e-12
  CHECK(r.liouville_residual < 1e-11);
  CHECK_FALSE(r.palindromic_verdict);       // det W ≠ 1: not palindromic, the modulus decides
  CHECK(r.stability == Stability::stable);  // |λ| < 1: damped
  CHECK(r.max_abs_multiplier < 1);
}

TEST_CASE("the half-period fast path gives the same monodromy as the full period", "[analysis][floquet]") {
  const gyro::Gyrocompass<double> m({1.0, 0.3, 0.8, 0.1, 1.0});
  FloquetOptions full;
  full.use_half_period_symmetry = false;
  const auto Wh = gyro::monodromy(m), Wf = gyro::monodromy(m, full);
  const double tol = 1e-11 * Wf.lpNorm<Eigen::Infinity>();  // two rtol-1e-12 paths
  CHECK_THAT(Wh, IsApprox(Wf, tol));
}

TEST_CASE("any driver of the common interface gives the monodromy matrix", "[analysis][floquet][drivers]") {
  const gyro::Gyrocompass<double> m({1.0, 0.3, 0.8, 0.1, 1.0});
  const auto ref = gyro::monodromy(m);
  gyro::BasicFloquetOptions<gyro::CvodeOptions> cv;  // Adams
  cv.driver.tolerances = {1e-11, 1e-13, {}};
  CHECK_THAT(gyro::monodromy(m, cv), IsApprox(ref, 1e-7));  // global error ~ 100·rtol·|W|
  gyro::BasicFloquetOptions<gyro::ArkodeOptions> ark;
  ark.driver.table = gyro::ArkodeOptions::Table::verner_8_5_6;
  ark.driver.tolerances = {1e-11, 1e-13, {}};
  CHECK_THAT(gyro::monodromy(m, ark), IsApprox(ref, 1e-7));
  // and the long double path agrees with the double one
  const gyro::Gyrocompass<long double> ml = m.cast<long double>();
  FloquetOptions ol;
  gyro::Dop853Options d;
  d.tolerances.rtol = 1e-15;
  d.tolerances.atol = 1e-17;
  ol.driver = d;
  const auto Wl = gyro::monodromy(ml, ol);
  CHECK_THAT(Wl.cast<double>().eval(), IsApprox(ref, 1e-11));
  // the Taylor driver on the generated kernel of the gyrocompass's fundamental-matrix ODE (its rhs recorded column
  // by column), at the default rtol 1e-12: against the long-double path within the rtol-1e-12 drivers' 1e-11
  gyro::BasicFloquetOptions<gyro::TaylorOptions> ty;
  CHECK_THAT(gyro::monodromy(m, ty), IsApprox(Wl.cast<double>().eval(), 1e-11));
  CHECK(gyro::floquet(m, ty).stability == gyro::floquet(m).stability);
}

TEST_CASE("the quartic verdict classifies real pairs and complex quadruplets", "[analysis][floquet]") {
  // invariants from chosen multipliers: a = Σλ/2, 2b = e2(λ)
  const auto inv_of = [](std::complex<double> l1, std::complex<double> l2) {
    const std::complex<double> u1 = l1 + 1.0 / l1, u2 = l2 + 1.0 / l2;  // u² − 2au + 2b − 2 = 0
    return gyro::PalindromicInvariants<double>{((u1 + u2) / 2.0).real(), ((u1 * u2 + 2.0) / 2.0).real()};
  };
  const std::complex<double> i(0, 1);
  CHECK(gyro::quartic_stability(inv_of(std::exp(0.4 * i), std::exp(2.0 * i))) == Stability::stable);
  CHECK(gyro::quartic_stability(inv_of(1.1, std::exp(2.0 * i))) == Stability::real_pair);
  CHECK(gyro::quartic_stability(inv_of(-1.05, std::exp(0.3 * i))) == Stability::real_pair);
  const std::complex<double> lq = 1.02 * std::exp(1.2 * i);  // quadruplet λ, λ̄, 1/λ, 1/λ̄: u1 = conj(u2)
  const auto inv_q = inv_of(lq, std::conj(lq));
  CHECK(gyro::quartic_stability(inv_q) == Stability::complex_quadruplet);
  // (4.1) passes the quadruplet: |Re λ| = 1.02·cos 1.2 < 1 for all four
  Eigen::Vector4cd lam(lq, std::conj(lq), 1.0 / lq, 1.0 / std::conj(lq));
  CHECK(gyro::criterion_41_insufficient(lam));
}

TEST_CASE("bad Floquet options are rejected with named errors", "[analysis][floquet][errors]") {
  FloquetOptions o;
  o.stability_tolerance = -1;
  CHECK_THROWS_WITH(gyro::floquet(Mathieu{1, 0}, o), "stability_tolerance: expected a finite value >= 0, got -1");
  FloquetOptions o2;
  o2.liouville_points = 1;
  CHECK_THROWS_WITH(gyro::floquet(Mathieu{1, 0}, o2), "liouville_points: expected an integer >= 2, got 1");
  CHECK_THROWS_AS(gyro::fundamental_matrix(Mathieu{1, 0}, -1.0), gyro::InvalidParameter);
}
