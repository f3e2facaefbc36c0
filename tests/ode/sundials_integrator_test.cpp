// CvodeIntegrator and ArkodeIntegrator: what only the SUNDIALS integrators do (their solver memory lives across
// calls); the promises all three integrators share are in integrator_conformance_test.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/solve.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::testing::IsApprox;

namespace {

using Osc = gyro::testing::HarmonicOscillator<>;

template <class Options>
Options tight() {
  Options o;
  o.tolerances = {1e-10, 1e-12, {}};
  return o;
}

}  // namespace

TEMPLATE_TEST_CASE("a SUNDIALS integrator creates its solver memory once, whatever the number of calls",
                   "[ode][sundials][integrator]", gyro::CvodeOptions, gyro::ArkodeOptions) {
  // 10^4 advance_to calls, then a second run after reset: one CVodeCreate / ERKStepCreate for all of them
  gyro::detail::SundialsIntegrator<Osc, TestType> a(Osc{}, tight<TestType>()), b(Osc{}, tight<TestType>());
  for (auto* in : {&a, &b}) {
    in->reset(0.0, Osc::State(1, 0));
    in->set_stop_time(20.0);
  }
  Osc::State x;
  for (int k = 1; k <= 10000; ++k) x = a.advance_to(k * 0.002);
  const auto y = b.advance_to(20.0);
  CHECK(a.time() == 20.0);
  CHECK(x == a.state());
  CHECK(a.state() == y);
  CHECK(a.stats().steps == b.stats().steps);
  CHECK(a.memory_creations() == 1);
  // global error ~ K rtol t with K of order 1..10 for these methods (the driver suite's bounds)
  CHECK_THAT(y, IsApprox(Osc{}.exact(20.0, Osc::State(1, 0)), 2e-8));
  a.reset(0.0, Osc::State(0, 1));
  a.set_stop_time(1.0);
  CHECK_THAT(a.advance_to(1.0), IsApprox(Osc{}.exact(1.0, Osc::State(0, 1)), 1e-8));
  CHECK(a.memory_creations() == 1);
  CHECK(a.stats().steps < b.stats().steps);  // statistics start afresh with reset
}

