#include "gyro/ode/arkode.hpp"

// What only ARKODE does: its tables' orders, the measured effect of the first-same-as-last workaround,
// stepping to output times instead of interpolating, its step-holding bounds and the long-run remedy. The
// checks every driver shares, for each table (accuracy and tolerance proportionality, per-component
// tolerances, output schedules, events, stops, errors, option checks), are in driver_conformance_test.cpp.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "support/test_models.hpp"

using Catch::Matchers::WithinAbs;
using gyro::ArkodeOptions;
using gyro::integrate_arkode;
using gyro::testing::HarmonicOscillator;
using Table = ArkodeOptions::Table;

namespace {

using Osc = HarmonicOscillator<double>;

struct FixedStepRun {
  double error;
  double rhs_per_step;
};

/// A fixed-step run of the unit oscillator over [0, 10]: end error and RHS evaluations per step.
FixedStepRun fixed_step(Table table, double h, bool workaround) {
  const Osc osc;
  ArkodeOptions opt;
  opt.table = table;
  opt.fixed_step = h;
  opt.fsal_workaround = workaround;
  const auto r = integrate_arkode(osc, 0.0, Osc::State(1, 0), 10.0, gyro::NoObserver{}, opt);
  return {(r.x - osc.exact(10.0, Osc::State(1, 0))).lpNorm<Eigen::Infinity>(),
          static_cast<double>(r.stats.rhs_evals) / static_cast<double>(r.stats.steps)};
}

/// The observed order from halving the fixed step.
double observed_order(Table table, double h, bool workaround) {
  return std::log2(fixed_step(table, h, workaround).error / fixed_step(table, h / 2, workaround).error);
}

}  // namespace

TEST_CASE("ARKODE's tables reach their orders with fixed steps when the FSAL workaround is on", "[ode][arkode]") {
  // Global error C h^p: halving h divides it by 2^p. The steps keep the errors between 1e-12 and 1e-5,
  // far above round-off, so the measured order is the table's (measured 8.06, 6.21, 5.09).
  CHECK_THAT(observed_order(Table::fehlberg_13_7_8, 0.4, true), WithinAbs(8, 0.4));
  CHECK_THAT(observed_order(Table::verner_8_5_6, 0.4, true), WithinAbs(6, 0.4));
  CHECK_THAT(observed_order(Table::dormand_prince_7_4_5, 0.2, true), WithinAbs(5, 0.4));
  for (auto t : {Table::fehlberg_13_7_8, Table::verner_8_5_6, Table::dormand_prince_7_4_5})
    CHECK(ArkodeOptions::order(t) == (t == Table::fehlberg_13_7_8 ? 8 : t == Table::verner_8_5_6 ? 6 : 5));
}

TEST_CASE("SUNDIALS 6.4.1 loses orders on tables it wrongly treats as first-same-as-last", "[ode][arkode]") {
  // Without the workaround ERKStep reuses the last stage of Fehlberg 13(7)8 and Verner 8(5)6 as the next
  // step's first stage although their last row of A is not b: Verner drops to order 3 (measured 3.19,
  // 3.04), Fehlberg to order 7 (6.61, 6.96). Dormand-Prince 7(4)5 really is FSAL: it keeps order 5.
  CHECK_THAT(observed_order(Table::verner_8_5_6, 0.2, false), WithinAbs(3, 0.3));
  CHECK_THAT(observed_order(Table::fehlberg_13_7_8, 0.2, false), WithinAbs(7, 0.3));
  CHECK_THAT(observed_order(Table::dormand_prince_7_4_5, 0.2, false), WithinAbs(5, 0.4));
  // the wrong reuse shows as one RHS evaluation per step too few (13 stages, 8 stages)
  CHECK_THAT(fixed_step(Table::fehlberg_13_7_8, 0.2, false).rhs_per_step, WithinAbs(12, 0.1));
  CHECK_THAT(fixed_step(Table::fehlberg_13_7_8, 0.2, true).rhs_per_step, WithinAbs(13, 0.1));
  CHECK_THAT(fixed_step(Table::verner_8_5_6, 0.2, false).rhs_per_step, WithinAbs(7, 0.1));
  CHECK_THAT(fixed_step(Table::verner_8_5_6, 0.2, true).rhs_per_step, WithinAbs(8, 0.1));
}

TEST_CASE("ARKODE keeps the stage reuse of a table that really is first-same-as-last", "[ode][arkode]") {
  // Dormand-Prince 7(4)5 has 7 stages and its last row of A equals b: 6 new RHS evaluations per step,
  // with the workaround requested or not (the driver installs it only where a table needs it).
  for (bool workaround : {true, false}) {
    const auto run = fixed_step(Table::dormand_prince_7_4_5, 0.2, workaround);
    CHECK_THAT(run.rhs_per_step, WithinAbs(6, 0.1));
  }
  CHECK(fixed_step(Table::dormand_prince_7_4_5, 0.2, true).error ==
        fixed_step(Table::dormand_prince_7_4_5, 0.2, false).error);
}

TEST_CASE("ARKODE steps to uniform output times instead of using its low-degree interpolant", "[ode][arkode][output]") {
  // ERKStep's interpolant has degree <= 5: with Fehlberg 13(7)8 at rtol 1e-10 (h ~ 0.3), interpolated
  // outputs are ~5e-7 off (measured 4.6e-7) while stepped ones are below 1e-10. exact_output (the
  // default) lands on each output time.
  const Osc osc;
  const auto worst_output_error = [&](bool exact) {
    ArkodeOptions opt;
    opt.tolerances.rtol = 1e-10;
    opt.tolerances.atol = 1e-10;
    opt.exact_output = exact;
    opt.output = gyro::OutputSchedule::uniform(0.1);
    double worst = 0;
    integrate_arkode(
        osc, 0.0, Osc::State(1, 0), 10.0,
        [&](double t, const auto& x) {
          worst = std::max(worst, (x - osc.exact(t, Osc::State(1, 0))).template lpNorm<Eigen::Infinity>());
        },
        opt);
    return worst;
  };
  const double stepped = worst_output_error(true), interpolated = worst_output_error(false);
  CAPTURE(stepped, interpolated);
  CHECK_THAT(stepped, WithinAbs(0, 1e-8));
  CHECK(interpolated > 10 * stepped);
}

namespace {
double long_run_error(double periods, const ArkodeOptions& opt) {
  const Osc osc;
  const double t_end = 2 * M_PI * periods;
  const auto r = integrate_arkode(osc, 0.0, Osc::State(1, 0), t_end, gyro::NoObserver{}, opt);
  return (r.x - osc.exact(t_end, Osc::State(1, 0))).lpNorm<Eigen::Infinity>();
}
ArkodeOptions defaults(double rtol) {
  ArkodeOptions o;
  o.tolerances.rtol = rtol;
  o.tolerances.atol = rtol / 100;
  return o;
}
}  // namespace

TEST_CASE("ARKODE's default step holding floors the long-run error and long_run() lowers it",
          "[ode][arkode][long run]") {
  // ERKStep keeps h while h_new/h is in [1, 1.5] and sums t += h: with h held every addition rounds the
  // same way, a phase error of up to N ulp(t)/2 after N steps. Over 2e3 periods (Fehlberg 13(7)8,
  // ~1e5 steps) the default measures 2.4e-8..3.4e-8 for rtol 1e-11..1e-13, long_run at 1e-13 1.6e-10.
  constexpr double kPeriods = 2e3;
  double default_best = 1;
  for (double rtol : {1e-11, 1e-12, 1e-13})
    default_best = std::min(default_best, long_run_error(kPeriods, defaults(rtol)));
  const double remedied = long_run_error(kPeriods, ArkodeOptions::long_run(Table::fehlberg_13_7_8, 1e-13, 1e-15));
  CAPTURE(default_best, remedied);
  CHECK(default_best > 1e-8);
  CHECK_THAT(remedied, WithinAbs(0, 1e-9));
}

TEST_CASE("ARKODE's long-run floor over 1e4 periods", "[ode][arkode][long run][.slow]") {
  // Over 1e4 periods: default 2.2e-7..4.0e-7 for rtol 1e-11..1e-13, long_run at 1e-13 5.8e-10.
  constexpr double kPeriods = 1e4;
  double default_best = 1;
  for (double rtol : {1e-11, 1e-12, 1e-13})
    default_best = std::min(default_best, long_run_error(kPeriods, defaults(rtol)));
  const double remedied = long_run_error(kPeriods, ArkodeOptions::long_run(Table::fehlberg_13_7_8, 1e-13, 1e-15));
  CAPTURE(default_best, remedied);
  CHECK(default_best > 1e-7);
  CHECK_THAT(remedied, WithinAbs(0, 3e-9));
}

TEST_CASE("ARKODE rejects step-holding bounds that SUNDIALS 6.4.1 would silently ignore", "[ode][arkode][errors]") {
  ArkodeOptions opt;
  opt.hold_step_lb = 1.1;
  REQUIRE_THROWS_WITH(integrate_arkode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "hold_step_lb: expected a value <= 1 (or < 0 for the default), got 1.1000000000000001");
  opt.hold_step_lb = 1;
  opt.hold_step_ub = 0.9;
  REQUIRE_THROWS_WITH(integrate_arkode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "hold_step_ub: expected a value >= 1 (or < 0 for the default), got 0.90000000000000002");
}
