#include "gyro/ode/dop853.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "support/test_models.hpp"

using gyro::Dop853Options;
using gyro::integrate_dop853;
using gyro::testing::HarmonicOscillator;
using gyro::testing::LinearSpiral;

namespace {

template <class S>
S fixed_step_error(S h, S t_end = 10) {
  HarmonicOscillator<S> osc;
  const typename HarmonicOscillator<S>::State x0(1, 0);
  Dop853Options opt;
  opt.fixed_step = static_cast<double>(h);
  auto r = integrate_dop853(osc, S(0), x0, t_end, gyro::NoObserver{}, opt);
  return (r.x - osc.exact(t_end, x0)).template lpNorm<Eigen::Infinity>();
}

}  // namespace

TEST_CASE("DOP853 converges at order 8 with a fixed step", "[ode][dop853]") {
  // Global error ~ C h^8: halving h divides it by 2^8 = 256. Steps 0.4 -> 0.2 keep the error far above
  // double round-off (1e-9 .. 1e-12), so the measured order is the method's.
  const double e1 = fixed_step_error(0.4), e2 = fixed_step_error(0.2);
  const double order = std::log2(e1 / e2);
  CHECK(order > 7.6);
  CHECK(order < 8.6);
}

TEST_CASE("DOP853's dense output is accurate between steps to the method's order", "[ode][dop853]") {
  // Uniform output at dt = 0.05 with fixed steps 0.4 and 0.2: the interpolant (local order 7, global
  // error of the states h^8) must keep the order near 8 at off-step times too.
  const auto max_dense_error = [](double h) {
    HarmonicOscillator<double> osc;
    const HarmonicOscillator<double>::State x0(1, 0.5);
    Dop853Options opt;
    opt.fixed_step = h;
    opt.output = gyro::OutputSchedule::uniform(0.05);
    double worst = 0;
    integrate_dop853(
        osc, 0.0, x0, 10.0,
        [&](double t, const auto& x) {
          worst = std::max(worst, (x - osc.exact(t, x0)).template lpNorm<Eigen::Infinity>());
        },
        opt);
    return worst;
  };
  const double order = std::log2(max_dense_error(0.4) / max_dense_error(0.2));
  CHECK(order > 6.8);
  CHECK(order < 8.8);
}

TEST_CASE("DOP853's error falls as the tolerance tightens", "[ode][dop853]") {
  LinearSpiral<double> sys;
  const LinearSpiral<double>::State x0(1, -0.5, 2);
  std::vector<double> errors;
  for (double tol : {1e-6, 1e-9, 1e-12}) {
    Dop853Options opt;
    opt.tolerances.rtol = tol;
    opt.tolerances.atol = tol;
    auto r = integrate_dop853(sys, 0.0, x0, 5.0, gyro::NoObserver{}, opt);
    errors.push_back((r.x - sys.exact(5.0, x0)).lpNorm<Eigen::Infinity>());
    // per-step error control keeps the global error within a small multiple of the tolerance here
    CHECK(errors.back() < 10 * tol);
  }
  // tolerance proportionality: three decades of tolerance buy at least two decades of error
  CHECK(errors[0] / errors[1] > 100);
  CHECK(errors[1] / errors[2] > 100);
}

TEST_CASE("DOP853 integrates long double models beyond double precision", "[ode][dop853][long double]") {
  HarmonicOscillator<long double> osc;
  const HarmonicOscillator<long double>::State x0(1, 0);
  Dop853Options opt;
  opt.tolerances.rtol = 1e-17;
  opt.tolerances.atol = 1e-19;
  auto r = integrate_dop853(osc, 0.0L, x0, 20.0L, gyro::NoObserver{}, opt);
  const long double err = (r.x - osc.exact(20.0L, x0)).lpNorm<Eigen::Infinity>();
  // double's epsilon is 2.2e-16: an error this small needs the long double path end to end
  CHECK(err < 2e-16L);
}

TEST_CASE("DOP853 reports uniform output times as exact multiples t0 + k dt", "[ode][dop853]") {
  HarmonicOscillator<double> osc;
  Dop853Options opt;
  opt.output = gyro::OutputSchedule::uniform(0.1);
  std::vector<double> times;
  integrate_dop853(
      osc, 0.3, HarmonicOscillator<double>::State(1, 0), 10.3, [&](double t, const auto&) { times.push_back(t); }, opt);
  REQUIRE(times.size() == 101);
  for (std::size_t k = 0; k < times.size(); ++k) CHECK(times[k] == 0.3 + static_cast<double>(k) * 0.1);
}

TEST_CASE("DOP853 locates events on the dense output to the requested tolerance", "[ode][dop853][events]") {
  HarmonicOscillator<double> osc;
  // zeros of x = cos t at pi/2 + k pi; falling ones at pi/2 + 2k pi
  auto model = gyro::with_events<2>(osc, [](double, const auto& x, auto& g) { g << x[0], x[1]; }, {-1, 0});
  Dop853Options opt;
  opt.tolerances.rtol = 1e-12;
  opt.tolerances.atol = 1e-12;
  std::vector<double> falling_x, any_v;
  auto r = integrate_dop853(model, 0.0, HarmonicOscillator<double>::State(1, 0), 20.0,
                            gyro::observe([](double, const auto&) {},
                                          [&](const auto& e) {
                                            (e.index == 0 ? falling_x : any_v).push_back(e.t);
                                            if (e.index == 0) CHECK(e.direction == -1);
                                          }),
                            opt);
  REQUIRE(falling_x.size() == 3);  // pi/2, 5pi/2, 9pi/2 < 20
  for (std::size_t k = 0; k < falling_x.size(); ++k)
    CHECK(std::abs(falling_x[k] - (M_PI / 2 + 2 * M_PI * static_cast<double>(k))) < 1e-10);
  REQUIRE(any_v.size() == 6);  // v = -sin t vanishes at k pi, k = 1..6
  for (std::size_t k = 0; k < any_v.size(); ++k) CHECK(std::abs(any_v[k] - M_PI * static_cast<double>(k + 1)) < 1e-10);
  CHECK(r.stats.events == 9);
}

TEST_CASE("DOP853 stops at an event when the observer says so", "[ode][dop853][events]") {
  HarmonicOscillator<double> osc;
  auto model = gyro::with_events<1>(osc, [](double, const auto& x, auto& g) { g[0] = x[0]; }, {0});
  auto r =
      integrate_dop853(model, 0.0, HarmonicOscillator<double>::State(1, 0), 20.0,
                       gyro::observe([](double, const auto&) {}, [](const auto&) { return false; }), Dop853Options{});
  CHECK(r.termination == gyro::Termination::event_stop);
  CHECK(std::abs(r.t - M_PI / 2) < 1e-9);
  CHECK(std::abs(r.x[0]) < 1e-9);
}

namespace {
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

TEST_CASE("DOP853 reports a NaN right-hand side as a step-size failure at the time reached", "[ode][dop853][errors]") {
  REQUIRE_THROWS_MATCHES(integrate_dop853(NanModel{}, 0.0, NanModel::State(0), 2.0), gyro::SolverError,
                         Catch::Matchers::Predicate<gyro::SolverError>([](const gyro::SolverError& e) {
                           return e.time() > 0.99 && e.time() <= 1.0 &&
                                  std::string(e.what()).find("step size too small") != std::string::npos;
                         }));
}

TEST_CASE("DOP853 lets an exception thrown by the model propagate", "[ode][dop853][errors]") {
  REQUIRE_THROWS_WITH(integrate_dop853(ThrowingModel{}, 0.0, ThrowingModel::State(0), 2.0), "model left its domain");
}

TEST_CASE("DOP853 stops with a named error after max_steps", "[ode][dop853][errors]") {
  Dop853Options opt;
  opt.max_steps = 10;
  REQUIRE_THROWS_WITH(integrate_dop853(HarmonicOscillator<double>{}, 0.0, HarmonicOscillator<double>::State(1, 0),
                                       1000.0, gyro::NoObserver{}, opt),
                      Catch::Matchers::Contains("too many steps (max_steps = 10)"));
}

TEST_CASE("DOP853 rejects bad options and initial values by name", "[ode][dop853][errors]") {
  Dop853Options opt;
  opt.tolerances.rtol = -1e-8;
  const HarmonicOscillator<double> osc;
  REQUIRE_THROWS_WITH(integrate_dop853(osc, 0.0, HarmonicOscillator<double>::State(1, 0), 1.0, gyro::NoObserver{}, opt),
                      "rtol: expected a finite value > 0, got -1e-08");
  REQUIRE_THROWS_WITH(integrate_dop853(osc, 0.0, HarmonicOscillator<double>::State(std::nan(""), 0), 1.0),
                      "x0[0]: expected a finite value, got nan");
  REQUIRE_THROWS_WITH(integrate_dop853(osc, 0.0, HarmonicOscillator<double>::State(1, 0), -1.0),
                      "t_end: expected t_end >= t0 = 0, got -1");
}
