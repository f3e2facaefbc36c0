// CvodeIntegrator and ArkodeIntegrator: the SUNDIALS solvers as resumable integrators whose memory lives
// across calls.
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

TEMPLATE_TEST_CASE("a SUNDIALS integrator advanced in many calls takes the steps of one call",
                   "[ode][sundials][integrator]", gyro::CvodeOptions, gyro::ArkodeOptions) {
  // advance_to only reads the interpolant between steps, so 10^4 calls take the same one-step calls as one;
  // the solver memory is created once for all of them, and once for a second run after reset.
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

TEMPLATE_TEST_CASE("a SUNDIALS integrator restarts after an input jump", "[ode][sundials][integrator]",
                   gyro::CvodeOptions, gyro::ArkodeOptions) {
  gyro::detail::SundialsIntegrator<Osc, TestType> in(Osc{}, tight<TestType>());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  (void)in.advance_to(1.0);
  const long steps_before = in.stats().steps;
  Osc::State x = in.state();
  x[1] += 0.5;
  in.set_state(x);
  CHECK(in.state() == x);
  in.set_stop_time(6.0);
  const auto after = in.advance_to(6.0);
  Osc::State exact_1 = Osc{}.exact(1.0, Osc::State(1, 0));
  exact_1[1] += 0.5;
  CHECK_THAT(after, IsApprox(Osc{}.exact(5.0, exact_1), 2e-8));  // ~ K rtol t, t = 6
  CHECK(in.stats().steps > steps_before);  // counted across the restart
  CHECK(in.memory_creations() == 1);
}

TEMPLATE_TEST_CASE("a SUNDIALS integrator reports the events of each step in time order",
                   "[ode][sundials][integrator]", gyro::CvodeOptions, gyro::ArkodeOptions) {
  // zeros of x and v of the oscillator at w = 3: crossings every pi/6
  const auto model =
      gyro::with_events<2>(Osc{3.0}, [](double, const Osc::State& x, Eigen::Vector2d& g) { g << x[0], x[1]; }, {0, 0});
  gyro::detail::SundialsIntegrator<decltype(model), TestType> in(model, tight<TestType>());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(10.0);
  long events = 0;
  double last = -1;
  while (in.step())
    for (const auto& e : in.events()) {
      CHECK(e.t > last);
      CHECK(e.t <= in.time());
      // located on the interpolant: ARKODE's is of degree <= 5, far below the table's order (1e-6 at rtol 1e-10)
      CHECK_THAT(e.t, WithinAbs(std::round(e.t * 6 / M_PI) * M_PI / 6, 1e-6));
      last = e.t;
      ++events;
    }
  CHECK(events == static_cast<long>(10.0 / (M_PI / 6)));
  CHECK(in.stats().events == events);
}

TEMPLATE_TEST_CASE("a SUNDIALS integrator refuses bad calls by name", "[ode][sundials][integrator][errors]",
                   gyro::CvodeOptions, gyro::ArkodeOptions) {
  gyro::detail::SundialsIntegrator<Osc, TestType> in(Osc{}, tight<TestType>());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  (void)in.advance_to(1.0);
  CHECK_FALSE(in.step());
  CHECK_THROWS_WITH(in.advance_to(2.0), Contains("t: expected a time in"));
  CHECK_THROWS_WITH(in.set_stop_time(0.5), Contains("stop time: expected a time >= the current time"));
  CHECK_THROWS_WITH(in.reset(0.0, Osc::State(std::nan(""), 0)), Contains("x0[0]"));
  CHECK_THROWS_WITH((gyro::detail::SundialsIntegrator<Osc, TestType>(std::shared_ptr<const Osc>(), tight<TestType>())),
                    Contains("model"));
}
