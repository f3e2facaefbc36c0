// Dop853Integrator: DOP853 as a resumable integrator that a simulator steps on its own clock.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/dop853.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using gyro::testing::IsApprox;

namespace {

using Osc = gyro::testing::HarmonicOscillator<>;
using Gyro = gyro::CardanGyro<double>;

gyro::Dop853Options tight() {
  gyro::Dop853Options o;
  o.tolerances = {1e-10, 1e-12, {}};
  return o;
}

// the released Cardan gyro (fast nutation, slow precession) over a few hundred nutation cycles
const Gyro kGyro(gyro::CardanParameters{.omega = 1.0, .Omega = 1e3});
const Gyro::State kX0 = gyro::CardanInitial::released(0.3, 0.2).state(kGyro);

}  // namespace

TEST_CASE("many advance_to calls give the same numbers as one integrate_dop853 run", "[ode][dop853][integrator]") {
  // The output times only read the dense output, so the steps are those of one run to t_end: bit for bit.
  const double t_end = 2.0, dt = 0.01;
  gyro::Dop853Options o = tight();
  o.output = gyro::OutputSchedule::uniform(dt);
  std::vector<Gyro::State> expected;
  const auto ref = gyro::integrate_dop853(kGyro, 0.0, kX0, t_end, [&](double, const Gyro::State& x) { expected.push_back(x); }, o);

  gyro::Dop853Integrator<Gyro> in(kGyro, tight());
  in.reset(0.0, kX0);
  in.set_stop_time(t_end);
  std::vector<Gyro::State> got{in.state()};
  for (int k = 1; k * dt < t_end; ++k) got.push_back(in.advance_to(k * dt));
  got.push_back(in.advance_to(t_end));
  REQUIRE(got.size() == expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) REQUIRE(got[k] == expected[k]);
  CHECK(in.time() == t_end);
  CHECK(in.stats().steps == ref.stats.steps);
  CHECK(in.stats().rhs_evals > ref.stats.steps * 12);  // dense output counted too
}

TEST_CASE("advance_to one point at a time equals one advance_to to the end", "[ode][dop853][integrator]") {
  gyro::Dop853Integrator<Gyro> a(kGyro, tight()), b(kGyro, tight());
  for (auto* in : {&a, &b}) {
    in->reset(0.0, kX0);
    in->set_stop_time(3.0);
  }
  for (int k = 1; k <= 600; ++k) (void)a.advance_to(k * 0.005);
  const auto xb = b.advance_to(3.0);
  CHECK(a.state() == xb);
  CHECK(a.stats().steps == b.stats().steps);
}

TEST_CASE("step never passes the stop time and a later stop time continues the run", "[ode][dop853][integrator]") {
  gyro::Dop853Integrator<Osc> in(Osc{}, tight());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  long steps = 0;
  while (in.step()) {
    CHECK(in.time() <= 1.0);
    ++steps;
  }
  CHECK(in.time() == 1.0);
  CHECK_FALSE(in.step());  // at the stop time: nothing to do
  CHECK(in.step_size() > 0);
  in.set_stop_time(10.0);
  const auto x = in.advance_to(10.0);
  // global error ~ 10 rtol over 10 time units of a non-damping oscillator (as the driver suite's bound)
  CHECK_THAT(x, IsApprox(Osc{}.exact(10.0, Osc::State(1, 0)), 1e-8));
  CHECK_THROWS_WITH(in.set_stop_time(5.0), Contains("stop time: expected a time >= the current time"));
  CHECK_THROWS_WITH(in.advance_to(11.0), Contains("t: expected a time in"));
}

TEST_CASE("save and restore continue bit for bit", "[ode][dop853][integrator]") {
  gyro::Dop853Integrator<Gyro> in(kGyro, tight());
  in.reset(0.0, kX0);
  in.set_stop_time(4.0);
  const auto x_mid = in.advance_to(1.234);
  const auto bytes = in.save();
  const auto straight = in.advance_to(4.0);
  const auto steps = in.stats().steps;

  gyro::Dop853Integrator<Gyro> other(kGyro, tight());
  other.reset(0.0, Gyro::State::Zero());
  other.restore(bytes);
  CHECK(other.dense(1.234) == x_mid);  // the last step's dense output came along
  CHECK(other.advance_to(4.0) == straight);
  CHECK(other.stats().steps == steps);

  auto bad = bytes;
  bad[0] = 'x';
  CHECK_THROWS_WITH(other.restore(bad), Contains("saved state"));
  bad = bytes;
  bad.pop_back();
  CHECK_THROWS_WITH(other.restore(bad), Contains("truncated"));
  gyro::Dop853Integrator<Osc> osc(Osc{}, tight());
  CHECK_THROWS_WITH(osc.restore(bytes), Contains("saved state"));
}

TEST_CASE("set_state after an input jump restarts at the new state", "[ode][dop853][integrator]") {
  // The oscillator's velocity jumps at t = 1 (an impulse): from there the run must follow the exact solution
  // of the new initial value, and agree with a fresh run started there.
  gyro::Dop853Integrator<Osc> in(Osc{}, tight());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(1.0);
  (void)in.advance_to(1.0);
  Osc::State x = in.state();
  x[1] += 0.5;
  in.set_state(x);
  in.set_stop_time(6.0);
  const auto after = in.advance_to(6.0);
  Osc::State exact_1 = Osc{}.exact(1.0, Osc::State(1, 0));
  exact_1[1] += 0.5;
  // global error ~ 10 rtol per time unit: 1e-9 before the jump, carried and grown over 5 more
  CHECK_THAT(after, IsApprox(Osc{}.exact(5.0, exact_1), 1e-8));
  const auto fresh = gyro::integrate_dop853(Osc{}, 1.0, x, 6.0, gyro::NoObserver{}, tight());
  CHECK_THAT(after, IsApprox(fresh.x, 1e-9));  // both at rtol 1e-10 from the same state
}

TEST_CASE("the integrator owns its model, and events come per step in time order", "[ode][dop853][integrator]") {
  // built from temporaries (the model and with_events' wrapper): no dangling reference. Zeros of x and of v of
  // the oscillator at w = 3: crossings every pi/6, two kinds interleaved.
  const auto make = [] {
    return gyro::with_events<2>(Osc{3.0}, [](double, const Osc::State& x, Eigen::Vector2d& g) { g << x[0], x[1]; },
                                {0, 0});
  };
  using Model = decltype(make());
  gyro::Dop853Integrator<Model> in(make(), tight());
  in.reset(0.0, Osc::State(1, 0));
  in.set_stop_time(10.0);
  long events = 0;
  double last = -1;
  while (in.step())
    for (const auto& e : in.events()) {
      CHECK(e.t > last);
      CHECK(e.t <= in.time());
      CHECK(e.t >= in.previous_time());
      // the k-th crossing is at k pi/6 (x = 0 at odd k, v = 0 at even k); located to ~ the solution's error
      CHECK_THAT(e.t, Catch::Matchers::WithinAbs(std::round(e.t * 6 / M_PI) * M_PI / 6, 1e-8));
      last = e.t;
      ++events;
    }
  CHECK(events == static_cast<long>(10.0 / (M_PI / 6)));  // 19 crossings in (0, 10]
  long expected = 0;  // the same events as the run-to-end driver
  gyro::integrate_dop853(in.model(), 0.0, Osc::State(1, 0), 10.0,
                         gyro::observe([](double, const auto&) {}, [&](const auto&) { ++expected; }), tight());
  CHECK(events == expected);
  CHECK(in.stats().events == events);
}

TEST_CASE("bad input to the integrator is refused by name", "[ode][dop853][integrator][errors]") {
  gyro::Dop853Options bad;
  bad.tolerances.rtol = -1;
  CHECK_THROWS_WITH(gyro::Dop853Integrator<Osc>(Osc{}, bad), Contains("rtol"));
  CHECK_THROWS_WITH(gyro::Dop853Integrator<Osc>(std::shared_ptr<const Osc>(), tight()), Contains("model"));
  gyro::Dop853Integrator<Osc> in(Osc{}, tight());
  CHECK_THROWS_WITH(in.reset(0.0, Osc::State(std::nan(""), 0)), Contains("x0[0]"));
}
