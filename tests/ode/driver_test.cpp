// The run-time choice of a driver by name (apps/cli/driver.hpp): every name the CLI accepts maps to its
// driver and options, unknown names are rejected listing the known ones, SUNDIALS names refuse long
// double models, and dispatching through the variant gives exactly the direct call's result. What the
// drivers themselves do, for every one of these names, is tested in driver_conformance_test.cpp.

#include "cli/driver.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using gyro::ArkodeOptions;
using gyro::CvodeOptions;
using gyro::Dop853Options;
using gyro::Tolerances;
using gyro::cli::driver_options;
using gyro::cli::integrate;
using gyro::cli::kDriverNames;
using gyro::testing::HarmonicOscillator;
using gyro::testing::IsApprox;

namespace {

using Osc = HarmonicOscillator<double>;

Tolerances tolerances(double tol) {
  Tolerances t;
  t.rtol = tol;
  t.atol = tol;
  return t;
}

/// The options driver_options(name, tol) holds, which must be of type O.
template <class O>
O options_of(std::string_view name, const Tolerances& tol) {
  const auto v = driver_options(name, tol);
  REQUIRE(std::holds_alternative<O>(v));
  return std::get<O>(v);
}

/// What one run reports: result, samples and events.
struct Record {
  gyro::SolveResult<double, 2> result;
  std::vector<double> sample_times;
  std::vector<Osc::State> samples;
  std::vector<gyro::Event<double, 2>> events;
};

}  // namespace

TEST_CASE("driver_options maps every name to its driver with the given tolerances", "[ode][driver]") {
  Tolerances tol;
  tol.rtol = 1e-9;
  tol.atol = 1e-11;
  tol.atol_vector = {1e-12, 1e-13};
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name, tol);
    gyro::cli::set_output(opt, gyro::OutputSchedule::uniform(0.25));
    std::visit(
        [&](const auto& o) {
          CHECK(o.tolerances.rtol == tol.rtol);
          CHECK(o.tolerances.atol == tol.atol);
          CHECK(o.tolerances.atol_vector == tol.atol_vector);
          // set_output reaches whichever driver the variant holds
          CHECK(o.output.kind == gyro::OutputSchedule::Kind::uniform);
          CHECK(o.output.dt == 0.25);
        },
        opt);
    // without tolerances, the drivers' common defaults
    std::visit(
        [&](const auto& o) {
          CHECK(o.tolerances.rtol == Tolerances{}.rtol);
          CHECK(o.tolerances.atol == Tolerances{}.atol);
        },
        driver_options(name));
  }
  options_of<Dop853Options>("dop853", tol);
  const auto adams = options_of<CvodeOptions>("cvode-adams", tol);
  CHECK(adams.method == CvodeOptions::Method::adams);
  CHECK(adams.iteration == CvodeOptions::Iteration::newton);
  const auto fixed_point = options_of<CvodeOptions>("cvode-adams-fixed-point", tol);
  CHECK(fixed_point.method == CvodeOptions::Method::adams);
  CHECK(fixed_point.iteration == CvodeOptions::Iteration::fixed_point);
  const auto bdf = options_of<CvodeOptions>("cvode-bdf", tol);
  CHECK(bdf.method == CvodeOptions::Method::bdf);
  CHECK(bdf.iteration == CvodeOptions::Iteration::newton);
  CHECK(options_of<ArkodeOptions>("arkode-fehlberg78", tol).table == ArkodeOptions::Table::fehlberg_13_7_8);
  CHECK(options_of<ArkodeOptions>("arkode-verner65", tol).table == ArkodeOptions::Table::verner_8_5_6);
  CHECK(options_of<ArkodeOptions>("arkode-dp745", tol).table == ArkodeOptions::Table::dormand_prince_7_4_5);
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

TEST_CASE("integrate through the variant gives exactly the direct call's result", "[ode][driver]") {
  const Osc osc;
  // samples, events and the stop at an event all pass through the dispatch
  const auto model = gyro::with_events<2>(osc, [](double, const auto& x, auto& g) { g << x[0], x[1]; }, {-1, 0});
  for (auto name : kDriverNames) {
    INFO(std::string(name));
    auto opt = driver_options(name, tolerances(1e-10));
    gyro::cli::set_output(opt, gyro::OutputSchedule::uniform(0.5));
    const auto run = [&](auto&& call) {
      Record rec;
      rec.result = call(gyro::observe(
          [&](double t, const auto& x) {
            rec.sample_times.push_back(t);
            rec.samples.push_back(x);
          },
          [&](const auto& e) {
            rec.events.push_back(e);
            return rec.events.size() < 4;  // stop at the fourth event
          }));
      return rec;
    };
    const Record via = run([&](auto&& obs) { return integrate(model, 0.0, Osc::State(1, 0), 20.0, obs, opt); });
    const Record direct = std::visit(
        [&](const auto& o) {
          return run([&](auto&& obs) { return gyro::integrate(model, 0.0, Osc::State(1, 0), 20.0, obs, o); });
        },
        opt);
    CHECK(via.result.termination == gyro::Termination::event_stop);
    CHECK(via.result.termination == direct.result.termination);
    CHECK(via.result.t == direct.result.t);
    CHECK(via.result.x == direct.result.x);
    CHECK(via.result.stats.steps == direct.result.stats.steps);
    CHECK(via.result.stats.rhs_evals == direct.result.stats.rhs_evals);
    CHECK(via.result.stats.error_test_failures == direct.result.stats.error_test_failures);
    CHECK(via.result.stats.events == direct.result.stats.events);
    CHECK(via.sample_times == direct.sample_times);
    CHECK(via.samples == direct.samples);
    REQUIRE(via.events.size() == 4);
    REQUIRE(direct.events.size() == 4);
    for (std::size_t k = 0; k < via.events.size(); ++k) {
      CAPTURE(k);
      CHECK(via.events[k].t == direct.events[k].t);
      CHECK(via.events[k].x == direct.events[k].x);
      CHECK(via.events[k].index == direct.events[k].index);
      CHECK(via.events[k].direction == direct.events[k].direction);
    }
  }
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
  CHECK_THAT(r.x, IsApprox(osc.exact(5.0L, OscL::State(1, 0)), 2e-16L));
  for (auto name : kDriverNames) {
    if (name == "dop853") continue;
    INFO(std::string(name));
    try {
      integrate(osc, 0.0L, OscL::State(1, 0), 5.0L, gyro::NoObserver{}, driver_options(name));
      FAIL("no exception");
    } catch (const gyro::InvalidParameter& e) {
      CHECK(e.field() == "driver");
      CHECK_THAT(e.what(), Contains("driver: expected dop853 for a model whose Scalar is not double, got a SUNDIALS "
                                    "driver"));
    }
  }
}
