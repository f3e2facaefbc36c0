#include "gyro/models/gyrocompass.hpp"

#include <catch2/catch.hpp>

#include "gyro/ode/cvode.hpp"
#include <cmath>
#include <numbers>

#include "gyro/analysis/floquet.hpp"

using gyro::Gyrocompass;
using gyro::GyrocompassParams;
using gyro::GyrocompassPhysical;

// every member compiles in both scalar types, and the model has the capabilities Floquet detects
template class gyro::Gyrocompass<double>;
template class gyro::Gyrocompass<long double>;
static_assert(gyro::LinearPeriodicModel<Gyrocompass<double>>);
static_assert(gyro::HasHalfPeriodSymmetry<Gyrocompass<long double>>);
static_assert(gyro::HasSymplecticForm<Gyrocompass<double>>);

namespace {
// Nondimensional (ω = 1, g = 1) and away from every resonance: 2ν, 2p, ν ± p not integers.
const GyrocompassParams<double> kBase{1.0, 0.3, 0.8, 0.1, 1.0};
}  // namespace

TEST_CASE("the paper's example gives mu = 0.097 and a 4-minute circulation period", "[models][gyrocompass]") {
  // 30 kn, T_c = 4 min, φ = 70° (section 2): μ = v/(RU cos φ) = 15.433/(6.371e6 · 7.292e-5 · 0.342) = 0.0971
  const auto q = Gyrocompass<double>::params_of(GyrocompassPhysical{});
  CHECK(std::abs(q.mu - 0.097) < 5e-4);  // the paper prints three decimals
  CHECK(std::abs(q.mu - 15.4333333333333 / (6.371e6 * 7.2921150e-5 * std::cos(70 * std::numbers::pi / 180))) < 1e-12);
  CHECK(std::abs(q.omega - 2 * std::numbers::pi / 240) < 1e-15);
  CHECK(std::abs(q.nu - std::sqrt(9.81 / 6.371e6)) < 1e-18);  // g = ν²R
}

TEST_CASE("the right-hand side is A(t) x with A from (2.5)", "[models][gyrocompass]") {
  const Gyrocompass<double> m(kBase);
  const Gyrocompass<double>::State x(0.3, -1.2, 0.7, 2.1);
  for (double t : {0.0, 0.4, 2.5, 5.1}) {
    Gyrocompass<double>::State dx;
    m.rhs(t, x, dx);
    CHECK((dx - m.A(t) * x).lpNorm<Eigen::Infinity>() < 1e-15);
    // (2.1) written out: x1′ = g x2 − μω sin ωt x4, …
    const double f = 0.1 * std::sin(t);
    CHECK(std::abs(dx[0] - (x[1] - f * x[3])) < 1e-15);
    CHECK(std::abs(dx[1] - (-0.09 * x[0] - f * x[2])) < 1e-15);
    CHECK(std::abs(dx[2] - (-0.64 * x[3] + f * x[1])) < 1e-15);
    CHECK(std::abs(dx[3] - (x[2] + f * x[0])) < 1e-15);
  }
}

TEST_CASE("A(t) has the half-period symmetry and is Hamiltonian for the declared form", "[models][gyrocompass]") {
  const Gyrocompass<double> m(kBase);
  const auto S = m.half_period_symmetry();
  const auto J = m.symplectic_form();
  for (double t : {0.0, 0.3, 1.7, 4.0}) {
    CHECK((S * m.A(t + m.period() / 2) * S - m.A(t)).lpNorm<Eigen::Infinity>() < 1e-15);
    CHECK((m.A(t).transpose() * J + J * m.A(t)).lpNorm<Eigen::Infinity>() < 1e-15);
  }
  CHECK((S * S - Eigen::Matrix4d::Identity()).norm() == 0);
}

TEST_CASE("the monodromy matrix has det 1, a palindromic polynomial and is symplectic", "[models][gyrocompass]") {
  // rtol 1e-12 per step over one period: the residuals are a few hundred ulps.
  constexpr double kResidual = 1e-12;
  for (double mu : {0.05, 0.1, 0.3}) {
    auto q = kBase;
    q.mu = mu;
    const auto r = gyro::floquet(Gyrocompass<double>(q));
    CAPTURE(mu);
    CHECK(std::abs(r.W.determinant() - 1) < kResidual);
    CHECK(r.liouville_residual < kResidual);
    CHECK(r.palindromy_residual < kResidual);
    CHECK(r.symplecticity_residual < kResidual);
  }
  // the paper's example in SI units (entries of W from 1e-4 to 1e4): the invariants are scale-free
  const auto ex = gyro::floquet(Gyrocompass<double>::from_physical(GyrocompassPhysical{}));
  CHECK(std::abs(ex.W.determinant() - 1) < 1e-10);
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
    CHECK(std::abs(ip.a - im.a) < 1e-12);  // integration error of tr W
    CHECK(std::abs(ip.b - im.b) < 1e-12);
  }
}

TEST_CASE("the invariants do not depend on g (a diagonal similarity removes it)", "[models][gyrocompass]") {
  // D = diag(ν/g, 1, 1, p/g) maps A(t) to a g-free matrix, so W's invariants are the same for every g.
  auto q2 = kBase;
  q2.g = 9.81;
  const auto i1 = gyro::floquet(Gyrocompass<double>(kBase)).invariants;
  const auto i2 = gyro::floquet(Gyrocompass<double>(q2)).invariants;
  CHECK(std::abs(i1.a - i2.a) < 1e-11);
  CHECK(std::abs(i1.b - i2.b) < 1e-11);
}

TEST_CASE("the model instantiates in long double", "[models][gyrocompass][long double]") {
  const Gyrocompass<long double> m(GyrocompassParams<long double>{1, 0.3L, 0.8L, 0.1L, 1});
  Gyrocompass<long double>::State x(1, 0, 0, 0), dx;
  m.rhs(0.5L, x, dx);
  CHECK(std::abs(static_cast<double>(dx[3] - 0.1L * std::sin(0.5L))) < 1e-18);
  CHECK(std::abs(m.period() - 2 * std::numbers::pi_v<long double>) < 1e-18L);
}

TEST_CASE("the compass frequency follows from P, l, s, B and eps0 (1.4)", "[models][gyrocompass]") {
  CHECK(std::abs(gyro::compass_frequency(100, 0.01, 4, 5, std::numbers::pi / 6) - 2.0 / 5.0) < 1e-15);
  CHECK_THROWS_WITH(gyro::compass_frequency(100, 0.01, 4, 0, 1), "B: expected a finite value > 0, got 0");
  CHECK_THROWS_WITH(gyro::compass_frequency(100, 0.01, 4, 5, -0.5), "eps0: expected sin(eps0) > 0, got -0.5");
}

TEST_CASE("bad gyrocompass parameters are rejected with named errors", "[models][gyrocompass][errors]") {
  auto q = kBase;
  q.nu = 0;
  CHECK_THROWS_WITH(Gyrocompass<double>(q), "nu: expected a finite value > 0, got 0");
  q = kBase;
  q.omega = -1;
  CHECK_THROWS_WITH(Gyrocompass<double>(q), "omega: expected a finite value > 0, got -1");
  q = kBase;
  q.p = std::nan("");
  CHECK_THROWS_WITH(Gyrocompass<double>(q), "p: expected a finite value > 0, got nan");
  q = kBase;
  q.mu = INFINITY;
  CHECK_THROWS_WITH(Gyrocompass<double>(q), "mu: expected a finite value, got inf");
  q = kBase;
  q.g = 0;
  CHECK_THROWS_WITH(Gyrocompass<double>(q), "g: expected a finite value > 0, got 0");

  GyrocompassPhysical ph;
  ph.latitude_deg = 90;
  CHECK_THROWS_WITH(Gyrocompass<double>::from_physical(ph), "latitude_deg: expected |latitude_deg| < 90, got 90");
  ph = {};
  ph.latitude_deg = -91;
  CHECK_THROWS_WITH(Gyrocompass<double>::from_physical(ph), "latitude_deg: expected |latitude_deg| < 90, got -91");
  ph = {};
  ph.circulation_min = 0;
  CHECK_THROWS_WITH(Gyrocompass<double>::from_physical(ph), "circulation_min: expected a finite value > 0, got 0");
  ph = {};
  ph.speed_kn = -3;
  CHECK_THROWS_WITH(Gyrocompass<double>::from_physical(ph), "speed_kn: expected a finite value >= 0, got -3");
  ph = {};
  ph.p = 0;
  CHECK_THROWS_WITH(Gyrocompass<double>::from_physical(ph), "p: expected a finite value > 0, got 0");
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
  CHECK(std::abs(gyro::floquet(m, full).max_abs_multiplier - half.max_abs_multiplier) < 1e-10);
  CHECK(std::abs(gyro::floquet(m, cv).max_abs_multiplier - half.max_abs_multiplier) < 1e-8);  // CVODE at 1e-12
  CHECK(std::abs(static_cast<double>(lr.max_abs_multiplier) - half.max_abs_multiplier) < 1e-10);
}
