// The driver conformance suite: the behaviour every driver promises (accuracy against exact solutions,
// output schedules, events, stopping, errors, option checks), run over each driver the CLI can name
// through the common `gyro::integrate(model, t0, x0, t_end, observer, options)`, the options type picking
// the driver. What only one driver does is tested in its own file (dop853_test, cvode_test, arkode_test);
// the run-time choice by name is tested in driver_test.

#pragma once

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli/driver.hpp"
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::Message;
using Catch::Matchers::WithinAbs;
using gyro::testing::HarmonicOscillator;
using gyro::testing::IsApprox;
using gyro::testing::LinearSpiral;
using std::numbers::pi;

namespace {

using Osc = HarmonicOscillator<double>;
using Spiral = LinearSpiral<double>;

// ---------------------------------------------------------------------------------------------------
// One traits type per driver:
//   Options                        the options type (it picks the driver in gyro::integrate)
//   kName                          the driver's name in the CLI (gyro::cli::kDriverNames)
//   options(rtol, atol)            default options with these tolerances
//   error_bound(rtol, t)           bound on the global error of the test runs after t time units
//   event_error_bound(rtol, t)     bound on the error of a located event (time and state)
//   kLongDouble                    whether the driver integrates long double models
//   kCall, kNanFlag, too_many_steps_flag(n), kNanOvershoot: how it reports a failure (SolverError)
//
// The error bounds. Every driver controls the local error of each step against rtol |x| + atol (here
// atol = rtol and |x| <= 2). On the unit oscillator, which does not damp errors, the local errors add up,
// so the global error grows linearly with the time integrated: |x(t) - exact| ~ K rtol t, with K the
// driver's ratio of true local error to tolerance per unit time. K is a property of the method and its
// controller, so it is measured (over rtol 1e-4 .. 1e-12, end errors at t = 10 and 20, uniform output
// and events on [0, 20]); each bound below is K_bound rtol t with K_bound at least twice the largest K
// measured, except where the bound the per-driver tests had before the merge is tighter (CVODE BDF's
// uniform output: 1.35 times the measured error; ARKODE Fehlberg's event interpolant below: 1.29 times).
// The linear spiral (t = 5) damps errors and stays well inside the same bounds.
// ---------------------------------------------------------------------------------------------------

struct Dop853 {
  using Options = gyro::Dop853Options;
  static constexpr std::string_view kName = "dop853";
  static constexpr bool kLongDouble = true;
  // Order 8 propagated, controlled with Hairer's 5(3) estimate, which overestimates the true error:
  // K <= 0.15 at the end of the oscillator runs, 0.33 for its dense output (uniform samples).
  static constexpr double kErrorPerTolAndTime = 1;
  static Options options(double rtol, double atol) {
    Options o;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    return o;
  }
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  // events are located on the dense output, which is as accurate as the steps
  static double event_error_bound(double rtol, double t) { return error_bound(rtol, t); }
  static constexpr std::string_view kCall = "integrate_dop853";
  static constexpr std::string_view kNanFlag = "step size too small";  // h shrinks until t + h = t
  static constexpr double kNanOvershoot = 0;                           // it reports the last accepted t
  static std::string too_many_steps_flag(long n) { return "too many steps (max_steps = " + std::to_string(n) + ")"; }
};

template <gyro::CvodeOptions::Method M, gyro::CvodeOptions::Iteration I>
struct Cvode {
  using Options = gyro::CvodeOptions;
  static constexpr bool kLongDouble = false;
  static Options options(double rtol, double atol) {
    Options o;
    o.method = M;
    o.iteration = I;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    return o;
  }
  static constexpr std::string_view kCall = "CVode";
  // CVODE retries a step whose RHS is not finite with a smaller h until t + h = t: gyro's stall report
  static constexpr std::string_view kNanFlag = "CV_REPTD_RHSFUNC_ERR";
  static constexpr double kNanOvershoot = 0;
  static std::string too_many_steps_flag(long) { return "CV_TOO_MUCH_WORK"; }
};
// Variable-order multistep methods: the local error estimate is asymptotic only, and order changes
// let the true error exceed it; K is larger than for the one-step drivers.
struct CvodeAdams : Cvode<gyro::CvodeOptions::Method::adams, gyro::CvodeOptions::Iteration::newton> {
  static constexpr std::string_view kName = "cvode-adams";
  static constexpr double kErrorPerTolAndTime = 25;  // measured K <= 10.3
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  static double event_error_bound(double rtol, double t) { return error_bound(rtol, t); }
};
struct CvodeAdamsFixedPoint : Cvode<gyro::CvodeOptions::Method::adams, gyro::CvodeOptions::Iteration::fixed_point> {
  static constexpr std::string_view kName = "cvode-adams-fixed-point";
  static constexpr double kErrorPerTolAndTime = 50;  // measured K <= 21.7 (uniform output), 20.7 (ends)
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  static double event_error_bound(double rtol, double t) { return error_bound(rtol, t); }
};
struct CvodeBdf : Cvode<gyro::CvodeOptions::Method::bdf, gyro::CvodeOptions::Iteration::newton> {
  static constexpr std::string_view kName = "cvode-bdf";
  // BDF (order <= 5) is the least accurate on an oscillator: K <= 25.3 at the end of the runs, 37 for its
  // Nordsieck interpolation at uniform outputs; cvode_test's bound before the merge, 500 rtol at t = 10,
  // is 50 rtol t
  static constexpr double kErrorPerTolAndTime = 50;
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  static double event_error_bound(double rtol, double t) { return error_bound(rtol, t); }
};

template <gyro::ArkodeOptions::Table Tab>
struct Arkode {
  using Options = gyro::ArkodeOptions;
  static constexpr bool kLongDouble = false;
  static Options options(double rtol, double atol) {
    Options o;
    o.table = Tab;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    return o;
  }
  static constexpr std::string_view kCall = "ERKStepEvolve";
  static constexpr std::string_view kNanFlag = "ARK_UNREC_RHSFUNC_ERR";  // ERKStep cannot retry a stage
  // ARKODE 6.4.1 reports the time of the failing stage, t_n + c_i h, not t_n: within one step past the
  // first non-finite time (h < 0.5 on these runs)
  static constexpr double kNanOvershoot = 0.5;
  static std::string too_many_steps_flag(long) { return "ARK_TOO_MUCH_WORK"; }
};
// The tables propagate the higher order of their pair (local extrapolation): the true error is far below
// the controlled estimate of the lower-order embedding.
//
// ARKODE locates roots on ERKStep's Hermite interpolant, of degree <= 5 whatever the table's order, so
// an event is only as accurate as that interpolant: its error ~ h^6, and the controller's steps go as
// h ~ rtol^(1/9) (Fehlberg: 68 -> 112 steps over 10 time units for rtol 1e-10 -> 1e-12), so an event is
// off by the steps' error plus ~ c rtol^(2/3), c per table (measured at rtol 1e-10 and 1e-12). That term
// dominates for the large steps of Fehlberg 13(7)8 (h ~ 0.15); the smaller steps of the lower orders keep
// c three orders of magnitude smaller.
struct ArkodeFehlberg78 : Arkode<gyro::ArkodeOptions::Table::fehlberg_13_7_8> {
  static constexpr std::string_view kName = "arkode-fehlberg78";
  static constexpr double kErrorPerTolAndTime = 0.1;  // measured K <= 0.01
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  // measured c = 1.02 (events at rtol 1e-10), 1.08 (1e-12), 2.14 (the stop at an event among uniform
  // outputs at 1e-10, where ERKStep steps to the output times): 2.75 keeps the bounds the per-driver
  // tests had (6e-7 at 1e-10, 3e-8 at 1e-12)
  static constexpr double kInterpolantError = 2.75;
  static double event_error_bound(double rtol, double t) {
    return error_bound(rtol, t) + kInterpolantError * std::pow(rtol, 2.0 / 3.0);
  }
};
struct ArkodeVerner65 : Arkode<gyro::ArkodeOptions::Table::verner_8_5_6> {
  static constexpr std::string_view kName = "arkode-verner65";
  static constexpr double kErrorPerTolAndTime = 0.1;  // measured K <= 0.03
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  static constexpr double kInterpolantError = 2e-3;  // measured c <= 7.4e-4
  static double event_error_bound(double rtol, double t) {
    return error_bound(rtol, t) + kInterpolantError * std::pow(rtol, 2.0 / 3.0);
  }
};
struct ArkodeDp745 : Arkode<gyro::ArkodeOptions::Table::dormand_prince_7_4_5> {
  static constexpr std::string_view kName = "arkode-dp745";
  static constexpr double kErrorPerTolAndTime = 0.5;  // measured K <= 0.18
  static double error_bound(double rtol, double t) { return kErrorPerTolAndTime * rtol * t; }
  static constexpr double kInterpolantError = 1e-3;  // measured c <= 4.8e-4
  static double event_error_bound(double rtol, double t) {
    return error_bound(rtol, t) + kInterpolantError * std::pow(rtol, 2.0 / 3.0);
  }
};

// the type list of every TEMPLATE_TEST_CASE below (a macro, so that Catch names each case by its type): one
// family of drivers per executable, set by the including file, so the three compile in parallel (each is
// minutes under the sanitizers)
#ifndef GYRO_ALL_DRIVERS
#error "define GYRO_ALL_DRIVERS (the driver traits to test) before including driver_conformance.hpp"
#endif

/// Root finding brackets a zero to ~100 ulp of t (CVODE and ARKODE: 100 uround max(|t|, |h|); DOP853:
/// 64 ulp), so g at the reported state is < 1e-11 for |g'| = 1 and t <= 20.
constexpr double kRootResidual = 1e-11;

/// Least-squares slope of log(err) against log(tol).
double log_log_slope(const std::vector<double>& tol, const std::vector<double>& err) {
  const auto n = static_cast<double>(tol.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < tol.size(); ++i) {
    const double x = std::log(tol[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

double max_abs(const auto& v) { return v.cwiseAbs().maxCoeff(); }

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
/// x0' = -x0 (decays to e^-30 ~ 1e-13 by t = 30) beside a slow decay x1' = -x1 / 100.
struct FastAndSlowDecay {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  void rhs(double, const State& x, State& dx) const { dx << -x[0], -0.01 * x[1]; }
  State exact(double t) const { return State(std::exp(-t), std::exp(-0.01 * t)); }
};

}  // namespace

#ifdef GYRO_CONFORMANCE_NAMES
TEST_CASE("the conformance suite covers every driver the CLI can name", "[ode][conformance]") {
  const std::array<std::string_view, 7> suite = {
      Dop853::kName,           CvodeAdams::kName,     CvodeAdamsFixedPoint::kName, CvodeBdf::kName,
      ArkodeFehlberg78::kName, ArkodeVerner65::kName, ArkodeDp745::kName};
  CHECK(suite == gyro::cli::kDriverNames);
}
#endif

TEMPLATE_TEST_CASE("a driver's end error is within its bound and proportional to the tolerance",
                   "[ode][conformance][accuracy]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  const Osc::State osc_x0(1, 0);
  const Spiral spiral;
  const Spiral::State spiral_x0(1, -0.5, 2);
  // 1e-4 .. 1e-12 in steps of two decades (the slope fit) and 1e-9 (three-decade steps 1e-6, 1e-9, 1e-12)
  const std::vector<double> tols = {1e-4, 1e-6, 1e-8, 1e-9, 1e-10, 1e-12};
  std::vector<double> osc_err, spiral_err;
  for (double tol : tols) {
    CAPTURE(tol);
    const auto opt = D::options(tol, tol);
    const auto ro = gyro::integrate(osc, 0.0, osc_x0, 10.0, gyro::NoObserver{}, opt);
    REQUIRE(ro.t == 10.0);
    CHECK(ro.termination == gyro::Termination::reached_end);
    CHECK_THAT(ro.x, IsApprox(osc.exact(10.0, osc_x0), D::error_bound(tol, 10.0)));
    osc_err.push_back(max_abs(ro.x - osc.exact(10.0, osc_x0)));
    const auto rs = gyro::integrate(spiral, 0.0, spiral_x0, 5.0, gyro::NoObserver{}, opt);
    REQUIRE(rs.t == 5.0);
    CHECK_THAT(rs.x, IsApprox(spiral.exact(5.0, spiral_x0), D::error_bound(tol, 5.0)));
    spiral_err.push_back(max_abs(rs.x - spiral.exact(5.0, spiral_x0)));
  }
  for (std::size_t i = 0; i + 1 < tols.size(); ++i) {
    CAPTURE(tols[i], osc_err[i], spiral_err[i]);
    CHECK(osc_err[i + 1] < osc_err[i]);
    CHECK(spiral_err[i + 1] < spiral_err[i]);
  }
  // The global error is (approximately) proportional to the tolerance: log err against log tol has
  // slope ~1 (measured 0.84..1.04 over the drivers); +-0.25 allows for CVODE's order switching, and any
  // broken tolerance path (ignored, or a fixed step) gives ~0.
  const std::vector<std::size_t> fit = {0, 1, 2, 4, 5};  // 1e-4, 1e-6, 1e-8, 1e-10, 1e-12
  std::vector<double> fit_tol, fit_osc, fit_spiral;
  for (auto i : fit) {
    fit_tol.push_back(tols[i]);
    fit_osc.push_back(osc_err[i]);
    fit_spiral.push_back(spiral_err[i]);
  }
  CHECK_THAT(log_log_slope(fit_tol, fit_osc), WithinAbs(1, 0.25));
  CHECK_THAT(log_log_slope(fit_tol, fit_spiral), WithinAbs(1, 0.25));
  // three decades of tolerance (1e-6 -> 1e-9 -> 1e-12) buy at least two decades of error
  CHECK(spiral_err[1] / spiral_err[3] > 100);
  CHECK(spiral_err[3] / spiral_err[5] > 100);
}

TEMPLATE_TEST_CASE("a driver reports uniform output at exactly t0 + k dt with the state at that time",
                   "[ode][conformance][output]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  const Osc::State x0(1, 0.5);
  constexpr double kTol = 1e-10;
  auto opt = D::options(kTol, kTol);
  opt.output = gyro::OutputSchedule::uniform(0.1);
  std::vector<double> times;
  // DOP853's dense output and CVODE's Nordsieck interpolation are as accurate as the steps; ARKODE steps
  // to each output time (ArkodeOptions::exact_output), since its interpolant is not (arkode_test)
  const double bound = D::error_bound(kTol, 10.0);
  gyro::integrate(
      osc, 0.3, x0, 10.3,
      [&](double t, const auto& x) {
        times.push_back(t);
        CHECK_THAT(x, IsApprox(osc.exact(t - 0.3, x0), bound));
      },
      opt);
  REQUIRE(times.size() == 101);
  for (std::size_t k = 0; k < times.size(); ++k) CHECK(times[k] == 0.3 + static_cast<double>(k) * 0.1);
}

TEMPLATE_TEST_CASE("a driver calls the observer on every n-th step with every_step(n)", "[ode][conformance][output]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  constexpr long kEvery = 5;
  auto opt = D::options(1e-9, 1e-9);
  opt.output = gyro::OutputSchedule::every_step(kEvery);
  std::vector<double> times;
  const auto r =
      gyro::integrate(Osc{}, 0.0, Osc::State(1, 0), 10.0, [&](double t, const auto&) { times.push_back(t); }, opt);
  const long steps = r.stats.steps;
  REQUIRE(steps > 3 * kEvery);
  // t0, each kEvery-th step, and the last step if it is not one of them
  const long expected = 1 + steps / kEvery + (steps % kEvery != 0 ? 1 : 0);
  CHECK(static_cast<long>(times.size()) == expected);
  CHECK(times.front() == 0.0);
  CHECK(times.back() == 10.0);
  for (std::size_t k = 1; k < times.size(); ++k) CHECK(times[k] > times[k - 1]);
}

TEMPLATE_TEST_CASE("a driver stops where the observer returns false", "[ode][conformance][output]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  constexpr double kTol = 1e-10;
  auto opt = D::options(kTol, kTol);
  opt.output = gyro::OutputSchedule::uniform(0.25);
  std::vector<double> times;
  const auto r = gyro::integrate(
      osc, 0.0, Osc::State(1, 0), 20.0,
      [&](double t, const auto&) {
        times.push_back(t);
        return t < 1.0;  // the sample at t = 1 is the last
      },
      opt);
  CHECK(r.termination == gyro::Termination::observer_stop);
  CHECK(r.t == 1.0);
  CHECK_THAT(r.x, IsApprox(osc.exact(1.0, Osc::State(1, 0)), D::error_bound(kTol, 1.0)));
  REQUIRE(times.size() == 5);  // 0, 0.25, ..., 1
  CHECK(times.back() == 1.0);
}

TEMPLATE_TEST_CASE("a driver locates events to its accuracy and filters their direction",
                   "[ode][conformance][events]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  const Osc::State x0(1, 0);
  // g0 = x = cos t, falling zeros only (pi/2 + 2k pi); g1 = v = -sin t, both directions (k pi)
  const auto model = gyro::with_events<2>(osc, [](double, const auto& x, auto& g) { g << x[0], x[1]; }, {-1, 0});
  constexpr double kTol = 1e-12;
  std::vector<gyro::Event<double, 2>> events;
  const auto r = gyro::integrate(model, 0.0, x0, 20.0,
                                 gyro::observe([](double, const auto&) {}, [&](const auto& e) { events.push_back(e); }),
                                 D::options(kTol, kTol));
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
    CHECK_THAT(e.x[e.index], WithinAbs(0, kRootResidual));
    // ... and the exact solution there: |dt| = |error in x| / |g'| with |g'| = 1
    CHECK_THAT(e.x, IsApprox(osc.exact(e.t, x0), D::event_error_bound(kTol, e.t)));
  }
  for (std::size_t k = 0; k < falling_x.size(); ++k) {
    const double expected = pi / 2 + 2 * pi * static_cast<double>(k);
    CHECK(falling_x[k].direction == -1);
    CHECK_THAT(falling_x[k].t, WithinAbs(expected, D::event_error_bound(kTol, expected)));
  }
  for (std::size_t k = 0; k < any_v.size(); ++k) {
    const double expected = pi * static_cast<double>(k + 1);
    // v = -sin t rises through 0 at odd multiples of pi, falls at even ones
    CHECK(any_v[k].direction == (k % 2 == 0 ? +1 : -1));
    CHECK_THAT(any_v[k].t, WithinAbs(expected, D::event_error_bound(kTol, expected)));
  }
}

TEMPLATE_TEST_CASE("a driver stops at an event when observer.on_event returns false", "[ode][conformance][events]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  const auto model = gyro::with_events<1>(osc, [](double, const auto& x, auto& g) { g[0] = x[0]; }, {0});
  constexpr double kTol = 1e-10;
  auto opt = D::options(kTol, kTol);
  opt.output = gyro::OutputSchedule::uniform(0.25);
  double last_sample = -1;
  int events = 0;
  const auto r = gyro::integrate(model, 0.0, Osc::State(1, 0), 20.0,
                                 gyro::observe([&](double t, const auto&) { last_sample = t; },
                                               [&](const auto&) {
                                                 ++events;
                                                 return false;
                                               }),
                                 opt);
  CHECK(r.termination == gyro::Termination::event_stop);
  CHECK(events == 1);
  CHECK(r.stats.events == 1);
  CHECK_THAT(r.t, WithinAbs(pi / 2, D::event_error_bound(kTol, pi / 2)));
  CHECK_THAT(r.x[0], WithinAbs(0, kRootResidual));
  CHECK(last_sample == 1.5);  // the uniform samples before the event, none after it
}

TEMPLATE_TEST_CASE("a driver that takes long double models keeps its output schedule and events in long double",
                   "[ode][conformance][long double]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  if constexpr (D::kLongDouble) {
    using OscL = HarmonicOscillator<long double>;
    const OscL osc;
    const OscL::State x0(1, 0);
    const auto model =
        gyro::with_events<1>(osc, [](long double, const auto& x, auto& g) { g[0] = x[0]; }, std::array<int, 1>{0});
    // below double's epsilon (2.2e-16): only a long double path end to end gets there
    constexpr double kRtol = 1e-17;
    auto opt = D::options(kRtol, 1e-19);
    opt.output = gyro::OutputSchedule::uniform(0.5);
    std::vector<long double> times, event_times;
    const auto r = gyro::integrate(model, 0.0L, x0, 10.0L,
                                   gyro::observe(
                                       [&](long double t, const auto& x) {
                                         times.push_back(t);
                                         CHECK_THAT(x, IsApprox(osc.exact(t, x0), D::error_bound(kRtol, 10.0)));
                                       },
                                       [&](const auto& e) { event_times.push_back(e.t); }),
                                   opt);
    CHECK_THAT(r.x, IsApprox(osc.exact(10.0L, x0), D::error_bound(kRtol, 10.0)));
    REQUIRE(times.size() == 21);
    for (std::size_t k = 0; k < times.size(); ++k) CHECK(times[k] == 0.5L * static_cast<long double>(k));
    REQUIRE(event_times.size() == 3);  // cos t = 0 at pi/2, 3pi/2, 5pi/2 < 10
    for (std::size_t k = 0; k < event_times.size(); ++k) {
      const long double expected = std::numbers::pi_v<long double> * (0.5L + static_cast<long double>(k));
      CAPTURE(k);
      // the difference in long double: event_times[k] itself does not fit a double to this accuracy
      CHECK_THAT(static_cast<double>(event_times[k] - expected),
                 WithinAbs(0, D::event_error_bound(kRtol, static_cast<double>(expected))));
    }
  } else {
    // SUNDIALS is built in double: gyro::integrate refuses a long double model at compile time, and the
    // run-time choice by name rejects it with InvalidParameter (driver_test)
    SUCCEED("double models only");
  }
}

TEMPLATE_TEST_CASE("a driver applies a per-component absolute tolerance to its own component",
                   "[ode][conformance][tolerances]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  // Once x0 ~ 1e-13 < atol0, an atol0 of 1e-6 leaves x0 uncontrolled (relative error >> 1%); atol0 =
  // 1e-20 keeps it under relative control. Measured relative errors over the drivers: 5.8e-8 .. 1.2e-4
  // and 5.4e2 .. 1.0e7.
  const auto relative_error = [](const std::vector<double>& atol) {
    auto opt = D::options(1e-6, 0);
    opt.tolerances.atol_vector = atol;
    const FastAndSlowDecay m;
    const auto r = gyro::integrate(m, 0.0, m.exact(0), 30.0, gyro::NoObserver{}, opt);
    return std::abs(r.x[0] - m.exact(30)[0]) / m.exact(30)[0];
  };
  const double tight = relative_error({1e-20, 1e-6});
  const double loose = relative_error({1e-6, 1e-20});
  CHECK_THAT(tight, WithinAbs(0, 1e-3));
  CHECK(loose > 1e-2);
}

TEMPLATE_TEST_CASE("a driver reports a NaN right-hand side as a solver error at the time reached",
                   "[ode][conformance][errors]", GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  try {
    gyro::integrate(NanModel{}, 0.0, NanModel::State(0), 2.0, gyro::NoObserver{}, D::options(1e-8, 1e-10));
    FAIL("no exception");
  } catch (const gyro::SolverError& e) {
    // the RHS is finite on [0, 1): the driver gets that far and no further
    CHECK(e.call() == D::kCall);
    CHECK(e.flag() == D::kNanFlag);
    CHECK(e.time() > 0.99);
    CHECK(e.time() <= 1.0 + D::kNanOvershoot);
    CHECK_THAT(e.what(), Contains(std::string(D::kCall) + " failed with " + std::string(D::kNanFlag) + " at t = "));
  }
}

TEMPLATE_TEST_CASE("a driver lets an exception thrown by the model propagate unchanged", "[ode][conformance][errors]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  CHECK_THROWS_MATCHES(gyro::integrate(ThrowingModel{}, 0.0, ThrowingModel::State(0), 2.0, gyro::NoObserver{},
                                       D::options(1e-8, 1e-10)),
                       std::domain_error, Message("model left its domain"));
}

TEMPLATE_TEST_CASE("a driver stops with a named error after max_steps", "[ode][conformance][errors]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  constexpr long kMaxSteps = 20;
  auto opt = D::options(1e-8, 1e-10);
  opt.max_steps = kMaxSteps;
  try {
    gyro::integrate(Osc{}, 0.0, Osc::State(1, 0), 1000.0, gyro::NoObserver{}, opt);
    FAIL("no exception");
  } catch (const gyro::SolverError& e) {
    CHECK(e.call() == D::kCall);
    CHECK(e.flag() == D::too_many_steps_flag(kMaxSteps));
    CHECK(e.time() > 0);
    CHECK(e.time() < 1000);
    CHECK_THAT(e.what(),
               Contains(std::string(D::kCall) + " failed with " + D::too_many_steps_flag(kMaxSteps) + " at t = "));
  }
}

TEMPLATE_TEST_CASE("a driver rejects bad tolerances and initial values by name", "[ode][conformance][errors]",
                   GYRO_ALL_DRIVERS) {
  using D = TestType;
  INFO(std::string(D::kName));
  const Osc osc;
  const Osc::State x0(1, 0);
  REQUIRE_THROWS_WITH(gyro::integrate(osc, 0.0, x0, 1.0, gyro::NoObserver{}, D::options(-1e-8, 1e-10)),
                      "rtol: expected a finite value > 0, got -1e-08");
  auto opt = D::options(1e-8, 1e-10);
  opt.tolerances.atol_vector = {1e-8};
  REQUIRE_THROWS_WITH(gyro::integrate(osc, 0.0, x0, 1.0, gyro::NoObserver{}, opt),
                      "atol_vector: expected size 2, got size 1");
  opt.tolerances.atol_vector = {1e-8, -1};
  REQUIRE_THROWS_WITH(gyro::integrate(osc, 0.0, x0, 1.0, gyro::NoObserver{}, opt),
                      "atol_vector: expected a finite value >= 0, got -1");
  const auto defaults = D::options(1e-8, 1e-10);
  REQUIRE_THROWS_WITH(gyro::integrate(osc, 0.0, Osc::State(std::nan(""), 0), 1.0, gyro::NoObserver{}, defaults),
                      "x0[0]: expected a finite value, got nan");
  REQUIRE_THROWS_WITH(gyro::integrate(osc, 0.0, x0, -1.0, gyro::NoObserver{}, defaults),
                      "t_end: expected t_end >= t0 = 0, got -1");
}
