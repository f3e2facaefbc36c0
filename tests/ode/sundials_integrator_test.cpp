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
  gyro::detail::SundialsIntegrator<Osc, TestType> in(Osc{}, tight<TestType>());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(20.0);
  for (int k = 1; k <= 10000; ++k) (void)in.advance_to(k * 0.002);
  const long steps = in.stats().steps;
  CHECK(in.memory_creations() == 1);
  in.reset(0.0, Osc::State(0, 1));
  in.set_stop_time(1.0);
  // a second run in the same memory: right (global error ~ K rtol t, K of order 1..10) and counted afresh
  CHECK_THAT(in.advance_to(1.0), IsApprox(Osc{}.exact(1.0, Osc::State(0, 1)), 1e-8));
  CHECK(in.memory_creations() == 1);
  CHECK(in.stats().steps < steps);
}

