#include "gyro/ode/cvode.hpp"

// What only CVODE does: Newton's analytic and difference-quotient Jacobians, projection onto the model's
// invariant manifold (BDF), its step-holding bounds and the long-run remedy. The checks every driver
// shares, for Adams with Newton and fixed-point iteration and for BDF (accuracy and tolerance
// proportionality, per-component tolerances, output schedules, events, stops, errors, option checks), are
// in driver_conformance_test.cpp.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "support/test_models.hpp"

using Catch::Matchers::WithinAbs;
using gyro::CvodeOptions;
using gyro::integrate_cvode;
using gyro::testing::HarmonicOscillator;

namespace {
using Osc = HarmonicOscillator<double>;

/// The oscillator with a Jacobian that counts its calls.
struct CountingJacobianOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  mutable long jacobian_calls = 0;
  void rhs(double t, const State& x, State& dx) const { Osc{}.rhs(t, x, dx); }
  void jacobian(double t, const State& x, Eigen::Matrix2d& J) const {
    ++jacobian_calls;
    Osc{}.jacobian(t, x, J);
  }
};
static_assert(gyro::HasJacobian<CountingJacobianOscillator>);
/// The oscillator without a Jacobian: CVODE falls back to difference quotients.
struct PlainOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  void rhs(double t, const State& x, State& dx) const { Osc{}.rhs(t, x, dx); }
};
}  // namespace

TEST_CASE("CVODE Newton uses the model's analytic Jacobian when it has one", "[ode][cvode][jacobian]") {
  for (auto method : {CvodeOptions::Method::adams, CvodeOptions::Method::bdf}) {
    CvodeOptions opt;
    opt.method = method;
    const CountingJacobianOscillator model;
    const auto r = integrate_cvode(model, 0.0, Eigen::Vector2d(1, 0), 20.0, gyro::NoObserver{}, opt);
    CHECK(r.stats.jacobian_evals > 0);
    CHECK(model.jacobian_calls == r.stats.jacobian_evals);
  }
  // fixed-point iteration has no linear system, so no Jacobian
  CvodeOptions fp;
  fp.iteration = CvodeOptions::Iteration::fixed_point;
  const CountingJacobianOscillator model;
  const auto r = integrate_cvode(model, 0.0, Eigen::Vector2d(1, 0), 20.0, gyro::NoObserver{}, fp);
  CHECK(r.stats.jacobian_evals == 0);
  CHECK(model.jacobian_calls == 0);
}

TEST_CASE("CVODE counts the RHS evaluations of a difference-quotient Jacobian", "[ode][cvode][jacobian]") {
  // Without an analytic Jacobian each dense difference-quotient Jacobian costs N = 2 extra RHS
  // evaluations, which rhs_evals includes (CVodeGetNumLinRhsEvals).
  CvodeOptions opt;
  opt.method = CvodeOptions::Method::bdf;
  const auto dq = integrate_cvode(PlainOscillator{}, 0.0, Eigen::Vector2d(1, 0), 20.0, gyro::NoObserver{}, opt);
  const auto an =
      integrate_cvode(CountingJacobianOscillator{}, 0.0, Eigen::Vector2d(1, 0), 20.0, gyro::NoObserver{}, opt);
  REQUIRE(dq.stats.jacobian_evals > 0);
  // both follow the same steps (the DQ Jacobian of a linear RHS is exact to round-off)
  CHECK(dq.stats.steps == an.stats.steps);
  CHECK(dq.stats.rhs_evals - an.stats.rhs_evals == 2 * dq.stats.jacobian_evals);
}

namespace {
/// End error after `periods` periods of the unit oscillator x0 = (1, 0).
double long_run_error(double periods, const CvodeOptions& opt) {
  const Osc osc;
  const double t_end = 2 * M_PI * periods;
  const auto r = integrate_cvode(osc, 0.0, Osc::State(1, 0), t_end, gyro::NoObserver{}, opt);
  return (r.x - osc.exact(t_end, Osc::State(1, 0))).lpNorm<Eigen::Infinity>();
}
CvodeOptions defaults(double rtol) {
  CvodeOptions o;
  o.tolerances.rtol = rtol;
  o.tolerances.atol = rtol / 100;
  return o;
}
}  // namespace

TEST_CASE("CVODE's default step holding floors the long-run error and long_run() lowers it", "[ode][cvode][long run]") {
  // CVODE keeps h while h_new/h is in (0, 1.5) and sums t += h: with h held, every addition rounds the
  // same way, and after N steps t is off by up to N ulp(t)/2, a phase error no tolerance removes.
  // 2e3 periods (~2.5e5 steps, ulp(t) = 1.8e-12): the default floors at 2.6e-8..5.6e-8 for
  // rtol 1e-11..1e-13, long_run at rtol 1e-13 measures 2.0e-9.
  constexpr double kPeriods = 2e3;
  double default_best = 1;
  for (double rtol : {1e-11, 1e-12, 1e-13})
    default_best = std::min(default_best, long_run_error(kPeriods, defaults(rtol)));
  const double remedied = long_run_error(kPeriods, CvodeOptions::long_run(1e-13, 1e-15));
  CAPTURE(default_best, remedied);
  CHECK(default_best > 1e-8);
  CHECK_THAT(remedied, WithinAbs(0, 5e-9));
}

TEST_CASE("CVODE's long-run floor over 1e4 periods", "[ode][cvode][long run][.slow]") {
  // The same as above over 1e4 periods (~1.5e6 steps): default 1.0e-6..2.0e-6 for rtol 1e-11..1e-13,
  // long_run at rtol 1e-13 1.1e-8.
  constexpr double kPeriods = 1e4;
  double default_best = 1;
  for (double rtol : {1e-11, 1e-12, 1e-13})
    default_best = std::min(default_best, long_run_error(kPeriods, defaults(rtol)));
  const double remedied = long_run_error(kPeriods, CvodeOptions::long_run(1e-13, 1e-15));
  CAPTURE(default_best, remedied);
  CHECK(default_best > 5e-7);
  CHECK_THAT(remedied, WithinAbs(0, 3e-8));
}

TEST_CASE("CVODE rejects step-holding bounds that SUNDIALS 6.4.1 would silently ignore", "[ode][cvode][errors]") {
  CvodeOptions opt;
  opt.hold_step_eta_min = 1;
  opt.hold_step_eta_max = 1;
  REQUIRE_THROWS_WITH(integrate_cvode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "hold_step_eta_min: expected a value in [0, 1) (or < 0 for the default), got 1");
  opt.hold_step_eta_min = 0.5;
  REQUIRE_THROWS_WITH(integrate_cvode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "hold_step_eta_max: expected a value > 1 (or < 0 for the default), got 1");
}

namespace {
/// The oscillator with its energy as first integral and a projection back onto the energy level.
struct ProjectedOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  double energy = 1;  ///< x1^2 + x0^2 on the manifold
  void rhs(double t, const State& x, State& dx) const { Osc{}.rhs(t, x, dx); }
  void jacobian(double t, const State& x, Eigen::Matrix2d& J) const { Osc{}.jacobian(t, x, J); }
  double first_integral(double, const State& x) const { return x.squaredNorm(); }
  void project(double, State& x) const { x *= std::sqrt(energy / x.squaredNorm()); }
};
static_assert(gyro::HasProjection<ProjectedOscillator>);
}  // namespace

TEST_CASE("CVODE BDF with the model's projection keeps the first integral closer", "[ode][cvode][projection]") {
  // BDF damps oscillations: its energy drifts by ~tolerance per period. Projecting onto x^2 + v^2 = 1
  // removes the drift down to round-off. Measured over 200 time units: 3.0e-4 unprojected, 0 projected.
  CvodeOptions opt;
  opt.method = CvodeOptions::Method::bdf;
  opt.tolerances.rtol = 1e-6;
  opt.tolerances.atol = 1e-8;
  const ProjectedOscillator m;
  const auto drift = [&](bool project) {
    opt.project = project;
    const auto r = integrate_cvode(m, 0.0, Eigen::Vector2d(1, 0), 200.0, gyro::NoObserver{}, opt);
    return std::abs(m.first_integral(r.t, r.x) - 1);
  };
  const double with = drift(true), without = drift(false);
  CAPTURE(with, without);
  CHECK(with < without / 100);
}
