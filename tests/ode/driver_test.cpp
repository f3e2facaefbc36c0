// One property suite run over every driver the CLI can name (dop853, CVODE and ARKODE variants),
// through the run-time dispatch `integrate(model, ..., driver_options(name))`.

#include "cli/driver.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using gyro::cli::driver_options;
using gyro::cli::integrate;
using gyro::cli::kDriverNames;
using gyro::Tolerances;
using gyro::testing::HarmonicOscillator;

namespace {

using Osc = HarmonicOscillator<double>;

Tolerances tolerances(double tol) {
  Tolerances t;
  t.rtol = tol;
  t.atol = tol;
  return t;
}

/// The global error of every driver over 20 time units of the unit oscillator stays below 1000 tol:
/// the worst, CVODE BDF and fixed point, measure 200..250 tol at t = 10 (cvode_test) and their error
/// grows linearly with t.
constexpr double kGlobalErrorPerTol = 1000;

/// ARKODE locates roots on ERKStep's interpolant, whose degree is <= 5 whatever the table's order, so an
/// event state is only as accurate as that interpolant: measured 1.1e-8 at rtol 1e-12 and 2.3e-7 at 1e-10
/// (Fehlberg 13(7)8, h ~ 0.3), against 1e-10 for the steps themselves.
double event_error_bound(std::string_view driver, double tol) {
  if (driver.starts_with("arkode")) return tol == 1e-12 ? 3e-8 : 6e-7;
  return kGlobalErrorPerTol * tol;
}

/// Root finding brackets the zero to ~100 ulp of t (CVODE and ARKODE: 100 uround max(|t|, |h|);
/// dop853: 64 ulp), so g at the reported state is < 1e-11 for |g'| = 1 and t <= 20.
constexpr double kRootResidual = 1e-11;

struct NanModel {
  using Scalar = double;
  static constexpr int kStateSize = 1;
  using State = Eigen::Matrix<double, 1, 1>;
  void rhs(double t, const State&, State& dx) const { dx[0] = t < 1 ? 1.0 : std::nan(""); }
};
struct ThrowingModel {
  using Scalar = double;
  static constexpr int kStateSize = 1;
  using State = Eigen::Matrix<double, 1, 1>;
  void rhs(double t, const State&, State& dx) const {
    if (t > 0.5) throw std::domain_error("model left its domain");
    dx[0] = 1;
  }
};

}  // namespace

TEST_CASE("every driver locates events to the root-finding tolerance and filters their direction",
          "[ode][driver][events]") {
  const Osc osc;
  // g0 = x = cos t, falling zeros only (pi/2 + 2k pi); g1 = v = -sin t, both directions (k pi)
  const auto model = gyro::with_events<2>(osc, [](double, const auto& x, auto& g) { g << x[0], x[1]; }, {-1, 0});
  constexpr double kTol = 1e-12;
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    std::vector<gyro::Event<double, 2>> events;
    const auto r = integrate(model, 0.0, Osc::State(1, 0), 20.0,
                             gyro::observe([](double, const auto&) {}, [&](const auto& e) { events.push_back(e); }),
                             driver_options(name, tolerances(kTol)));
    std::vector<gyro::Event<double, 2>> falling_x, any_v;
    for (const auto& e : events) (e.index == 0 ? falling_x : any_v).push_back(e);
    CHECK(r.stats.events == 9);
    REQUIRE(falling_x.size() == 3);  // pi/2, 5pi/2, 9pi/2 < 20
    REQUIRE(any_v.size() == 6);      // pi, ..., 6pi < 20 (v(0) = 0 is the start, not a crossing)
    for (std::size_t k = 0; k < events.size(); ++k) {
      const auto& e = events[k];
      CAPTURE(k, e.t, e.index, e.direction);
      if (k > 0) CHECK(e.t > events[k - 1].t);  // reported in time order
      // the state at the event is where g vanishes ...
      CHECK(std::abs(e.x[e.index]) < kRootResidual);
      // ... and the exact solution there: |dt| = |error in x| / |g'| with |g'| = 1
      CHECK((e.x - osc.exact(e.t, Osc::State(1, 0))).lpNorm<Eigen::Infinity>() < event_error_bound(name, kTol));
    }
    for (std::size_t k = 0; k < falling_x.size(); ++k) {
      CHECK(falling_x[k].direction == -1);
      CHECK(std::abs(falling_x[k].t - (M_PI / 2 + 2 * M_PI * static_cast<double>(k))) < event_error_bound(name, kTol));
    }
    for (std::size_t k = 0; k < any_v.size(); ++k) {
      // v = -sin t rises through 0 at odd multiples of pi, falls at even ones
      CHECK(any_v[k].direction == (k % 2 == 0 ? +1 : -1));
      CHECK(std::abs(any_v[k].t - M_PI * static_cast<double>(k + 1)) < event_error_bound(name, kTol));
    }
  }
}

TEST_CASE("every driver stops at an event when observer.on_event returns false", "[ode][driver][events]") {
  const Osc osc;
  const auto model = gyro::with_events<1>(osc, [](double, const auto& x, auto& g) { g[0] = x[0]; }, {0});
  constexpr double kTol = 1e-10;
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name, tolerances(kTol));
    gyro::cli::set_output(opt, gyro::OutputSchedule::uniform(0.25));
    double last_sample = -1;
    int events = 0;
    const auto r = integrate(model, 0.0, Osc::State(1, 0), 20.0,
                             gyro::observe([&](double t, const auto&) { last_sample = t; },
                                           [&](const auto&) {
                                             ++events;
                                             return false;
                                           }),
                             opt);
    CHECK(r.termination == gyro::Termination::event_stop);
    CHECK(events == 1);
    CHECK(r.stats.events == 1);
    CHECK(std::abs(r.t - M_PI / 2) < event_error_bound(name, kTol));
    CHECK(std::abs(r.x[0]) < kRootResidual);
    CHECK(last_sample == 1.5);  // the uniform samples before the event, none after it
  }
}

TEST_CASE("every driver reports uniform output at exactly t0 + k dt with the state at that time",
          "[ode][driver][output]") {
  const Osc osc;
  const Osc::State x0(1, 0.5);
  constexpr double kTol = 1e-10;
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name, tolerances(kTol));
    gyro::cli::set_output(opt, gyro::OutputSchedule::uniform(0.1));
    std::vector<double> times;
    double worst = 0;
    integrate(
        osc, 0.3, x0, 10.3,
        [&](double t, const auto& x) {
          times.push_back(t);
          worst = std::max(worst, (x - osc.exact(t - 0.3, x0)).template lpNorm<Eigen::Infinity>());
        },
        opt);
    REQUIRE(times.size() == 101);
    for (std::size_t k = 0; k < times.size(); ++k) CHECK(times[k] == 0.3 + static_cast<double>(k) * 0.1);
    CAPTURE(worst);
    // CVODE's Nordsieck interpolation and DOP853's dense output are as accurate as the steps; ARKODE steps
    // to each output time (ArkodeOptions::exact_output), since its interpolant is not
    CHECK(worst < kGlobalErrorPerTol * kTol);
  }
}

TEST_CASE("every driver calls the observer on every n-th step with every_step(n)", "[ode][driver][output]") {
  const Osc osc;
  constexpr long kEvery = 5;
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name, tolerances(1e-9));
    gyro::cli::set_output(opt, gyro::OutputSchedule::every_step(kEvery));
    std::vector<double> times;
    const auto r = integrate(
        osc, 0.0, Osc::State(1, 0), 10.0, [&](double t, const auto&) { times.push_back(t); }, opt);
    const long steps = r.stats.steps;
    REQUIRE(steps > 3 * kEvery);
    // t0, each kEvery-th step, and the last step if it is not one of them
    const long expected = 1 + steps / kEvery + (steps % kEvery != 0 ? 1 : 0);
    CHECK(static_cast<long>(times.size()) == expected);
    CHECK(times.front() == 0.0);
    CHECK(times.back() == 10.0);
    for (std::size_t k = 1; k < times.size(); ++k) CHECK(times[k] > times[k - 1]);
  }
}

TEST_CASE("every driver reports a NaN right-hand side as a solver error at the time reached", "[ode][driver][errors]") {
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    try {
      integrate(NanModel{}, 0.0, NanModel::State(0), 2.0, gyro::NoObserver{}, driver_options(name));
      FAIL("no exception");
    } catch (const gyro::SolverError& e) {
      CAPTURE(e.what());
      // the RHS is finite on [0, 1): the solver gets that far and no further. ARKODE 6.4.1 reports the
      // time of the failing stage, t_n + c_i h, not t_n: within one step (h < 0.5 here) past 1.
      CHECK(e.time() > 0.9);
      CHECK(e.time() <= (name.starts_with("arkode") ? 1.5 : 1.0));
      if (name.starts_with("cvode")) {
        CHECK(e.call() == "CVode");
        CHECK(e.flag().starts_with("CV_"));
      } else if (name.starts_with("arkode")) {
        CHECK(e.call() == "ERKStepEvolve");
        CHECK(e.flag().starts_with("ARK_"));
      } else {
        CHECK(e.flag() == "step size too small");
      }
    }
  }
}

TEST_CASE("every driver lets an exception thrown by the model propagate unchanged", "[ode][driver][errors]") {
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    CHECK_THROWS_MATCHES(
        integrate(ThrowingModel{}, 0.0, ThrowingModel::State(0), 2.0, gyro::NoObserver{}, driver_options(name)),
        std::domain_error, Catch::Matchers::Message("model left its domain"));
  }
}

TEST_CASE("every driver stops with a named error after max_steps", "[ode][driver][errors]") {
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name);
    std::visit([](auto& o) { o.max_steps = 20; }, opt);
    try {
      integrate(Osc{}, 0.0, Osc::State(1, 0), 1000.0, gyro::NoObserver{}, opt);
      FAIL("no exception");
    } catch (const gyro::SolverError& e) {
      CAPTURE(e.what());
      CHECK(e.time() > 0);
      CHECK(e.time() < 1000);
      if (name.starts_with("cvode"))
        CHECK(e.flag() == "CV_TOO_MUCH_WORK");
      else if (name.starts_with("arkode"))
        CHECK(e.flag() == "ARK_TOO_MUCH_WORK");
      else
        CHECK(e.flag() == "too many steps (max_steps = 20)");
    }
  }
}

TEST_CASE("every driver rejects a negative tolerance by name", "[ode][driver][errors]") {
  Tolerances bad;
  bad.rtol = -1e-8;
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    CHECK_THROWS_WITH(integrate(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, driver_options(name, bad)),
                      "rtol: expected a finite value > 0, got -1e-08");
  }
}

TEST_CASE("driver_options rejects an unknown driver name, listing the known ones", "[ode][driver][errors]") {
  try {
    driver_options("foo");
    FAIL("no exception");
  } catch (const gyro::InvalidParameter& e) {
    CHECK(e.field() == "driver");
    CHECK_THAT(e.what(), Contains("driver: expected one of dop853, cvode-adams, cvode-adams-fixed-point, cvode-bdf, "
                                  "arkode-fehlberg78, arkode-verner65, arkode-dp745, got 'foo'"));
  }
  // a known prefix is not enough
  CHECK_THROWS_AS(driver_options("cvode-"), gyro::InvalidParameter);
  CHECK_THROWS_AS(driver_options("arkode-rk4"), gyro::InvalidParameter);
}

TEST_CASE("integrate runs a long double model with dop853 and rejects a SUNDIALS driver for it",
          "[ode][driver][long double][errors]") {
  using OscL = HarmonicOscillator<long double>;
  const OscL osc;
  Tolerances tol;
  tol.rtol = 1e-17;
  tol.atol = 1e-19;
  const auto r = integrate(osc, 0.0L, OscL::State(1, 0), 5.0L, gyro::NoObserver{}, driver_options("dop853", tol));
  // below double's epsilon (2.2e-16): the long double path is used end to end
  CHECK((r.x - osc.exact(5.0L, OscL::State(1, 0))).lpNorm<Eigen::Infinity>() < 2e-16L);
  for (auto name : kDriverNames) {
    if (name == "dop853") continue;
    INFO(std::string(name));
    try {
      integrate(osc, 0.0L, OscL::State(1, 0), 5.0L, gyro::NoObserver{}, driver_options(name));
      FAIL("no exception");
    } catch (const gyro::InvalidParameter& e) {
      CHECK(e.field() == "driver");
    }
  }
}
