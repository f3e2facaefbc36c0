#include "gyro/ode/taylor.hpp"

// The Taylor driver (include/gyro/ode/taylor.hpp) with its build-time kernels: the coefficients against exact
// series, the order of convergence, events located to round-off, long double, the Cardan gyro against DOP853.

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gyro/generated/taylor_kernels.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/taylor_ensemble.hpp"
#include "ode/taylor_models.hpp"
#include "taylor_test_kernels.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::TaylorIntegrator;
using gyro::TaylorOptions;

namespace {

TaylorOptions fixed(int order, double h) {
  TaylorOptions o;
  o.order = order;
  o.fixed_step = h;
  return o;
}

/// The end error of x'' = −x from (0, 1) to t = 10 with order p and fixed step h (x = sin t).
template <class S>
S oscillator_error(int p, S h) {
  using M = gyro::test::Oscillator<S>;
  const typename M::State x0(0, 1);
  const auto r = gyro::integrate_taylor(M{}, S(0), x0, S(10), gyro::NoObserver{}, fixed(p, double(h)));
  using std::cos, std::sin;
  return std::max(std::abs(r.x[0] - sin(S(10))), std::abs(r.x[1] - cos(S(10))));
}

}  // namespace

TEST_CASE("the Taylor coefficients are the exact series of exp, sin, 1/(1+t) and e^t", "[ode][taylor]") {
  using M = gyro::test::SeriesProbe<double>;
  TaylorIntegrator<M> in(M{}, fixed(20, 0.5));
  in.reset(0.0, M::State(2, 0, 0, 0));
  in.step();
  REQUIRE(in.order() == 20);
  double factorial = 1;
  for (int k = 1; k <= 20; ++k) {
    factorial *= k;
    // exact: u_k = 2/k!, sin t: (−1)^((k−1)/2)/k! for odd k, 0 for even; −1/(1+t): (−1)^(k+1); e^t: 1/k!.
    // Each coefficient is a sum of k terms of size ~|c_k|: a few ulp of it.
    const double sin_k = k % 2 == 0 ? 0.0 : ((k / 2) % 2 == 0 ? 1.0 : -1.0) / factorial;
    CHECK_THAT(in.coefficient(0, k), WithinRel(2 / factorial, 1e-14));
    CHECK_THAT(in.coefficient(1, k), WithinAbs(sin_k, 1e-15 / factorial));
    CHECK_THAT(in.coefficient(2, k), WithinRel(k % 2 == 1 ? 1.0 : -1.0, 1e-13));
    CHECK_THAT(in.coefficient(3, k), WithinRel(1 / factorial, 1e-14));
  }
}

TEST_CASE("the pendulum's energy has a constant Taylor series", "[ode][taylor]") {
  // E = ½θ'² − ω² cos θ is a first integral, so its series along the solution is E(t0): its coefficients above
  // order 0 cancel to round-off of the products that form them (|θ_k| ≲ 1 at this radius: 1e-15 · p).
  using M = gyro::test::Pendulum<double>;
  M model{2.5, 0};
  TaylorIntegrator<M> in(model, fixed(16, 0.3));
  in.reset(0.0, M::State(1.2, 0.4));
  for (int s = 0; s < 3; ++s) {
    const M::State x = in.state();
    in.step();
    // order 0 is E at the step's start, as the model's own double evaluation gives it (a few ulp)
    CHECK_THAT(in.event_coefficient(0, 0), WithinRel(0.5 * x[1] * x[1] - 2.5 * std::cos(x[0]), 1e-15));
    for (int k = 1; k <= in.order(); ++k) CHECK_THAT(in.event_coefficient(0, k), WithinAbs(0, 2e-14));
  }
}

TEST_CASE("the Taylor driver with a fixed step converges at its order", "[ode][taylor]") {
  // Global error C h^p: halving h divides it by 2^p. The steps keep the error far above round-off
  // (p = 4: 1e-4 .. 1e-6; p = 8: 1e-6 .. 1e-9), so the measured order is the method's.
  CHECK_THAT(std::log2(oscillator_error(4, 0.2) / oscillator_error(4, 0.1)), WithinAbs(4, 0.2));
  CHECK_THAT(std::log2(oscillator_error(8, 0.8) / oscillator_error(8, 0.4)), WithinAbs(8, 0.3));
}

TEST_CASE("the Taylor driver's error follows its tolerance, in double and long double", "[ode][taylor]") {
  // x = sin t to t = 100 (about 16 periods): Jorba–Zou's step keeps the local error ~ε, so the global error is
  // ~ε · steps (the steps' errors add up; there are ~60 at ε = 1e-9, ~100 at 1e-16): bounded by 100 ε · steps.
  const auto run = [](auto tag, double eps) {
    using S = decltype(tag);
    using M = gyro::test::Oscillator<S>;
    TaylorOptions o;
    o.tolerances.rtol = o.tolerances.atol = eps;
    const auto r = gyro::integrate_taylor(M{}, S(0), typename M::State(0, 1), S(100), gyro::NoObserver{}, o);
    using std::sin;
    return std::pair{static_cast<double>(std::abs(r.x[0] - sin(S(100)))), r.stats.steps};
  };
  for (double eps : {1e-6, 1e-9, 1e-13}) {
    const auto [err, steps] = run(0.0, eps);
    CHECK(err < 100 * eps * double(steps));
    CHECK(err > 1e-17);  // not exact: a real error, so the bound above is tested
  }
  const auto [err_l, steps_l] = run(0.0L, 1.1e-18);
  CHECK(err_l < 100 * 1.1e-18 * double(steps_l));  // below double's round-off: long double arithmetic throughout
  CHECK(err_l < 1e-15);
}

TEST_CASE("the Taylor driver locates events to round-off", "[ode][taylor][events]") {
  // x = sin t crosses zero at kπ; at ε = 1e-16 (double) the solution's own error is ~1e-15, the location ~ulps of
  // t. Within one step the isolation finds both crossings of sin t = 0.999 at π/2 ± acos(0.999), 0.09 apart.
  const auto times = [](auto tag, double level, double eps, double t_end) {
    using S = decltype(tag);
    using M = gyro::test::Oscillator<S>;
    TaylorOptions o;
    o.tolerances.rtol = o.tolerances.atol = eps;
    std::vector<std::pair<S, int>> ev;
    gyro::integrate_taylor(
        M{level}, S(0), typename M::State(0, 1), S(t_end),
        gyro::observe([](S, const auto&) {}, [&](const auto& e) { ev.emplace_back(e.t, e.direction); }), o);
    return ev;
  };
  const auto zeros = times(0.0, 0.0, 1e-16, 10.0);
  REQUIRE(zeros.size() == 3);
  for (int k = 1; k <= 3; ++k) {
    CHECK_THAT(zeros[std::size_t(k - 1)].first, WithinAbs(k * std::numbers::pi, 2e-14));
    CHECK(zeros[std::size_t(k - 1)].second == (k % 2 == 1 ? -1 : +1));
  }
  const auto zeros_l = times(0.0L, 0.0, 1.1e-18, 10.0);
  REQUIRE(zeros_l.size() == 3);
  CHECK(std::abs(zeros_l[0].first - std::numbers::pi_v<long double>) < 1e-17L);  // long double: past double's ulp
  const auto peak = times(0.0, 0.999, 1e-16, 3.0);
  REQUIRE(peak.size() == 2);
  const double half = std::acos(0.999);
  CHECK_THAT(peak[0].first, WithinAbs(std::numbers::pi / 2 - half, 1e-12));  // acos's condition: 1/sin = 22
  CHECK_THAT(peak[1].first, WithinAbs(std::numbers::pi / 2 + half, 1e-12));
  CHECK(peak[0].second == +1);
  CHECK(peak[1].second == -1);
}

TEST_CASE("the Taylor driver's dense output is the step's Taylor polynomial", "[ode][taylor]") {
  // uniform outputs between steps of a tight run: as accurate as the steps (x = sin t, ε = 1e-14)
  using M = gyro::test::Oscillator<double>;
  TaylorOptions o;
  o.tolerances.rtol = o.tolerances.atol = 1e-14;
  o.output = gyro::OutputSchedule::uniform(0.01);
  double worst = 0;
  long n = 0;
  const auto r = gyro::integrate_taylor(
      M{}, 0.0, M::State(0, 1), 5.0,
      [&](double t, const M::State& x) { worst = std::max(worst, std::abs(x[0] - std::sin(t))), ++n; }, o);
  CHECK(n == 501);
  CHECK(r.stats.steps < 30);  // the outputs are interpolated, not stepped to
  CHECK(worst < 1e-13);
}

TEST_CASE("the Taylor driver's Cardan gyro kernel matches the model's rhs", "[ode][taylor][cardan]") {
  // x_1 = f(x0) (one evaluation, a few ulp); 2 x_2 = J f, against a central difference of f along f (error
  // ~δ² f''' ≈ 1e-7 relative at δ = 1e-4, which bounds the check).
  gyro::CardanParameters p;
  p.Omega = 100, p.a = 0.05;
  const gyro::CardanGyro<double> g(p);
  const auto x0 = gyro::CardanInitial{0.3, 0.2, 0.7, -0.4}.state(g);
  TaylorIntegrator<gyro::CardanGyro<double>> in(g, fixed(12, 1e-3));
  in.reset(0.0, x0);
  in.step();
  gyro::CardanGyro<double>::State f, fp, fm;
  g.rhs(0, x0, f);
  const double d = 1e-4;
  g.rhs(0, x0 + d * f, fp);
  g.rhs(0, x0 - d * f, fm);
  const gyro::CardanGyro<double>::State jf = (fp - fm) / (2 * d);
  for (int i = 0; i < 4; ++i) {
    CHECK_THAT(in.coefficient(i, 1), WithinRel(f[i], 1e-13));
    CHECK_THAT(2 * in.coefficient(i, 2), WithinRel(jf[i], 1e-6));
  }
}

TEST_CASE("the Taylor driver agrees with long-double DOP853 on the Cardan gyro", "[ode][taylor][cardan]") {
  // 50 nutation cycles at μ = 1e-2, parameters not the generator's (runtime values): the end states of two
  // independent methods in long double at ε = 1e-18 agree to their accumulated round-off (~1e-18 · steps · |x|);
  // the double run at ε = 1e-12 to ~1e-12 · steps · |x|, and the first integral (1.4) drifts by no more.
  gyro::CardanParameters p;
  p.Omega = 100, p.a = 0.05, p.phi = 0.7;
  const gyro::CardanGyro<long double> gl(p);
  const gyro::CardanGyro<double> g(p);
  const auto x0 = gyro::CardanInitial::released(0.3, 0.2).state(g);
  const long double t_end = 50 * 2 * std::numbers::pi / g.nutation_frequency(0.2);
  gyro::Dop853Options dop;
  dop.tolerances.rtol = dop.tolerances.atol = 1.1e-18;
  const auto ref = gyro::integrate_dop853(gl, 0.0L, x0.cast<long double>().eval(), t_end, gyro::NoObserver{}, dop);
  TaylorOptions tl;
  tl.tolerances.rtol = tl.tolerances.atol = 1.1e-18;
  const auto rl = gyro::integrate_taylor(gl, 0.0L, x0.cast<long double>().eval(), t_end, gyro::NoObserver{}, tl);
  const double scale = static_cast<double>(ref.x.cwiseAbs().maxCoeff());
  CHECK(static_cast<double>((rl.x - ref.x).cwiseAbs().maxCoeff()) < 1e-18 * double(ref.stats.steps) * scale * 10);
  TaylorOptions td;
  td.tolerances.rtol = td.tolerances.atol = 1e-12;
  const auto rd = gyro::integrate_taylor(g, 0.0, x0, static_cast<double>(t_end), gyro::NoObserver{}, td);
  const double err = static_cast<double>((rd.x.cast<long double>() - ref.x).cwiseAbs().maxCoeff());
  CHECK(err < 1e-12 * double(rd.stats.steps) * scale * 10);
  CHECK(err > 1e-16);  // a real error: the bound is tested
  const double e0 = g.first_integral(0, x0);
  CHECK(std::abs(g.first_integral(0, rd.x) - e0) < 1e-12 * double(rd.stats.steps) * std::abs(e0) * 10);
}

TEST_CASE("the Taylor integrator's save and restore continue bit for bit", "[ode][taylor][save]") {
  gyro::CardanParameters p;
  p.Omega = 100, p.a = 0.05;
  const gyro::CardanGyro<double> g(p);
  using G = gyro::CardanGyro<double>;
  const auto x0 = gyro::CardanInitial::released(0.3, 0.2).state(g);
  TaylorOptions o;
  o.tolerances.rtol = o.tolerances.atol = 1e-12;
  TaylorIntegrator<G> in(g, o);
  in.reset(0.0, x0);
  in.set_stop_time(4.0);
  const auto x_mid = in.advance_to(1.234);
  const auto bytes = in.save();
  const auto straight = in.advance_to(4.0);
  const auto steps = in.stats().steps;

  TaylorIntegrator<G> other(g, o);
  other.reset(0.0, G::State::Zero());
  other.restore(bytes);
  CHECK(other.dense(1.234) == x_mid);  // the last step's Taylor polynomial came along
  CHECK(other.advance_to(4.0) == straight);
  CHECK(other.stats().steps == steps);
  CHECK(other.time() == in.time());

  auto bad = bytes;
  bad[0] = 'x';
  CHECK_THROWS_WITH(other.restore(bad), Contains("saved state"));
  bad = bytes;
  bad.pop_back();
  CHECK_THROWS_WITH(other.restore(bad), Contains("truncated"));
  CHECK(other.time() == in.time());  // a refused restore changes nothing
  using M = gyro::test::Oscillator<double>;
  TaylorIntegrator<M> osc(M{}, o);
  CHECK_THROWS_WITH(osc.restore(bytes), Contains("saved state"));

  // the events of the last step come along too
  osc.reset(0.0, M::State(0, 1));
  osc.set_stop_time(10.0);
  while (osc.events().empty()) osc.step();
  TaylorIntegrator<M> osc2(M{}, o);
  osc2.reset(0.0, M::State(1, 1));
  osc2.restore(osc.save());
  REQUIRE(osc2.events().size() == osc.events().size());
  CHECK(osc2.events()[0].t == osc.events()[0].t);
  CHECK(osc2.events()[0].x == osc.events()[0].x);
  CHECK(osc2.advance_to(10.0) == osc.advance_to(10.0));
}

namespace {
/// A run_schedule loop of `Integrator` over the Cardan gyro with uniform outputs, checkpointed at every 7th step
/// boundary and stopped at the 40th, then a second loop resumed from the last checkpoint: the outputs of the two,
/// one after the other, must be an uninterrupted run's.
template <class Integrator, class Options>
void check_resumed_schedule(const Options& o) {
  gyro::CardanParameters p;
  p.Omega = 100, p.a = 0.05;
  using G = gyro::CardanGyro<double>;
  const G g(p);
  const auto x0 = gyro::CardanInitial::released(0.3, 0.2).state(g);
  const double t_end = 6;
  const auto run = [&](const gyro::ScheduleCheckpoints* cp, std::vector<std::pair<double, G::State>>& out) {
    Integrator in(g, o);
    in.reset(0.0, x0);
    in.set_stop_time(t_end);
    auto obs = [&](double t, const G::State& x) { out.emplace_back(t, x); };
    const gyro::detail::Stopwatch clock;
    return gyro::detail::run_schedule(in, 0.0, x0, t_end, obs, o.output, false, clock, {}, cp);
  };
  std::vector<std::pair<double, G::State>> straight, resumed;
  const auto ref = run(nullptr, straight);
  std::vector<unsigned char> saved;
  long boundary = 0, saves = 0;
  gyro::ScheduleCheckpoints cp;
  cp.due = [&](double) {
    ++boundary;
    if (boundary == 40) return gyro::CheckpointAction::save_and_stop;
    return boundary % 7 == 0 ? gyro::CheckpointAction::save : gyro::CheckpointAction::none;
  };
  cp.save = [&](std::vector<unsigned char> b) { saved = std::move(b), ++saves; };
  const auto first = run(&cp, resumed);
  REQUIRE(first.termination == gyro::Termination::observer_stop);
  CHECK(saves == 6);
  CHECK(first.stats.steps == 40);
  gyro::ScheduleCheckpoints again;
  again.resume = saved;
  const auto second = run(&again, resumed);
  CHECK(second.termination == gyro::Termination::reached_end);
  CHECK(second.stats.steps == ref.stats.steps);  // the restored statistics count the whole run
  CHECK(second.x == ref.x);
  REQUIRE(resumed.size() == straight.size());
  for (std::size_t k = 0; k < straight.size(); ++k) {
    CHECK(resumed[k].first == straight[k].first);
    CHECK(resumed[k].second == straight[k].second);
  }
  again.resume[0] = 'x';
  std::vector<std::pair<double, G::State>> none;
  CHECK_THROWS_WITH(run(&again, none), Contains("saved state"));
}
}  // namespace

TEST_CASE("a run_schedule loop resumed from a checkpoint continues bit for bit (Taylor, DOP853)",
          "[ode][taylor][save]") {
  // the outputs of a run stopped at a checkpoint and resumed from it are those of the uninterrupted run, exactly:
  // the checkpoint is a boundary between steps and the integrators' state is restored bit for bit
  TaylorOptions t;
  t.tolerances.rtol = t.tolerances.atol = 1e-12;
  t.output = gyro::OutputSchedule::uniform(0.01);
  check_resumed_schedule<TaylorIntegrator<gyro::CardanGyro<double>>>(t);
  gyro::Dop853Options d;
  d.tolerances.rtol = d.tolerances.atol = 1e-12;
  d.output = gyro::OutputSchedule::uniform(0.01);
  check_resumed_schedule<gyro::Dop853Integrator<gyro::CardanGyro<double>>>(d);
}

TEST_CASE("the Taylor driver rejects bad options with the value as given", "[ode][taylor][errors]") {
  using M = gyro::test::Oscillator<double>;
  TaylorOptions o;
  o.order = 40;
  REQUIRE_THROWS_WITH(TaylorIntegrator<M>(M{}, o), Contains("order: expected 0 (from the tolerance) or 2..31") &&
                                                       Contains("got 40"));
  o.order = 0;
  o.fixed_step = 0.1;
  REQUIRE_THROWS_WITH(TaylorIntegrator<M>(M{}, o), Contains("order: expected an order 2..31 with fixed_step"));
  o.fixed_step = 0;
  o.tolerances.rtol = -1;
  REQUIRE_THROWS_WITH(TaylorIntegrator<M>(M{}, o), Contains("rtol") && Contains("-1"));
}

TEST_CASE("the ensemble driver's lanes are independent of each other and equal the scalar driver's",
          "[ode][taylor][ensemble]") {
  // six Cardan gyros with their own Omega and start (two groups of four lanes, the last one padded). A trajectory's
  // result is bit for bit the same whatever its neighbours (its own order and step in every lane); against the
  // scalar driver (whose unrolled kernel sums the convolutions in another order) it differs by rounding: about
  // ε|x| per step, accumulated over the steps (bound: 100 ε · steps · |x|).
  using M = gyro::CardanGyro<double>;
  std::vector<M> models;
  std::vector<M::State> x0;
  for (int j = 0; j < 6; ++j) {
    gyro::CardanParameters p;
    p.Omega = 100 + 40 * j, p.a = 0.01 * j;
    models.emplace_back(p);
    x0.push_back(gyro::CardanInitial::released(0.3 + 0.05 * j, 0.2 - 0.03 * j).state(models.back()));
  }
  TaylorOptions o;
  o.tolerances.rtol = o.tolerances.atol = 1e-12;
  const double t_end = 3.0;  // 50 to 120 nutation cycles
  const auto all = gyro::integrate_taylor_ensemble<4>(std::span<const M>(models), std::span<const M::State>(x0), 0.0,
                                                      t_end, o);
  REQUIRE(all.size() == 6);
  // trajectory 5 alone, and among other neighbours (lanes 4 and 5 of the first run; here lanes 0 and 3)
  const std::vector<M> others = {models[5], models[0], models[1], models[5]};
  const std::vector<M::State> others_x0 = {x0[5], x0[2], x0[3], x0[5]};
  const auto mixed = gyro::integrate_taylor_ensemble<4>(std::span<const M>(others), std::span<const M::State>(others_x0),
                                                        0.0, t_end, o);
  CHECK(mixed[0].x == all[5].x);
  CHECK(mixed[3].x == all[5].x);
  CHECK(mixed[0].stats.steps == all[5].stats.steps);
  for (int j = 0; j < 6; ++j) {
    const auto r = gyro::integrate_taylor(models[std::size_t(j)], 0.0, x0[std::size_t(j)], t_end, gyro::NoObserver{}, o);
    CHECK(all[std::size_t(j)].t == t_end);
    const double bound = 100 * 2.2e-16 * double(r.stats.steps) * r.x.cwiseAbs().maxCoeff();
    CHECK((all[std::size_t(j)].x - r.x).cwiseAbs().maxCoeff() < bound);
  }
}

TEST_CASE("integrate_taylor_polled polls before every step, is integrate_taylor bit for bit, and stops on a throw",
          "[ode][taylor][poll]") {
  using M = gyro::test::Oscillator<double>;
  const M::State x0(0, 1);
  const auto plain = gyro::integrate_taylor(M{}, 0.0, x0, 10.0, gyro::NoObserver{}, fixed(12, 0.1));
  long polls = 0;
  const auto polled = gyro::integrate_taylor_polled(M{}, 0.0, x0, 10.0, gyro::NoObserver{}, fixed(12, 0.1),
                                                    [&] { ++polls; });
  CHECK(polled.x == plain.x);
  CHECK(polled.stats.steps == plain.stats.steps);
  CHECK(polls >= plain.stats.steps);  // before each step (and before the call that finds the stop time)
  struct Stop {};
  long n = 0;
  CHECK_THROWS_AS(gyro::integrate_taylor_polled(M{}, 0.0, x0, 10.0, gyro::NoObserver{}, fixed(12, 0.1),
                                                [&] {
                                                  if (++n == 5) throw Stop{};
                                                }),
                  Stop);
  CHECK(n == 5);
}
