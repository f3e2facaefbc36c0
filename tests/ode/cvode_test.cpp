#include "gyro/ode/cvode.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using gyro::CvodeOptions;
using gyro::integrate_cvode;
using gyro::testing::HarmonicOscillator;
using gyro::testing::LinearSpiral;

namespace {

using Osc = HarmonicOscillator<double>;
using Spiral = LinearSpiral<double>;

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

CvodeOptions variant(const std::string& name) {
  CvodeOptions o;
  if (name == "adams fixed point") o.iteration = CvodeOptions::Iteration::fixed_point;
  if (name == "bdf") o.method = CvodeOptions::Method::bdf;
  return o;
}

/// End errors against the exact solution for rtol = atol = 1e-4, 1e-6, ..., 1e-12.
template <class Model>
std::vector<double> end_errors(const Model& m, const typename Model::State& x0, double t_end, const CvodeOptions& base,
                               const std::vector<double>& tols) {
  std::vector<double> errors;
  for (double tol : tols) {
    CvodeOptions o = base;
    o.tolerances.rtol = tol;
    o.tolerances.atol = tol;
    const auto r = integrate_cvode(m, 0.0, x0, t_end, gyro::NoObserver{}, o);
    REQUIRE(r.t == t_end);
    errors.push_back((r.x - m.exact(t_end, x0)).template lpNorm<Eigen::Infinity>());
  }
  return errors;
}

}  // namespace

TEST_CASE("CVODE's end error is proportional to the tolerance for Adams (Newton, fixed point) and BDF",
          "[ode][cvode]") {
  // CVODE controls the local error per step against rtol |y| + atol; the global error of a
  // variable-order, variable-step multistep method is then (approximately) proportional to the
  // tolerance: log err against log tol has slope ~1. Measured slopes are 0.84..1.01; 0.75..1.25 allows
  // for the order switching, and any broken tolerance path (ignored, or fixed step) gives ~0.
  const std::vector<double> tols = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  for (const std::string name : {"adams newton", "adams fixed point", "bdf"}) {
    INFO(name);
    const auto osc_err = end_errors(Osc{}, Osc::State(1, 0), 10.0, variant(name), tols);
    const auto sp_err = end_errors(Spiral{}, Spiral::State(1, -0.5, 2), 5.0, variant(name), tols);
    for (std::size_t i = 0; i + 1 < tols.size(); ++i) {
      CAPTURE(i, osc_err[i], sp_err[i]);
      CHECK(osc_err[i + 1] < osc_err[i]);
      CHECK(sp_err[i + 1] < sp_err[i]);
    }
    const double osc_slope = log_log_slope(tols, osc_err), sp_slope = log_log_slope(tols, sp_err);
    CAPTURE(osc_slope, sp_slope);
    CHECK(osc_slope > 0.75);
    CHECK(osc_slope < 1.25);
    CHECK(sp_slope > 0.75);
    CHECK(sp_slope < 1.25);
    // over 10 time units the global error stays within a few hundred tolerances (measured <= 244 tol, BDF)
    for (std::size_t i = 0; i < tols.size(); ++i) CHECK(osc_err[i] < 500 * tols[i]);
  }
}

namespace {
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
/// x0' = -x0 (decays to e^-30 ~ 1e-13 by t = 30) beside a slow decay x1' = -x1 / 100.
struct FastAndSlowDecay {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  void rhs(double, const State& x, State& dx) const { dx << -x[0], -0.01 * x[1]; }
  State exact(double t) const { return State(std::exp(-t), std::exp(-0.01 * t)); }
};
double decayed_relative_error(const std::vector<double>& atol) {
  CvodeOptions opt;
  opt.tolerances.rtol = 1e-6;
  opt.tolerances.atol_vector = atol;
  const FastAndSlowDecay m;
  const auto r = integrate_cvode(m, 0.0, m.exact(0), 30.0, gyro::NoObserver{}, opt);
  return std::abs(r.x[0] - m.exact(30)[0]) / m.exact(30)[0];
}
}  // namespace

TEST_CASE("CVODE applies a per-component absolute tolerance to its own component", "[ode][cvode][tolerances]") {
  // Once x0 ~ 1e-13 < atol0, an atol0 of 1e-6 leaves x0 uncontrolled (relative error >> 1%);
  // atol0 = 1e-20 keeps it under relative control. Measured relative errors: 8.2e-5 and 2.0e4.
  const double tight = decayed_relative_error({1e-20, 1e-6});
  const double loose = decayed_relative_error({1e-6, 1e-20});
  CAPTURE(tight, loose);
  CHECK(tight < 1e-3);
  CHECK(loose > 1e-2);
}

TEST_CASE("CVODE rejects a per-component tolerance of the wrong size or sign", "[ode][cvode][errors]") {
  CvodeOptions opt;
  opt.tolerances.atol_vector = {1e-8};
  REQUIRE_THROWS_WITH(integrate_cvode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "atol_vector: expected size 2, got size 1");
  opt.tolerances.atol_vector = {1e-8, -1};
  REQUIRE_THROWS_WITH(integrate_cvode(Osc{}, 0.0, Osc::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "atol_vector: expected a finite value >= 0, got -1");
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
  CHECK(remedied < 5e-9);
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
  CHECK(remedied < 3e-8);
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

TEST_CASE("CVODE reports too many steps with CV_TOO_MUCH_WORK and the time reached", "[ode][cvode][errors]") {
  CvodeOptions opt;
  opt.max_steps = 50;
  try {
    integrate_cvode(Osc{}, 0.0, Osc::State(1, 0), 1000.0, gyro::NoObserver{}, opt);
    FAIL("no exception");
  } catch (const gyro::SolverError& e) {
    CHECK(e.call() == "CVode");
    CHECK(e.flag() == "CV_TOO_MUCH_WORK");
    CHECK(e.time() > 0);
    CHECK(e.time() < 1000);
    CHECK_THAT(e.what(), Contains("CVode failed with CV_TOO_MUCH_WORK at t = "));
  }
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
