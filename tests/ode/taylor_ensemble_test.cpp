#include "gyro/ode/taylor_ensemble.hpp"

// The ensemble drivers on SIMD lanes (include/gyro/ode/taylor_ensemble.hpp, the compiled lane kernels of
// gyro::taylor_lanes): lanes independent of their neighbours and of the lane they run in, equal to the scalar
// driver within rounding, at both widths, with more trajectories than lanes, and through the header's loop kernel
// for a model without compiled lanes.

#include <catch2/catch.hpp>
#include <cmath>
#include <span>
#include <vector>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/generated/taylor_kernels.hpp"
#include "gyro/ode/dop853_ensemble.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "ode/taylor_models.hpp"
#include "taylor_test_kernels.hpp"

using Catch::Matchers::Contains;
using gyro::TaylorOptions;

namespace {

using Cardan = gyro::CardanGyro<double>;

/// n Cardan gyros with their own Omega, a and start: the faster spins take more steps, so lanes end apart.
struct CardanSet {
  std::vector<Cardan> models;
  std::vector<Cardan::State> x0;
  explicit CardanSet(int n) {
    for (int j = 0; j < n; ++j) {
      gyro::CardanParameters p;
      p.Omega = 100 + 40 * j, p.a = 0.01 * j;
      models.emplace_back(p);
      x0.push_back(gyro::CardanInitial::released(0.3 + 0.02 * j, 0.2 - 0.01 * j).state(models.back()));
    }
  }
  CardanSet pick(const std::vector<int>& which) const {
    CardanSet s(0);
    for (int j : which) s.models.push_back(models[std::size_t(j)]), s.x0.push_back(x0[std::size_t(j)]);
    return s;
  }
};

template <int L>
auto run(const CardanSet& s, double t_end, const TaylorOptions& o) {
  return gyro::integrate_taylor_ensemble<L>(std::span<const Cardan>(s.models), std::span<const Cardan::State>(s.x0),
                                            0.0, t_end, o);
}

TaylorOptions tolerance(double tol) {
  TaylorOptions o;
  o.tolerances.rtol = o.tolerances.atol = tol;
  return o;
}

/// The ensemble against the scalar driver: the ensemble's kernels sum the convolutions in another order, with
/// FMAs, and take sin, cos, log and exp from libmvec (within 4 ulp); each step then differs by a few ε|x|,
/// accumulated over the steps. Bound: 100 ε · steps · ‖x‖ (a systematic error would grow with the tolerance).
template <class M, class Results>
void check_against_scalar(const std::vector<M>& models, const std::vector<typename M::State>& x0, const Results& all,
                          double t_end, const TaylorOptions& o) {
  REQUIRE(all.size() == models.size());
  for (std::size_t j = 0; j < models.size(); ++j) {
    const auto r = gyro::integrate_taylor(models[j], 0.0, x0[j], t_end, gyro::NoObserver{}, o);
    CHECK(all[j].t == t_end);
    CHECK(all[j].stats.steps == r.stats.steps);
    const double bound = 100 * 2.2e-16 * double(r.stats.steps) * r.x.cwiseAbs().maxCoeff();
    CHECK((all[j].x - r.x).cwiseAbs().maxCoeff() < bound);
  }
}

TEST_CASE("the ensemble's lanes are independent of their neighbours, at 4 and 8 lanes", "[ode][taylor][ensemble]") {
  // 11 trajectories: more than the lanes, so lanes take the next trajectory when theirs ends and a trajectory
  // runs in another lane among other neighbours in the second run; its result must not change, bit for bit
  const CardanSet all(11);
  const CardanSet mixed = all.pick({10, 3, 10, 0, 7, 10, 2});
  const auto o = tolerance(1e-12);
  const double t_end = 1.0;  // 20 to 70 nutation cycles
  const auto a4 = run<4>(all, t_end, o), m4 = run<4>(mixed, t_end, o);
  const auto a8 = run<8>(all, t_end, o), m8 = run<8>(mixed, t_end, o);
  for (const auto* r : {&m4, &m8}) {
    const auto& a = r == &m4 ? a4 : a8;
    for (std::size_t k : {0u, 2u, 5u}) {
      CHECK((*r)[k].x == a[10].x);
      CHECK((*r)[k].stats.steps == a[10].stats.steps);
    }
    CHECK((*r)[1].x == a[3].x);
    CHECK((*r)[3].x == a[0].x);
    CHECK((*r)[4].x == a[7].x);
  }
}

TEST_CASE("the ensemble equals the scalar Taylor driver within rounding, at 4 and 8 lanes", "[ode][taylor][ensemble]") {
  const CardanSet s(9);
  for (double tol : {1e-9, 1e-13}) {
    const auto o = tolerance(tol);
    check_against_scalar(s.models, s.x0, run<4>(s, 1.0, o), 1.0, o);
    check_against_scalar(s.models, s.x0, run<8>(s, 1.0, o), 1.0, o);
    check_against_scalar(s.models, s.x0, gyro::integrate_taylor_ensemble(std::span<const Cardan>(s.models),
                                                                          std::span<const Cardan::State>(s.x0), 0.0,
                                                                          1.0, o),
                         1.0, o);
  }
}

TEST_CASE("a model without compiled lanes runs the ensemble through the loop kernel", "[ode][taylor][ensemble]") {
  // the pendulum of the Taylor tests (no gyro::taylor_lanes kernel): 5 amplitudes and frequencies on 4 lanes
  using P = gyro::test::Pendulum<double>;
  static_assert(!gyro::HasTaylorLaneKernel<P>);
  std::vector<P> models;
  std::vector<P::State> x0;
  for (int j = 0; j < 5; ++j) models.push_back({1.0 + 0.5 * j, 0.0}), x0.push_back(P::State(0.2 + 0.3 * j, 0.0));
  const auto o = tolerance(1e-12);
  const auto all = gyro::integrate_taylor_ensemble<4>(std::span<const P>(models), std::span<const P::State>(x0), 0.0,
                                                      20.0, o);
  check_against_scalar(models, x0, all, 20.0, o);
  // and the energy ½θ'² − ω² cos θ is kept to the tolerance's order over the ~20 periods
  for (std::size_t j = 0; j < models.size(); ++j) {
    const auto energy = [&](const P::State& x) { return 0.5 * x[1] * x[1] - models[j].omega2 * std::cos(x[0]); };
    CHECK(std::abs(energy(all[j].x) - energy(x0[j])) < 1e-10 * models[j].omega2);
  }
}

TEST_CASE("the ensemble ends every trajectory at t0 when t_end = t0, and rejects bad arguments",
          "[ode][taylor][ensemble][errors]") {
  const CardanSet s(3);
  const auto r = run<8>(s, 0.0, tolerance(1e-10));
  REQUIRE(r.size() == 3);
  for (std::size_t j = 0; j < 3; ++j) CHECK(r[j].x == s.x0[j]);
  CHECK(run<4>(CardanSet(0), 1.0, tolerance(1e-10)).empty());
  CardanSet bad = s;
  bad.x0.pop_back();
  REQUIRE_THROWS_WITH(run<4>(bad, 1.0, tolerance(1e-10)),
                      Contains("x0: expected one initial state per model (3)") && Contains("got 2 states"));
  bad = s;
  bad.x0[1][2] = std::nan("");
  REQUIRE_THROWS_WITH(run<4>(bad, 1.0, tolerance(1e-10)), Contains("x0[2]") && Contains("nan"));
  TaylorOptions o = tolerance(1e-10);
  o.order = 12;
  REQUIRE_THROWS_WITH(run<8>(s, 1.0, o), Contains("order: expected 0 with the ensemble driver") && Contains("got 12"));
  o = tolerance(1e-10);
  o.max_steps = 10;
  REQUIRE_THROWS_WITH(run<8>(s, 1.0, o), Contains("too many steps (max_steps = 10)") && Contains("trajectory 0"));
}

}  // namespace

namespace {

TEST_CASE("the DOP853 ensemble's lanes are independent and equal integrate_dop853 within rounding",
          "[ode][dop853][ensemble]") {
  // each lane its own step control (rejections included): the same steps as integrate_dop853 on the lane's own
  // problem, and the result within rounding (the right-hand side on lanes is the generated kernel's order 0,
  // whose sums and libmvec sin/cos differ from the model's rhs by a few ulp; bound 100 ε · steps · ‖x‖)
  const CardanSet all(11);
  const CardanSet mixed = all.pick({10, 3, 10, 0});
  gyro::Dop853Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-10;
  const double t_end = 0.5;
  for (int width : {4, 8}) {
    const auto ens = [&](const CardanSet& s) {
      return width == 4 ? gyro::integrate_dop853_ensemble<4>(std::span<const Cardan>(s.models),
                                                            std::span<const Cardan::State>(s.x0), 0.0, t_end, o)
                        : gyro::integrate_dop853_ensemble<8>(std::span<const Cardan>(s.models),
                                                            std::span<const Cardan::State>(s.x0), 0.0, t_end, o);
    };
    const auto a = ens(all), m = ens(mixed);
    REQUIRE(a.size() == 11);
    CHECK(m[0].x == a[10].x);
    CHECK(m[2].x == a[10].x);
    CHECK(m[1].x == a[3].x);
    CHECK(m[3].x == a[0].x);
    long failures = 0;
    for (std::size_t j = 0; j < 11; ++j) {
      const auto r = gyro::integrate_dop853(all.models[j], 0.0, all.x0[j], t_end, gyro::NoObserver{}, o);
      CHECK(a[j].t == t_end);
      CHECK(a[j].stats.steps == r.stats.steps);
      CHECK(a[j].stats.rhs_evals == r.stats.rhs_evals);
      CHECK(a[j].stats.error_test_failures == r.stats.error_test_failures);
      failures += r.stats.error_test_failures;
      const double bound = 100 * 2.2e-16 * double(r.stats.steps) * r.x.cwiseAbs().maxCoeff();
      CHECK((a[j].x - r.x).cwiseAbs().maxCoeff() < bound);
    }
    CHECK(failures > 0);  // rejected steps were exercised
  }
  o.fixed_step = 1e-3;
  REQUIRE_THROWS_WITH(gyro::integrate_dop853_ensemble(std::span<const Cardan>(all.models),
                                                      std::span<const Cardan::State>(all.x0), 0.0, t_end, o),
                      Contains("fixed_step: expected 0 with the ensemble driver"));
}

}  // namespace

TEST_CASE("the ensemble locates each trajectory's events as the scalar Taylor driver does, and stops on false",
          "[ode][taylor][ensemble][events]") {
  // the marked points (dF/dt = 0) of 6 gyros on 4 lanes (so lanes take new trajectories), against TaylorIntegrator
  const CardanSet set(6);
  std::vector<gyro::CardanMarks<double>> marks;
  for (const auto& m : set.models) marks.emplace_back(m);
  TaylorOptions o;
  o.tolerances.rtol = o.tolerances.atol = 1e-12;
  const double t_end = 2;  // ~24 nutation cycles of the slowest gyro
  std::vector<std::vector<gyro::Event<double, 4>>> got(marks.size());
  const auto r = gyro::integrate_taylor_ensemble<4>(std::span<const gyro::CardanMarks<double>>(marks),
                                                    std::span<const Cardan::State>(set.x0), 0.0, t_end, o,
                                                    [&](std::size_t j, const gyro::Event<double, 4>& e) {
                                                      got[j].push_back(e);
                                                      return true;
                                                    });
  for (std::size_t j = 0; j < marks.size(); ++j) {
    std::vector<gyro::Event<double, 4>> want;
    const auto s = gyro::integrate_taylor(marks[j], 0.0, set.x0[j], t_end,
                                          gyro::observe([](double, const Cardan::State&) {},
                                                        [&](const gyro::Event<double, 4>& e) { want.push_back(e); }),
                                          o);
    INFO("trajectory " << j << ": " << want.size() << " events");
    REQUIRE(want.size() > 20);
    REQUIRE(got[j].size() == want.size());
    CHECK(r[j].stats.events == static_cast<long>(want.size()));
    // the lanes' states are the scalar driver's within 100 ε · steps · ‖x‖ (the test above); a crossing of dF/dt
    // moves by that state error over the rate at which dF/dt crosses zero, ~A · |dF/dt|'s scale: well inside
    // 1e-9 of a nutation period (~0.08 s here) after ~10^3 steps
    double worst = 0;
    for (std::size_t k = 0; k < want.size(); ++k) {
      CHECK(got[j][k].direction == want[k].direction);
      worst = std::max(worst, std::abs(got[j][k].t - want[k].t));
    }
    INFO("worst event time difference " << worst << " s over " << s.stats.steps << " steps");
    CHECK(worst < 1e-9 * 0.08);
  }
  // false ends that trajectory at its event: its result is the event's time and state
  std::size_t stop_at = 0;
  gyro::Event<double, 4> stopped{};
  const auto r2 = gyro::integrate_taylor_ensemble<4>(std::span<const gyro::CardanMarks<double>>(marks),
                                                     std::span<const Cardan::State>(set.x0), 0.0, t_end, o,
                                                     [&](std::size_t j, const gyro::Event<double, 4>& e) {
                                                       if (j != 2) return true;
                                                       if (++stop_at == 5) stopped = e;
                                                       return stop_at < 5;
                                                     });
  CHECK(r2[2].t == stopped.t);
  CHECK(r2[2].x == stopped.x);
  CHECK(r2[2].termination == gyro::Termination::observer_stop);
  CHECK(r2[3].t == t_end);  // the others run on
}
