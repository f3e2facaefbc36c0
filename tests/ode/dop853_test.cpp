#include "gyro/ode/dop853.hpp"

// What only DOP853 does: its fixed-step and dense-output orders, long double models, event subdivisions.
// The checks every driver shares (accuracy against tolerance, output schedules, events, stops, errors,
// option checks) are in driver_conformance_test.cpp.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::WithinAbs;
using gyro::Dop853Options;
using gyro::integrate_dop853;
using gyro::testing::HarmonicOscillator;
using gyro::testing::IsApprox;

namespace {

template <class S>
S fixed_step_error(S h, S t_end = 10) {
  HarmonicOscillator<S> osc;
  const typename HarmonicOscillator<S>::State x0(1, 0);
  Dop853Options opt;
  opt.fixed_step = static_cast<double>(h);
  auto r = integrate_dop853(osc, S(0), x0, t_end, gyro::NoObserver{}, opt);
  return (r.x - osc.exact(t_end, x0)).template lpNorm<Eigen::Infinity>();
}

}  // namespace

TEST_CASE("DOP853 converges at order 8 with a fixed step", "[ode][dop853]") {
  // Global error ~ C h^8: halving h divides it by 2^8 = 256. Steps 0.4 -> 0.2 keep the error far above
  // double round-off (1e-9 .. 1e-12), so the measured order is the method's.
  const double e1 = fixed_step_error(0.4), e2 = fixed_step_error(0.2);
  CHECK_THAT(std::log2(e1 / e2), WithinAbs(8, 0.4));  // measured 8.06
}

TEST_CASE("DOP853's dense output is accurate between steps to the method's order", "[ode][dop853]") {
  // Uniform output at dt = 0.05 with fixed steps 0.4 and 0.2: the interpolant (local order 7, global
  // error of the states h^8) must keep the order near 8 at off-step times too.
  const auto max_dense_error = [](double h) {
    HarmonicOscillator<double> osc;
    const HarmonicOscillator<double>::State x0(1, 0.5);
    Dop853Options opt;
    opt.fixed_step = h;
    opt.output = gyro::OutputSchedule::uniform(0.05);
    double worst = 0;
    integrate_dop853(
        osc, 0.0, x0, 10.0,
        [&](double t, const auto& x) {
          worst = std::max(worst, (x - osc.exact(t, x0)).template lpNorm<Eigen::Infinity>());
        },
        opt);
    return worst;
  };
  CHECK_THAT(std::log2(max_dense_error(0.4) / max_dense_error(0.2)), WithinAbs(8, 0.8));  // measured 8.15
}

TEST_CASE("DOP853 integrates long double models beyond double precision", "[ode][dop853][long double]") {
  HarmonicOscillator<long double> osc;
  const HarmonicOscillator<long double>::State x0(1, 0);
  Dop853Options opt;
  opt.tolerances.rtol = 1e-17;
  opt.tolerances.atol = 1e-19;
  auto r = integrate_dop853(osc, 0.0L, x0, 20.0L, gyro::NoObserver{}, opt);
  // double's epsilon is 2.2e-16: an error this small needs the long double path end to end
  CHECK_THAT(r.x, IsApprox(osc.exact(20.0L, x0), 2e-16L));
}

TEST_CASE("DOP853 checks g on event_subdivisions parts of each step to find crossings closer than a step",
          "[ode][dop853][events]") {
  // x = cos(t + pi/3) exceeds 0.999 on |t + pi/3 - 2k pi| < acos(0.999) = 0.045: two crossings 0.09 apart
  // around t = 2k pi - pi/3 (k = 1, 2, 3), inside steps of ~0.5 (37 steps over [0, 20] at the default
  // tolerances). Comparing the
  // signs of g at the step ends only (1 part) misses both crossings of each pair; 2 parts and more (the
  // default is 4) find all six.
  const HarmonicOscillator<double> osc;
  const auto model = gyro::with_events<1>(osc, [](double, const auto& x, auto& g) { g[0] = x[0] - 0.999; }, {0});
  const HarmonicOscillator<double>::State x0(0.5, -std::sqrt(0.75));
  const auto count_events = [&](int subdivisions) {
    Dop853Options opt;
    opt.event_subdivisions = subdivisions;
    long n = 0;
    integrate_dop853(model, 0.0, x0, 20.0, gyro::observe([](double, const auto&) {}, [&](const auto&) { ++n; }), opt);
    return n;
  };
  CHECK(count_events(1) == 0);
  CHECK(count_events(2) == 6);
  CHECK(count_events(Dop853Options{}.event_subdivisions) == 6);
  CHECK(count_events(Dop853Options::kMaxEventSubdivisions) == 6);
}

TEST_CASE("DOP853 rejects event subdivisions outside 1..16 by name", "[ode][dop853][errors]") {
  for (int bad : {0, Dop853Options::kMaxEventSubdivisions + 1}) {
    Dop853Options opt;
    opt.event_subdivisions = bad;
    REQUIRE_THROWS_WITH(integrate_dop853(HarmonicOscillator<double>{}, 0.0, HarmonicOscillator<double>::State(1, 0),
                                         1.0, gyro::NoObserver{}, opt),
                        "event_subdivisions: expected 1..16, got " + std::to_string(bad));
  }
}
