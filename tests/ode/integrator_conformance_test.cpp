// The resumable integrators' shared promises, over Dop853Integrator, CvodeIntegrator and ArkodeIntegrator:
// many advance_to calls take the steps of one, the stop time is never passed and can be moved on, set_state
// restarts after an input jump, a model's inputs change through set_inputs, save/restore mid-run continues bit
// for bit, events come per step in time order, bad calls are refused by name. What only one of them does is in
// dop853_integrator_test (save/restore byte layout, agreement with integrate_dop853) and
// sundials_integrator_test (the solver memory created once).
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>

#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/solve.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::testing::IsApprox;

namespace {

using Osc = gyro::testing::HarmonicOscillator<>;

/// Each integrator with rtol 1e-10, atol 1e-12, and its event-location accuracy: DOP853 locates on its
/// 7th-order dense output (~ the solution's error), CVODE on its Nordsieck interpolant of the current order,
/// ERKStep on an interpolant of degree <= 5, far below the table's order (~1e-6 at this tolerance).
template <template <class> class I, class Options>
struct Traits {
  template <class M>
  using Integrator = I<M>;
  static Options options() {
    Options o;
    o.tolerances = {1e-10, 1e-12, {}};
    return o;
  }
};
// (the event tolerance is a member, not a template argument: clang 14 has no floating-point ones)
struct Dop853 : Traits<gyro::Dop853Integrator, gyro::Dop853Options> {
  static constexpr double kEventTolerance = 1e-8;
};
struct Cvode : Traits<gyro::CvodeIntegrator, gyro::CvodeOptions> {
  static constexpr double kEventTolerance = 1e-8;
};
struct Arkode : Traits<gyro::ArkodeIntegrator, gyro::ArkodeOptions> {
  static constexpr double kEventTolerance = 1e-6;
};

// global error of these methods on the non-damping oscillator ~ K rtol t with K of order 1..10 (the driver
// conformance suite's bounds): 2e-8 covers t <= 20 at rtol 1e-10
constexpr double kGlobal = 2e-8;

/// x'' = -x + u with a constant force u set by the simulator: an OdeModel with inputs. From (x, v) at t_u with
/// u constant the solution is u + (x - u) cos(t - t_u) + v sin(t - t_u).
struct ForcedOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  struct Inputs {
    double u = 0;
  };
  Inputs in;
  void rhs(double, const State& x, State& dx) const { dx << x[1], in.u - x[0]; }
  const Inputs& inputs() const { return in; }
  void set_inputs(const Inputs& v) { in = v; }
  static State exact(double dt, const State& x, double u) {
    return State(u + (x[0] - u) * std::cos(dt) + x[1] * std::sin(dt), -(x[0] - u) * std::sin(dt) + x[1] * std::cos(dt));
  }
};
static_assert(gyro::HasInputs<ForcedOscillator>);

}  // namespace

TEMPLATE_TEST_CASE("many advance_to calls take the steps of one", "[ode][integrator]", Dop853, Cvode, Arkode) {
  typename TestType::template Integrator<Osc> a(Osc{}, TestType::options()), b(Osc{}, TestType::options());
  for (auto* in : {&a, &b}) {
    in->reset(0.0, Osc::State(1, 0));
    in->set_stop_time(20.0);
  }
  Osc::State x;
  for (int k = 1; k <= 10000; ++k) x = a.advance_to(k * 0.002);
  const auto y = b.advance_to(20.0);
  CHECK(a.time() == 20.0);
  CHECK(x == a.state());
  CHECK(a.state() == y);  // the output times only read the interpolant: the same steps, bit for bit
  CHECK(a.stats().steps == b.stats().steps);
  CHECK_THAT(y, IsApprox(Osc{}.exact(20.0, Osc::State(1, 0)), kGlobal));
}

TEMPLATE_TEST_CASE("step never passes the stop time, and a later stop time continues the run", "[ode][integrator]",
                   Dop853, Cvode, Arkode) {
  typename TestType::template Integrator<Osc> in(Osc{}, TestType::options());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  while (in.step()) CHECK(in.time() <= 1.0);
  CHECK(in.time() == 1.0);
  CHECK_FALSE(in.step());
  in.set_stop_time(10.0);
  CHECK_THAT(in.advance_to(10.0), IsApprox(Osc{}.exact(10.0, Osc::State(1, 0)), kGlobal));
}

TEMPLATE_TEST_CASE("set_state after an input jump restarts at the new state", "[ode][integrator]", Dop853, Cvode,
                   Arkode) {
  // the oscillator's velocity jumps at t = 1 (an impulse): from there the run follows the exact solution of the
  // new initial value, and the counters go on
  typename TestType::template Integrator<Osc> in(Osc{}, TestType::options());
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
  CHECK_THAT(after, IsApprox(Osc{}.exact(5.0, exact_1), kGlobal));
  CHECK(in.stats().steps > steps_before);
}

TEMPLATE_TEST_CASE("set_inputs changes a model's inputs at time() and restarts there", "[ode][integrator]", Dop853,
                   Cvode, Arkode) {
  const auto model = std::make_shared<const ForcedOscillator>();
  typename TestType::template Integrator<ForcedOscillator> in(model, TestType::options());
  in.reset(0.0, ForcedOscillator::State(1, 0));
  in.set_stop_time(2.0);
  const auto x2 = in.advance_to(2.0);
  in.set_inputs({0.7});
  CHECK(in.model().inputs().u == 0.7);
  CHECK(model->inputs().u == 0);  // the caller's shared model is not changed under its feet
  in.set_stop_time(7.0);
  CHECK_THAT(in.advance_to(7.0), IsApprox(ForcedOscillator::exact(5.0, x2, 0.7), kGlobal));
  CHECK_THAT(x2, IsApprox(ForcedOscillator::exact(2.0, ForcedOscillator::State(1, 0), 0), kGlobal));
}

TEMPLATE_TEST_CASE("save and restore mid-run continue bit for bit, inputs included", "[ode][integrator]", Dop853,
                   Cvode, Arkode) {
  // a run with stop times, a state jump and an input change before the save; the copy is restored into an
  // integrator that has run something else, and both go on with the same calls
  using In = typename TestType::template Integrator<ForcedOscillator>;
  In a(ForcedOscillator{}, TestType::options());
  a.reset(0.0, ForcedOscillator::State(1, 0));
  a.set_stop_time(1.5);
  (void)a.advance_to(1.5);
  ForcedOscillator::State x = a.state();
  x[1] += 0.25;
  a.set_state(x);
  a.set_inputs({-0.4});
  a.set_stop_time(50.0);
  for (int k = 1; k <= 40; ++k) (void)a.advance_to(1.5 + 0.1 * k);
  const auto bytes = a.save();
  In b(ForcedOscillator{{3.0}}, TestType::options());
  b.reset(0.0, ForcedOscillator::State(0, 1));
  b.set_stop_time(9.0);
  (void)b.advance_to(9.0);
  b.restore(bytes);
  CHECK(b.time() == a.time());
  CHECK(b.state() == a.state());
  CHECK(b.model().inputs().u == -0.4);
  for (double t : {8.0, 20.0, 50.0}) CHECK(b.advance_to(t) == a.advance_to(t));
  CHECK(b.stats().steps == a.stats().steps);
  CHECK(b.stats().rhs_evals == a.stats().rhs_evals);
  auto cut = bytes;
  cut.resize(cut.size() / 2);
  CHECK_THROWS_WITH(b.restore(cut), Contains("saved state"));
  CHECK(b.state() == a.state());  // a failed restore changes nothing
}

TEMPLATE_TEST_CASE("an integrator owns its model and reports each step's events in time order", "[ode][integrator]",
                   Dop853, Cvode, Arkode) {
  // built from temporaries (the model and with_events' wrapper): no dangling reference. Zeros of x and of v of
  // the oscillator at w = 3: crossings every pi/6, the two kinds interleaved.
  const auto make = [] {
    return gyro::with_events<2>(Osc{3.0}, [](double, const Osc::State& x, Eigen::Vector2d& g) { g << x[0], x[1]; },
                                {0, 0});
  };
  using Model = decltype(make());
  typename TestType::template Integrator<Model> in(make(), TestType::options());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(10.0);
  long events = 0;
  double last = -1;
  while (in.step())
    for (const auto& e : in.events()) {
      CHECK(e.t > last);
      CHECK(e.t <= in.time());
      CHECK(e.t >= in.previous_time());
      CHECK_THAT(e.t, WithinAbs(std::round(e.t * 6 / M_PI) * M_PI / 6, TestType::kEventTolerance));
      last = e.t;
      ++events;
    }
  CHECK(events == static_cast<long>(10.0 / (M_PI / 6)));  // 19 crossings in (0, 10]
  CHECK(in.stats().events == events);
  long expected = 0;  // the same events as the run-to-end driver of the same options
  gyro::integrate(in.model(), 0.0, Osc::State(1, 0), 10.0,
                  gyro::observe([](double, const auto&) {}, [&](const auto&) { ++expected; }), TestType::options());
  CHECK(events == expected);
}

TEMPLATE_TEST_CASE("an integrator refuses bad calls by name", "[ode][integrator][errors]", Dop853, Cvode, Arkode) {
  using In = typename TestType::template Integrator<Osc>;
  In in(Osc{}, TestType::options());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  (void)in.advance_to(1.0);
  CHECK_THROWS_WITH(in.advance_to(2.0), Contains("t: expected a time in"));
  CHECK_THROWS_WITH(in.set_stop_time(0.5), Contains("stop time: expected a time >= the current time"));
  CHECK_THROWS_WITH(in.reset(0.0, Osc::State(std::nan(""), 0)), Contains("x0[0]"));
  CHECK_THROWS_WITH(In(std::shared_ptr<const Osc>(), TestType::options()), Contains("model"));
  auto bad = TestType::options();
  bad.tolerances.rtol = -1;
  CHECK_THROWS_WITH(In(Osc{}, bad), Contains("rtol"));
}
