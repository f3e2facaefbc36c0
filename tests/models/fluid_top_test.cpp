#include "gyro/models/fluid_top.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "gyro/ode/dop853.hpp"
#include "support/matchers.hpp"

// The generic model checks (finite RHS, the capabilities, bad parameters) are in
// tests/models/conformance_test.cpp.

using Catch::Matchers::WithinAbs;
using gyro::FluidTop;
using gyro::FluidTopParams;
using gyro::testing::IsApprox;

TEST_CASE("the printed cubic has the eigenvalues of the variational system as roots", "[models][fluid_top]") {
  // Companion-matrix roots vs eigenvalues of B/ω: two QR iterations on 3×3 matrices, both backward stable, so
  // simple roots agree to ~1e-13 of the coefficient scale.
  for (const FluidTopParams& q :
       {FluidTopParams{}, FluidTopParams{1.0, 1.5, 0.2, 0.3, 0.1, 2.0, 1.0},
        FluidTopParams{2.0, 0.8, 0.5, 0.4, 0.35, 1.0, 4.0}, FluidTopParams{1.0, 1.2, 0.1, 0.1, 0.7, -0.5, 2.0}}) {
    const FluidTop top(q);
    const auto a = top.cubic_roots(), b = top.eigen_roots();
    CAPTURE(q.A, q.C, q.mu, q.R, q.omega);
    CHECK_THAT(a, IsApprox(b, 1e-12));
    // and the cubic is A·det(λ1 E − B/ω): its coefficients from the characteristic polynomial of B/ω
    const Eigen::Matrix3d M = top.B() / q.omega;
    const double e1 = M.trace(), e2 = (e1 * e1 - (M * M).trace()) / 2, e3 = M.determinant();
    const Eigen::Vector4d k = top.cubic();
    CHECK_THAT(k[1] / k[0], WithinAbs(-e1, 1e-13));
    CHECK_THAT(k[2] / k[0], WithinAbs(e2, 1e-13));
    CHECK_THAT(k[3] / k[0], WithinAbs(-e3, 1e-13));
  }
}

TEST_CASE("the verdict (discriminant >= 0) matches real eigenvalues", "[models][fluid_top]") {
  // Scan ω across the stability boundary; away from it (|disc| not tiny) the sign must match the imaginary parts.
  int stable = 0, unstable = 0;
  for (int i = 1; i <= 60; ++i) {
    FluidTopParams q;
    q.omega = 0.05 * i;
    const FluidTop top(q);
    const double im = top.eigen_roots().imag().cwiseAbs().maxCoeff();
    if (std::abs(top.discriminant()) < 1e-9) continue;
    CAPTURE(q.omega);
    CHECK(top.stable() == (im < 1e-6));
    (top.stable() ? stable : unstable)++;
  }
  CHECK(stable > 5);  // the scan crosses the boundary
  CHECK(unstable > 5);
}

TEST_CASE("at mu = 0 the roots are 0 and the sleeping top's frequencies", "[models][fluid_top]") {
  // With μ = 0 the fluid's vortex keeps its value (Ω′ = 0): one root λ = 0, and the rest is a rigid sleeping top
  // of equatorial moment A and polar moment C + C2. Its small oscillations about the vertical, e^{iνt} in the
  // inertial frame, solve the classical A ν² − (C + C2) ω ν + R = 0:
  //   ν± = [(C + C2) ω ± √((C + C2)² ω² − 4AR)] / (2A),   real ⇔ (C + C2)² ω² ≥ 4AR (the sleeping-top condition).
  // The variables here turn with the spin (Γ′ = iP − iωΓ), so λ = ν − ω. These roots are computed from that
  // closed form, independently of the printed cubic and of B, and both routes must reproduce them; near the
  // critical spin (f = 0.99, 1.01) the pair is still 0.13 apart in λ/ω, so QR's backward error stays ~1e-15.
  // With A = 1, C + C2 = 1.8, R = 1 the critical spin is ω* = 2/1.8.
  const double A = 1, Cs = 1.8, R = 1, w_crit = 2 * std::sqrt(A * R) / Cs;
  for (double f : {0.5, 0.9, 0.99, 1.01, 1.1, 2.0}) {
    FluidTopParams q;
    q.mu = 0;
    q.omega = f * w_crit;
    REQUIRE(q.A == A);
    REQUIRE(q.C + q.C2 == Cs);
    REQUIRE(q.R == R);
    const FluidTop top(q);
    CAPTURE(f);
    const double w = q.omega;
    const std::complex<double> root = std::sqrt(std::complex<double>(Cs * Cs * w * w - 4 * A * R));
    const Eigen::Vector3cd expected(0, (Cs * w - root) / (2 * A) / w - 1.0, (Cs * w + root) / (2 * A) / w - 1.0);
    for (const Eigen::Vector3cd& got : {top.cubic_roots(), top.eigen_roots()}) {
      Eigen::Vector3cd matched;  // the computed root nearest to each expected one
      for (int i = 0; i < 3; ++i) {
        Eigen::Index k;
        (got.array() - expected[i]).abs().minCoeff(&k);
        matched[i] = got[k];
      }
      CHECK_THAT(matched, IsApprox(expected, 1e-12));
    }
    CHECK(top.stable() == (top.sleeping_top_margin() >= 0));
    CHECK(top.stable() == (f > 1));
    CHECK_THAT(top.sleeping_top_margin(), WithinAbs(Cs * Cs * w * w - 4 * A * R, 1e-14));
  }
}

TEST_CASE("the real six-state model follows the modal solution e^{i lambda t}", "[models][fluid_top]") {
  // An unstable case: a complex root. z(t) = e^{iλt} v, integrated with DOP853 at rtol 1e-12 over t = 5.
  FluidTopParams q;
  q.omega = 0.6;
  const FluidTop top(q);
  REQUIRE_FALSE(top.stable());
  Eigen::ComplexEigenSolver<Eigen::Matrix3cd> es(top.B().cast<std::complex<double>>());
  int k = 0;
  for (int i = 0; i < 3; ++i)
    if (es.eigenvalues()[i].imag() < es.eigenvalues()[k].imag()) k = i;  // the growing one
  const std::complex<double> lam = es.eigenvalues()[k];
  const Eigen::Vector3cd v = es.eigenvectors().col(k);
  FluidTop::State x0;
  x0 << v.real(), v.imag();
  gyro::Dop853Options opt;
  opt.tolerances.rtol = 1e-12;
  opt.tolerances.atol = 1e-14;
  const double t = 5;
  const auto r = gyro::integrate_dop853(top, 0.0, x0, t, gyro::NoObserver{}, opt);
  const Eigen::Vector3cd z = std::exp(std::complex<double>(0, 1) * lam * t) * v;
  FluidTop::State exact;
  exact << z.real(), z.imag();
  // |r.x − exact| < 1e-9 |exact| in the 2-norm: entrywise 4e-10 |exact| (< 1e-9/√6) is at least as strict
  CHECK_THAT(r.x, IsApprox(exact, 4e-10 * exact.norm()));
  CHECK(exact.norm() > 1.5 * x0.norm());  // it grows: Im λ < 0 for the chosen root
}

TEST_CASE("no verdict from an overflowing cubic: the parameter is named", "[models][fluid_top][errors]") {
  FluidTopParams q;
  q.omega = 1e-100;  // R/omega^2 ~ 1e200: the discriminant's fourth powers overflow to inf - inf = NaN
  REQUIRE_THROWS_WITH(FluidTop(q), Catch::Contains("values whose cubic has a finite discriminant, got a discriminant of"));
  q.omega = 1e-200;  // R/omega^2 = inf: the coefficients themselves
  REQUIRE_THROWS_WITH(FluidTop(q), Catch::Contains("R/omega^2 = inf"));
  q = FluidTopParams{};
  q.A = 1e100;  // the moments alone overflow it
  REQUIRE_THROWS_WITH(FluidTop(q), Catch::Contains("values whose cubic has a finite discriminant"));
  q = FluidTopParams{};
  REQUIRE_NOTHROW(FluidTop(q));
  REQUIRE(std::isfinite(FluidTop(q).discriminant()));
}
