// integrate_piecewise and advance_across: one DOP853 integrator that steps exactly onto each breakpoint and
// restarts there, with outputs from the dense output at t0 + k dt.

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "gyro/ode/dop853.hpp"
#include "gyro/ode/piecewise.hpp"

namespace {

// x'' + x = f(t), f continuous and piecewise linear in t with kinks at the nodes: f'' is a sum of deltas, so
// the right-hand side is not smooth there. On a segment [tau, tau'] where f = a + b (t - tau) the solution is
// x = a + b (t - tau) + C cos(t - tau) + D sin(t - tau), with C, D from x and x' at tau: the closed form.
struct KinkedForcing {
  std::vector<double> nodes;   // the kinks, ascending
  std::vector<double> values;  // f at the nodes; constant before the first and after the last

  template <class S>
  S operator()(S t) const {
    if (t <= S(nodes.front())) return S(values.front());
    if (t >= S(nodes.back())) return S(values.back());
    const auto i = static_cast<std::size_t>(
        std::upper_bound(nodes.begin(), nodes.end(), static_cast<double>(t)) - nodes.begin() - 1);
    const S slope = S(values[i + 1] - values[i]) / S(nodes[i + 1] - nodes[i]);
    return S(values[i]) + slope * (t - S(nodes[i]));
  }
};

struct ForcedOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  KinkedForcing f;
  std::vector<double>* rhs_times = nullptr;  // optional: the times of the rhs evaluations
  void rhs(double t, const State& x, State& dx) const {
    if (rhs_times) rhs_times->push_back(t);
    dx << x[1], -x[0] + f(t);
  }
};

/// The closed-form solution at t from (t0, x0), segment by segment in long double.
Eigen::Vector2d exact(const KinkedForcing& f, double t0, const Eigen::Vector2d& x0, double t) {
  using L = long double;
  L tau = t0, x = x0[0], v = x0[1];
  std::vector<double> cuts;
  for (const double n : f.nodes)
    if (n > t0 && n < t) cuts.push_back(n);
  cuts.push_back(t);
  for (const double next : cuts) {
    const L a = f(tau), b = L(next) > tau ? (f(L(next)) - a) / (L(next) - tau) : 0;  // f is linear on [tau, next]
    if (!(L(next) > tau)) continue;
    const L C = x - a, D = v - b, s = L(next) - tau;
    x = a + b * s + C * std::cos(s) + D * std::sin(s);
    v = b - C * std::sin(s) + D * std::cos(s);
    tau = next;
  }
  return {static_cast<double>(x), static_cast<double>(v)};
}

ForcedOscillator oscillator() {
  return {KinkedForcing{{0.7, 2.3, 4.1, 4.6, 7.0}, {0.0, 3.0, -2.0, 1.5, 0.5}}, nullptr};
}

gyro::Dop853Options tight(double rtol) {
  gyro::Dop853Options o;
  o.tolerances.rtol = rtol;
  o.tolerances.atol = rtol;
  return o;
}

}  // namespace

TEST_CASE("integrate_piecewise follows the closed form across the kinks within its tolerance",
          "[ode][piecewise]") {
  const auto m = oscillator();
  const double t0 = 0.1, t_end = 9.5, dt = 0.3;
  const Eigen::Vector2d x0(0.5, -0.2);
  for (const double rtol : {1e-8, 1e-11}) {
    double worst = 0;
    long n = 0;
    const long calls = gyro::integrate_piecewise(
        m, t0, x0, t_end, dt,
        [&](double t, const Eigen::Vector2d& x) {
          ++n;
          worst = std::max(worst, (x - exact(m.f, t0, x0, t)).cwiseAbs().maxCoeff());
        },
        tight(rtol), m.f.nodes);
    CHECK(calls == n);
    CHECK(n == 33);  // t0, 31 uniform outputs before t_end, t_end
    // |x| <= 4 over ~1.5 periods: DOP853's global error at rtol = atol is a few rtol (measured 4.6 rtol at 1e-8,
    // 5-10 rtol at 1e-11); the bound is 20 rtol (|x| + 1)
    CHECK(worst < 20 * rtol * 5);
  }
}

TEST_CASE("run_schedule with breakpoints lands every step on them: no step straddles one", "[ode][piecewise]") {
  auto m = oscillator();
  const double t0 = 0.1, t_end = 9.5;
  const Eigen::Vector2d x0(0.5, -0.2);
  auto opt = tight(1e-10);
  opt.output = gyro::OutputSchedule::every_step();
  gyro::Dop853Integrator<ForcedOscillator> in(m, opt);
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  std::vector<double> ends;
  auto obs = [&](double t, const Eigen::Vector2d&) { ends.push_back(t); };
  const gyro::detail::Stopwatch clock;
  const auto r = gyro::detail::run_schedule(in, t0, x0, t_end, obs, opt.output, false, clock,
                                            std::span<const double>(m.f.nodes));
  REQUIRE(r.t == t_end);
  // the observer sees t0 and every step's end: steps partition [t0, t_end], so a breakpoint that is a step's end
  // lies inside none
  REQUIRE(std::is_sorted(ends.begin(), ends.end()));
  for (const double b : m.f.nodes) CHECK(std::find(ends.begin(), ends.end(), b) != ends.end());
  CHECK(static_cast<long>(ends.size()) == r.stats.steps + 1);
  CHECK((r.x - exact(m.f, t0, x0, t_end)).cwiseAbs().maxCoeff() < 20 * 1e-10 * 5);
  // without the breakpoints the error control finds each kink by rejecting steps (a cascade per kink)
  auto plain = opt;
  plain.output = gyro::OutputSchedule::end_only();
  const auto rp = gyro::integrate_dop853(m, t0, x0, t_end, gyro::NoObserver{}, plain);
  INFO("rejected steps: " << r.stats.error_test_failures << " with breakpoints, " << rp.stats.error_test_failures
                          << " without");
  CHECK(10 * r.stats.error_test_failures < rp.stats.error_test_failures);
  CHECK(r.stats.steps < rp.stats.steps);

  // integrate_piecewise: the right-hand side is evaluated exactly at each breakpoint (the step's end and the
  // restart), and after the first evaluation beyond a breakpoint never again before it
  std::vector<double> times;
  m.rhs_times = &times;
  gyro::integrate_piecewise(m, t0, x0, t_end, 1.0, [](double, const Eigen::Vector2d&) {}, tight(1e-10), m.f.nodes);
  for (const double b : m.f.nodes) {
    CHECK(std::count(times.begin(), times.end(), b) >= 2);
    const auto beyond = std::find_if(times.begin(), times.end(), [&](double t) { return t > b; });
    CHECK(std::none_of(beyond, times.end(), [&](double t) { return t < b; }));
  }
}

TEST_CASE("integrate_piecewise reports t0 + k dt exactly, once, also on a breakpoint", "[ode][piecewise]") {
  auto m = oscillator();
  const double t0 = 0.1, dt = 0.3, t_end = 0.1 + 20 * 0.3;
  m.f.nodes[2] = t0 + 10 * dt;  // a breakpoint on an output time
  const Eigen::Vector2d x0(0.5, -0.2);
  std::vector<double> ts;
  std::vector<Eigen::Vector2d> xs;
  gyro::integrate_piecewise(
      m, t0, x0, t_end, dt,
      [&](double t, const Eigen::Vector2d& x) {
        ts.push_back(t);
        xs.push_back(x);
      },
      tight(1e-10), m.f.nodes);
  REQUIRE(ts.size() == 21);
  for (std::size_t k = 0; k < ts.size(); ++k) CHECK(ts[k] == t0 + static_cast<double>(k) * dt);  // not accumulated
  for (std::size_t k = 0; k < ts.size(); ++k)
    CHECK((xs[k] - exact(m.f, t0, x0, ts[k])).cwiseAbs().maxCoeff() < 20 * 1e-10 * 5);

  // the observer may stop the run; the calls are counted up to and with the one that said stop
  long seen = 0;
  const long calls = gyro::integrate_piecewise(
      m, t0, x0, t_end, dt, [&](double, const Eigen::Vector2d&) { return ++seen < 5; }, tight(1e-10), m.f.nodes);
  CHECK(calls == 5);
  CHECK(seen == 5);
  // t_end == t0: one call
  CHECK(gyro::integrate_piecewise(m, t0, x0, t0, dt, [](double, const Eigen::Vector2d&) {}, tight(1e-10)) == 1);
}

TEST_CASE("advance_across: many calls give the numbers of one run bit for bit, breakpoints as targets included",
          "[ode][piecewise]") {
  const auto m = oscillator();
  const double t0 = 0.1, t_end = 9.5, dt = 0.3;
  const Eigen::Vector2d x0(0.5, -0.2);
  const auto opt = tight(1e-10);
  const std::span<const double> bps(m.f.nodes);

  // integrate_piecewise's outputs (stop time t_end)
  std::vector<double> ts;
  std::vector<Eigen::Vector2d> xs;
  gyro::integrate_piecewise(
      m, t0, x0, t_end, dt,
      [&](double t, const Eigen::Vector2d& x) {
        ts.push_back(t);
        xs.push_back(x);
      },
      opt, bps);

  // the same times through advance_across, one call each
  gyro::Dop853Integrator<ForcedOscillator> many(m, opt);
  many.reset(t0, x0);
  many.set_stop_time(t_end);
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const Eigen::Vector2d x = gyro::advance_across(many, ts[k], bps);
    CHECK(x[0] == xs[k][0]);
    CHECK(x[1] == xs[k][1]);
    CHECK(many.stop_time() == t_end);  // the caller's stop time is put back
  }

  // one call to t_end, against calls at every breakpoint and between them: the same steps, the same end
  gyro::Dop853Integrator<ForcedOscillator> one(m, opt);
  one.reset(t0, x0);
  one.set_stop_time(t_end);
  const Eigen::Vector2d x_one = gyro::advance_across(one, t_end, bps);
  gyro::Dop853Integrator<ForcedOscillator> hops(m, opt);
  hops.reset(t0, x0);
  hops.set_stop_time(t_end);
  std::vector<double> targets(m.f.nodes);
  for (double t = 0.55; t < t_end; t += 0.77) targets.push_back(t);
  std::sort(targets.begin(), targets.end());
  for (const double t : targets) {
    const Eigen::Vector2d x = gyro::advance_across(hops, t, bps);
    CHECK((x - exact(m.f, t0, x0, t)).cwiseAbs().maxCoeff() < 20 * 1e-10 * 5);
    CHECK(hops.stop_time() == t_end);
  }
  const Eigen::Vector2d x_hops = gyro::advance_across(hops, t_end, bps);
  CHECK(x_hops[0] == x_one[0]);
  CHECK(x_hops[1] == x_one[1]);
  CHECK(hops.stats().steps == one.stats().steps);
  CHECK(hops.stats().error_test_failures == one.stats().error_test_failures);
  CHECK(one.stats().steps == many.stats().steps);

  // a target inside the last step, after it landed on a breakpoint, still reads that step's dense output
  gyro::Dop853Integrator<ForcedOscillator> back(m, opt);
  back.reset(t0, x0);  // no stop time: it comes back as the largest finite time, which bounds nothing
  gyro::advance_across(back, 2.2, bps);  // the last step ends on 2.3 at the latest
  CHECK(back.time() <= 2.3);
  CHECK(back.stop_time() == std::numeric_limits<double>::max());
  const double inside = std::max(back.previous_time(), 2.25);
  CHECK((gyro::advance_across(back, inside, bps) - exact(m.f, t0, x0, inside)).cwiseAbs().maxCoeff() < 5e-8);
}

TEST_CASE("integrate_piecewise and advance_across reject bad input, naming it", "[ode][piecewise][errors]") {
  const auto m = oscillator();
  const Eigen::Vector2d x0(0.5, -0.2);
  const auto field_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const gyro::InvalidParameter& e) {
      return e.field();
    }
    return "no exception";
  };
  const std::vector<double> unsorted{1.0, 3.0, 2.0}, nan_bp{1.0, NAN};
  const auto noop = [](double, const Eigen::Vector2d&) {};
  CHECK(field_of([&] { gyro::integrate_piecewise(m, 0.0, x0, 5.0, 0.5, noop, tight(1e-8), unsorted); }) ==
        "breakpoints");
  CHECK(field_of([&] { gyro::integrate_piecewise(m, 0.0, x0, 5.0, 0.5, noop, tight(1e-8), nan_bp); }) ==
        "breakpoints");
  CHECK(field_of([&] { gyro::integrate_piecewise(m, 0.0, x0, 5.0, 0.0, noop, tight(1e-8)); }) == "dt_out");
  CHECK(field_of([&] { gyro::integrate_piecewise(m, 0.0, x0, 5.0, -1.0, noop, tight(1e-8)); }) == "dt_out");
  CHECK(field_of([&] { gyro::integrate_piecewise(m, 0.0, x0, -1.0, 0.5, noop, tight(1e-8)); }) == "t_end");
  gyro::Dop853Integrator<ForcedOscillator> in(m, tight(1e-8));
  in.reset(0.0, x0);
  in.set_stop_time(5.0);
  CHECK(field_of([&] { gyro::advance_across(in, 1.0, unsorted); }) == "breakpoints");
  CHECK(field_of([&] { gyro::advance_across(in, 6.0, std::span<const double>(m.f.nodes)); }) == "t");
  CHECK(in.time() == 0.0);  // nothing was stepped
  CHECK(in.stop_time() == 5.0);
}
