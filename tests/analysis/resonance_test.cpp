#include "gyro/analysis/resonance.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iterator>
#include <string_view>
#include <vector>

using Catch::Matchers::WithinAbs;
using gyro::GridAxis;
using gyro::GyrocompassParams;
using gyro::Stability;

namespace {

// ν = 0.3, p = 0.8 (g = 1): resonances at ω = 2ν/k, 2p/k, (ν+p)/k, (p−ν)/k, well separated near the ones used.
const GyrocompassParams<double> kBase{1.0, 0.3, 0.8, 0.1, 1.0};
constexpr double kXtol = 1e-10;  // bisection tolerance on ω (edges far sharper than the widths measured)

/// The single tongue in ω ∈ [center(1 − rel), center(1 + rel)] at this μ (REQUIREs exactly one).
gyro::UnstableInterval tongue_near(double center, double rel, double mu, int n = 200) {
  auto q = kBase;
  q.mu = mu;
  const auto t = gyro::tongues_in_omega(q, GridAxis{center * (1 - rel), center * (1 + rel), n}, kXtol);
  REQUIRE(t.size() == 1);
  return t[0];
}

/// The largest max|λ| − 1 over a fine ω scan around `center`.
double max_growth_near(double center, double rel, double mu, int n) {
  auto q = kBase;
  q.mu = mu;
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    q.omega = GridAxis{center * (1 - rel), center * (1 + rel), n}[i];
    const auto pt = gyro::gyrocompass_stability(q);
    CHECK(pt.stability == Stability::stable);
    worst = std::max(worst, pt.max_abs_multiplier - 1);
  }
  return worst;
}

/// The averaged slow mode for p ≫ ω: x1″ + (ν² − μ²ω² sin²ωt) x1 = 0 (period 2π/ω taken as the full period).
struct SlowMode {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  double nu, mu, omega;
  Eigen::Matrix2d A(double t) const {
    const double f = mu * omega * std::sin(omega * t);
    Eigen::Matrix2d a;
    a << 0, 1, -(nu * nu - f * f), 0;
    return a;
  }
  double period() const { return 2 * 3.14159265358979323846 / omega; }
  void rhs(double t, const State& x, State& dx) const { dx = A(t) * x; }
};

}  // namespace

TEST_CASE("the combination tongue (nu+p)/omega = 1 is a complex quadruplet of width O(mu)", "[analysis][resonance]") {
  const double c = kBase.nu + kBase.p;
  const auto t1 = tongue_near(c, 0.15, 0.05), t2 = tongue_near(c, 0.15, 0.1);
  CHECK(t1.kind == Stability::complex_quadruplet);
  CHECK(t2.kind == Stability::complex_quadruplet);
  CHECK(t1.lo < c * 1.01);  // around the predicted ω (shift O(μ²))
  CHECK(t1.hi > c * 0.99);
  // width = c1 μ + c3 μ³: the ratio for μ → 2μ is 2 up to O(μ²) ≈ 1 %
  CHECK_THAT(t2.width() / t1.width(), WithinAbs(2, 0.1));
}

TEST_CASE("the parametric tongues p/omega = 1 and nu/omega = 1 (even k of (4.4)-(4.5)) have width O(mu^2)",
          "[analysis][resonance]") {
  for (double c : {kBase.p, kBase.nu}) {
    CAPTURE(c);
    const auto t1 = tongue_near(c, 0.03, 0.05), t2 = tongue_near(c, 0.03, 0.1);
    CHECK(t1.kind == Stability::real_pair);
    CHECK(t2.kind == Stability::real_pair);
    // width = c2 μ² + c4 μ⁴: ratio 4 up to O(μ²)
    CHECK_THAT(t2.width() / t1.width(), WithinAbs(4, 0.4));
  }
}

TEST_CASE("odd k of (4.4)-(4.5), even k of the sum and the difference resonances do not destabilise",
          "[analysis][resonance]") {
  // μ = 0.1 and 0.3, 121 points within ±2 % of each predicted ω (the O(μ) and O(μ²) tongues above are wider than
  // the spacing 0.03 %): all stable, multipliers on the circle to the integration accuracy.
  constexpr double kOnCircle = 1e-9;
  const double nu = kBase.nu, p = kBase.p;
  for (double mu : {0.1, 0.3}) {  // the symmetry argument holds to all orders: also at μ = 0.3
    CAPTURE(mu);
    CHECK(max_growth_near(2 * p / 1, 0.02, mu, 121) < kOnCircle);     // (4.4) k = 1
    CHECK(max_growth_near(2 * p / 3, 0.02, mu, 121) < kOnCircle);     // (4.4) k = 3
    CHECK(max_growth_near(2 * nu / 1, 0.02, mu, 121) < kOnCircle);    // (4.5) k = 1
    CHECK(max_growth_near((nu + p) / 2, 0.02, mu, 121) < kOnCircle);  // sum, k = 2
    CHECK(max_growth_near(p - nu, 0.02, mu, 121) < kOnCircle);        // difference, k = 1
  }
}

TEST_CASE("a point where (4.1) says stable and the multipliers say unstable", "[analysis][resonance][criterion]") {
  auto q = kBase;
  q.omega = kBase.nu + kBase.p;  // inside the combination tongue
  const auto pt = gyro::gyrocompass_stability(q);
  CHECK(pt.criterion_41);  // |Re λ| < 1 for all four
  CHECK(pt.stability == Stability::complex_quadruplet);
  CHECK(pt.max_abs_multiplier > 1.001);  // growth far above the integration error
  for (int i = 0; i < 4; ++i) CHECK(std::abs(pt.multipliers[i].imag()) > 0.1);  // none real
  // at the parametric tongue (4.1) does notice: a real multiplier beyond −1 or 1
  q.omega = tongue_near(kBase.p, 0.03, 0.1).center();  // the tongue is shifted O(μ²) off ω = p
  const auto pr = gyro::gyrocompass_stability(q);
  CHECK(pr.stability == Stability::real_pair);
  CHECK_FALSE(pr.criterion_41);
}

TEST_CASE("the candidate list marks the destabilising resonances", "[analysis][resonance]") {
  const auto c = gyro::resonance_candidates(0.3, 0.8, 0.25, 2, 4);
  // the destabilising ones: (family, k) and the ω each must have
  struct Expected {
    std::string_view family;
    int k;
    double omega;
  };
  const Expected expected[] = {
      {"(nu+p)/w=k", 1, 1.1},     {"(4.4) p/w=k/2", 2, 0.8}, {"(4.4) p/w=k/2", 4, 0.4},
      {"(4.5) nu/w=k/2", 2, 0.3}, {"(nu+p)/w=k", 3, 1.1 / 3},
  };
  int yes = 0;
  for (const auto& r : c)
    if (r.destabilises) {
      ++yes;
      CAPTURE(r.family, r.k, r.omega);
      const auto e = std::find_if(std::begin(expected), std::end(expected),
                                  [&](const Expected& x) { return x.family == r.family && x.k == r.k; });
      const bool listed = e != std::end(expected);
      CHECK(listed);
      if (listed) CHECK_THAT(r.omega, WithinAbs(e->omega, 1e-15));
    }
  CHECK(yes == 5);
}

TEST_CASE("a scan over omega finds exactly the predicted first-order tongues", "[analysis][resonance]") {
  // μ = 0.1 over ω ∈ [0.7, 1.7] at spacing 0.0025: the sum k = 1 (1.1) and p/ω = 1 (0.8) tongues; nothing at the
  // odd-k point 1.6, the even sum point 0.55 lies outside.
  const auto t = gyro::tongues_in_omega(kBase, GridAxis{0.7, 1.7, 401}, kXtol);
  REQUIRE(t.size() == 2);
  CHECK(t[0].kind == Stability::real_pair);
  CHECK_THAT(t[0].center(), WithinAbs(0.8, 0.02));
  CHECK(t[1].kind == Stability::complex_quadruplet);
  CHECK_THAT(t[1].center(), WithinAbs(1.1, 0.02));
}

TEST_CASE("the stability chart agrees with single-point analyses on several threads", "[analysis][resonance][chart]") {
  const GridAxis om{0.7, 1.3, 13}, mu{0.0, 0.2, 5};
  const auto chart = gyro::stability_chart(kBase, om, mu, 2);
  REQUIRE(chart.size() == 65u);
  for (int k : {0, 7, 20, 33, 64}) {
    auto q = kBase;
    q.omega = om[k % 13];
    q.mu = mu[k / 13];
    const auto pt = gyro::gyrocompass_stability(q);
    CHECK(chart[std::size_t(k)].params.omega == q.omega);
    CHECK(chart[std::size_t(k)].params.mu == q.mu);
    CHECK(chart[std::size_t(k)].max_abs_multiplier == pt.max_abs_multiplier);  // deterministic
    CHECK(chart[std::size_t(k)].stability == pt.stability);
  }
  // μ = 0 row: all stable
  for (int i = 0; i < 13; ++i) CHECK(chart[std::size_t(i)].stability == Stability::stable);
}

TEST_CASE("a failing point is an outcome of its own and the others are computed", "[analysis][resonance][errors]") {
  std::vector<gyro::GyrocompassParams<double>> pts(3, kBase);
  pts[0].omega = 0.9, pts[1].omega = -1, pts[2].omega = 1.1;  // omega <= 0: Gyrocompass refuses the middle point
  const auto out = gyro::stability_outcomes(pts, 2);
  REQUIRE(out.size() == 3u);
  for (std::size_t k : {0u, 2u}) {
    REQUIRE_FALSE(out[k].error);
    CHECK(out[k].point.max_abs_multiplier == gyro::gyrocompass_stability(pts[k]).max_abs_multiplier);  // same run
  }
  REQUIRE(out[1].error);
  CHECK(out[1].point.params.omega == -1);
  CHECK_THROWS_AS(std::rethrow_exception(out[1].error), gyro::InvalidParameter);
  // stability_points stops and rethrows it
  CHECK_THROWS_WITH(gyro::stability_points(pts, 2), "omega: expected a finite value > 0, got -1");
}

TEST_CASE("bad chart and scan input is rejected with named errors", "[analysis][resonance][errors]") {
  CHECK_THROWS_WITH(gyro::stability_chart(kBase, GridAxis{1, 0.5, 10}, GridAxis{0, 0.1, 2}),
                    "omega hi: expected hi > lo = 1, got 0.5");
  CHECK_THROWS_WITH(gyro::stability_chart(kBase, GridAxis{0, 1, 10}, GridAxis{0, 0.1, 2}),
                    "omega lo: expected a finite value > 0, got 0");
  CHECK_THROWS_WITH(gyro::stability_chart(kBase, GridAxis{0.5, 1, 0}, GridAxis{0, 0.1, 2}),
                    "omega n: expected an integer >= 1, got 0");
  auto q = kBase;
  q.p = -1;
  CHECK_THROWS_WITH(gyro::stability_chart(q, GridAxis{0.5, 1, 3}, GridAxis{0, 0.1, 2}),
                    "p: expected a finite value > 0, got -1");
  CHECK_THROWS_WITH(gyro::tongues_in_omega(kBase, GridAxis{0.5, 1, 3}, 0), "xtol: expected a finite value > 0, got 0");
}

TEST_CASE("for p >> omega the slow mode obeys a Mathieu equation with stiffness nu^2 - mu^2 omega^2 sin^2",
          "[analysis][resonance][example]") {
  // Eliminating the fast (x3, x4) mode: g x3 + f x1 ≈ 0, so x2′ = −ν²x1/g − f x3 ≈ −(ν² − f²) x1/g and
  // x1″ + (ν² − f²) x1 = 0, f = μω sin ωt. At the paper's example (ν/ω = 0.0474, μ = 0.0971) the mean stiffness
  // ν² − μ²ω²/2 < 0: the compass is unstable for every p ≫ ω. The averaging error is O((ω/p)²): it must fall
  // ~4× when p doubles.
  auto q = gyro::Gyrocompass<double>::params_of(gyro::GyrocompassPhysical{});
  const double slow = gyro::floquet(SlowMode{q.nu, q.mu, q.omega}).max_abs_multiplier;
  CHECK(slow > 1.3);  // ≈ exp(2π √(μ²/2 − (ν/ω)²)) = 1.37
  std::vector<double> multiplier, err;
  for (double r : {10.0, 20.0, 40.0}) {
    q.p = r * q.omega;
    const auto pt = gyro::gyrocompass_stability(q);
    CHECK(pt.stability == Stability::real_pair);
    multiplier.push_back(pt.max_abs_multiplier);
    err.push_back(std::abs(pt.max_abs_multiplier - slow));
  }
  CHECK_THAT(multiplier[2], WithinAbs(slow, 2e-3));
  CHECK(err[0] / err[1] > 3);
  CHECK(err[1] / err[2] > 3);
}
