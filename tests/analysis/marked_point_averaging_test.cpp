#include "gyro/analysis/marked_point_averaging.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "gyro/generated/taylor_kernels.hpp"
#include "gyro/ode/taylor.hpp"

using Catch::Matchers::WithinAbs;
using gyro::AveragingOptions;
using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;

namespace {

struct Direct {
  std::vector<gyro::MarkedPoint<double>> first_kind;
  double wall = 0;
};

/// The reference: a direct run of the same model at tight tolerance, all first-kind points recorded (DOP853, or
/// the driver of the options type given).
template <class Options = gyro::Dop853Options>
Direct direct_run(const CardanGyro<double>& g, const CardanInitial& ic, double t_end) {
  Direct d;
  Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-13;
  const auto r = gyro::integrate(gyro::marked_point_events(g), 0.0, ic.state(g), t_end,
                                        gyro::observe([](double, const auto&) {},
                                                      [&](const gyro::Event<double, 4>& e) {
                                                        const auto m = gyro::to_marked_point(g, e);
                                                        if (m.kind == gyro::MarkKind::first) d.first_kind.push_back(m);
                                                      }),
                                        o);
  d.wall = r.stats.wall_seconds;
  return d;
}

CardanGyro<double> gyro_at(double mu, double a) {
  CardanParameters p;
  p.a = a, p.omega = 1, p.Omega = 1 / mu;
  return CardanGyro<double>(p);
}

double distance(const gyro::MarkedPoint<double>& p, const gyro::MarkedPoint<double>& q) {
  return std::hypot(p.alpha - q.alpha, p.beta - q.beta);
}

}  // namespace

TEST_CASE("the adaptive averaged driver ends on the direct run's final first-kind point", "[analysis][averaging]") {
  // released gyro, balanced and unbalanced, μ = 1e-3 and 1e-4, one base revolution
  for (double mu : {1e-3, 1e-4})
    for (double a : {0.0, 0.3}) {
      const auto g = gyro_at(mu, a);
      const auto ic = CardanInitial::released(0.3, 0.2);
      const double t_end = 2 * M_PI;
      const auto ref = direct_run(g, ic, t_end);
      AveragingOptions opt;
      opt.macro_tol = 1e-6;
      const auto avg = gyro::marked_point_average(g, ic, t_end, opt);
      INFO("mu " << mu << " a " << a << ": " << avg.macro_steps << " macro steps, " << avg.micro_cycles
                 << " cycles integrated of " << ref.first_kind.size());
      CHECK(avg.fallback.empty());
      // the same cycle (times agree to far less than a nutation period: the macro flow carries t with
      // tolerance macro_tol per step, over a few tens of steps) and the same place
      const double carried_tol = 50 * opt.macro_tol * t_end, cycle_tol = 0.01 * 2 * M_PI / g.nutation_frequency(0.2);
      CHECK_THAT(avg.final_point.t, WithinAbs(ref.first_kind.back().t, carried_tol));
      CHECK_THAT(avg.final_point.t, WithinAbs(ref.first_kind.back().t, cycle_tol));
      CHECK(distance(avg.final_point, ref.first_kind.back()) < 1e-4);
      if (mu < 1e-3) CHECK(avg.micro_cycles < static_cast<long>(ref.first_kind.size()) / 3);
    }
}

TEST_CASE("the marked points and the micro-integrations on the Taylor driver are DOP853's",
          "[analysis][averaging][taylor]") {
  // the marked-point model (CardanMarks) has a generated Taylor kernel: the event dF/dt is part of its DAG, and
  // its roots are found on the step's Taylor polynomial
  const auto g = gyro_at(1e-4, 0.3);
  const auto ic = CardanInitial::released(0.3, 0.2);
  const double t_end = 2 * M_PI;
  const auto dop = direct_run(g, ic, t_end);
  const auto tay = direct_run<gyro::TaylorOptions>(g, ic, t_end);
  REQUIRE(tay.first_kind.size() == dop.first_kind.size());
  // both at 1e-13 over ~1.1e4 cycles: each point within the drivers' accumulated error (≲ 1e-13 per step, ~10^5
  // steps: 1e-8 rad) of the exact one, so within 2e-8 of each other
  double worst = 0;
  for (std::size_t k = 0; k < dop.first_kind.size(); ++k)
    worst = std::max(worst, distance(tay.first_kind[k], dop.first_kind[k]));
  INFO(dop.first_kind.size() << " first-kind points, worst distance " << worst);
  CHECK(worst < 2e-8);
  // the averaged driver with Taylor micro-integrations ends on the direct run's point as the DOP853 one does
  // (the tolerances of the first test case)
  gyro::BasicAveragingOptions<gyro::TaylorOptions> topt;
  topt.macro_tol = 1e-6;
  AveragingOptions dopt;
  dopt.macro_tol = 1e-6;
  const auto at = gyro::marked_point_average(g, ic, t_end, topt), ad = gyro::marked_point_average(g, ic, t_end, dopt);
  CHECK(at.fallback.empty());
  const double carried_tol = 50 * topt.macro_tol * t_end;
  CHECK_THAT(at.final_point.t, WithinAbs(dop.first_kind.back().t, carried_tol));
  CHECK(distance(at.final_point, dop.first_kind.back()) < 1e-4);
  // and the macro work is the DOP853 one's: the macro controller sees the same flow to the micro-integrations'
  // ~1e-13 (above), far below macro_tol, so its decisions differ only where an error estimate sits at a threshold,
  // and each such flip changes the step sizes after it: a few steps in tens
  CHECK(std::abs(at.macro_steps - ad.macro_steps) <= ad.macro_steps / 10 + 1);
}

TEST_CASE("the adaptive driver's error falls with its tolerance", "[analysis][averaging]") {
  const auto g = gyro_at(1e-4, 0.0);
  const auto ic = CardanInitial::released(0.3, 0.2);
  const auto ref = direct_run(g, ic, 2 * M_PI);
  std::vector<double> err;
  for (double tol : {1e-3, 1e-5, 1e-7}) {
    AveragingOptions opt;
    opt.macro_tol = tol;
    err.push_back(distance(gyro::marked_point_average(g, ic, 2 * M_PI, opt).final_point, ref.first_kind.back()));
  }
  INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
  CHECK(err[0] < 1e-3 * 10);  // within an order of the requested tolerance
  CHECK(err[2] < err[0]);
}

TEST_CASE("the paper's method ends within 1e-3 rad of the direct run, its error growing with t1",
          "[analysis][averaging][paper]") {
  // In the kinematic coordinates (Φ, ψ) the marked trajectory is nearly straight, so the paper's
  // least-squares drift and Euler extrapolation stay in G_ω⁺; their error is first order in t1.
  for (double a : {0.0, 0.3}) {
    const auto g = gyro_at(1e-4, a);
    const auto ic = CardanInitial::released(0.3, 0.2);
    const auto ref = direct_run(g, ic, 2 * M_PI);
    std::vector<double> err;
    for (double t1 : {20.0, 150.0, 600.0}) {
      AveragingOptions opt;
      opt.macro = AveragingOptions::Macro::paper;
      opt.t1_periods = t1;
      opt.micro_cycles = 8;
      const auto avg = gyro::marked_point_average(g, ic, 2 * M_PI, opt);
      INFO("a " << a << " t1 " << t1 << ": " << avg.macro_steps << " macro steps, fallback '" << avg.fallback << "'");
      CHECK(avg.fallback.empty());
      err.push_back(distance(avg.final_point, ref.first_kind.back()));
      CHECK(err.back() < 1e-3);
    }
    INFO("errors " << err[0] << " " << err[1] << " " << err[2]);
    CHECK(err[2] > err[0]);
  }
}

TEST_CASE("the paper's method in (alpha, beta) halves t1 until its step stays in G_omega+, else falls back",
          "[analysis][averaging][paper]") {
  // Measured: in (α, β) the region K > 0 around the first-kind marked trajectory is ~1e-5 rad wide at
  // μ = 1e-4, and the least-squares line through M + 1 points already misses it by ~c M² (c: the
  // curvature term), so the literal method cannot take a step here; it must say so and give the direct answer.
  for (double a : {0.0, 0.3}) {
    const auto g = gyro_at(1e-4, a);
    const auto ic = CardanInitial::released(0.3, 0.2);
    const auto ref = direct_run(g, ic, 2 * M_PI);
    AveragingOptions opt;
    opt.macro = AveragingOptions::Macro::paper;
    opt.chart = AveragingOptions::Chart::angles;
    const auto avg = gyro::marked_point_average(g, ic, 2 * M_PI, opt);
    INFO("a " << a << ": " << avg.macro_steps << " macro steps, " << avg.rejected_macro_steps << " halvings, fallback '"
              << avg.fallback << "'");
    CHECK(avg.fallback.find("outside G_omega+ (K <= 0)") != std::string::npos);
    CHECK(distance(avg.final_point, ref.first_kind.back()) < 1e-9);
    opt.fallback_to_direct = false;
    CHECK_THROWS_WITH(gyro::marked_point_average(g, ic, 2 * M_PI, opt),
                      Catch::Matchers::Contains("the extrapolated point stays outside G_omega+ (K <= 0)"));
  }
}

TEST_CASE("the marked trajectory returns at t_N = 2pi/(omega Phi0) within the strip's resolution",
          "[analysis][averaging]") {
  for (double a : {0.0, 0.3}) {
    const auto g = gyro_at(1e-4, a);
    const auto ic = CardanInitial::released(0.3, 0.2);
    const double T = g.return_time(), t_end = 1.25 * T;
    AveragingOptions opt;
    opt.macro_tol = 1e-6;
    const auto avg = gyro::marked_point_average(g, ic, t_end, opt);
    const auto ref = direct_run(g, ic, t_end);
    const auto tN_direct = gyro::marked_return_time(g, ref.first_kind, false);
    REQUIRE(avg.return_time);
    REQUIRE(tN_direct);
    // resolution: the strip between the marked trajectories, crossed at the drift speed ~ ω|χ*|
    const double speed =
        std::hypot(ref.first_kind[1].alpha - ref.first_kind[0].alpha, ref.first_kind[1].beta - ref.first_kind[0].beta) /
        (ref.first_kind[1].t - ref.first_kind[0].t);
    const double resolution = avg.strip_width / speed;
    INFO("a " << a << ": t_N averaged " << *avg.return_time << ", direct " << *tN_direct << ", T " << T
              << ", resolution " << resolution);
    CHECK_THAT(*avg.return_time, WithinAbs(*tN_direct, resolution));
    CHECK_THAT(*avg.return_time, WithinAbs(T, resolution));
  }
}

TEST_CASE("after the compensating push the averaged driver is right, falling back to direct where it must",
          "[analysis][averaging][errors]") {
  // Balanced (a = 0): the nutation is O(μ²) and there are no regular marked points: the premise of the
  // method fails, the driver integrates directly and says so. Unbalanced (a = 0.3): the marked points
  // do come once per cycle and the averaged answer must be as accurate as for the released gyro.
  for (double a : {0.0, 0.3}) {
    const auto g = gyro_at(1e-3, a);
    const auto ic = CardanInitial::compensating(g, 0.3, 0.2);
    const auto ref = direct_run(g, ic, 2 * M_PI);
    const auto avg = gyro::marked_point_average(g, ic, 2 * M_PI);
    INFO("a " << a << ": fallback '" << avg.fallback << "'");
    if (a == 0) CHECK_FALSE(avg.fallback.empty());
    if (ref.first_kind.empty()) continue;
    CHECK(distance(avg.final_point, ref.first_kind.back()) < (avg.fallback.empty() ? 1e-4 : 1e-9));
  }
  AveragingOptions strict;
  strict.fallback_to_direct = false;
  strict.macro = AveragingOptions::Macro::paper;
  strict.chart = AveragingOptions::Chart::angles;
  CHECK_THROWS_AS(gyro::marked_point_average(gyro_at(1e-3, 0.3), CardanInitial::released(0.3, 0.2), 2 * M_PI, strict),
                  gyro::SolverError);
}

TEST_CASE("the averaged driver rejects bad options and an end before the first marked point",
          "[analysis][averaging][errors]") {
  const auto g = gyro_at(1e-3, 0.0);
  const auto ic = CardanInitial::released(0.3, 0.2);
  AveragingOptions opt;
  opt.micro_cycles = 1;
  CHECK_THROWS_WITH(gyro::marked_point_average(g, ic, 1.0, opt), "micro-cycles: expected an integer in 2..100, got 1");
  opt = {};
  opt.macro_tol = -1;
  CHECK_THROWS_WITH(gyro::marked_point_average(g, ic, 1.0, opt), "macro-tol: expected a finite value > 0, got -1");
  CHECK_THROWS_WITH(gyro::marked_point_average(g, ic, 1e-4),
                    Catch::Matchers::StartsWith("t-end: expected an end time after the first marked point"));
}

TEST_CASE("the macro flow's right-hand side is a function of the state; the branch of alpha changes only round-off",
          "[analysis][averaging]") {
  using Options = AveragingOptions;
  const auto g = gyro_at(1e-4, 0.3);
  const auto ic = CardanInitial::released(0.3, 0.2);
  const Options opt;
  const gyro::detail::MarkedPointStepper<Options> st(g, ic, opt);
  const gyro::detail::MarkedPointChart chart(g, gyro::AveragingChart::kinematic);
  // the first first-kind marked point (the macro flow's start)
  const auto p0 = gyro::marked_point_average(g, ic, 0.2, opt).macro_points.front();
  const Eigen::Vector2d c = chart.to_chart(p0.alpha, p0.beta);
  const Eigen::Vector3d y(c[0], c[1], 0);

  gyro::detail::MicroTally tally;
  const Eigen::Vector3d d0 = gyro::detail::macro_derivative(st, chart, opt, y, p0.alpha, tally);
  REQUIRE(d0.allFinite());
  CHECK(tally.cycles == opt.micro_cycles);  // one micro-integration over M cycles
  CHECK(tally.strip_width > 0);
  // α one turn further: the same derivative up to the round-off of the micro-integration at a larger |α|
  const Eigen::Vector3d d1 = gyro::detail::macro_derivative(st, chart, opt, y, p0.alpha + 2 * M_PI, tally);
  CHECK(tally.cycles == 2 * opt.micro_cycles);
  for (int i = 0; i < 3; ++i) CHECK_THAT(d1[i], WithinAbs(d0[i], 1e-6 * std::abs(d0[i])));
  CHECK(d1 != d0);  // (not bit for bit: which is why the driver keeps the branch continuous along a step)

  // the flow: its rhs is macro_derivative, bit for bit, with no state but its own tally of the micro cycles
  gyro::detail::MarkedPointFlow<Options> flow(st, chart, opt, 1e9, Eigen::Vector4d::Zero(), p0.alpha);
  Eigen::Vector3d a, b;
  flow.rhs(0, y, a);
  flow.rhs(0, y, b);
  CHECK(a == d0);
  CHECK(b == d0);
  CHECK(flow.tally().cycles == 2 * opt.micro_cycles);
  flow.set_alpha_reference(p0.alpha + 2 * M_PI);
  flow.rhs(0, y, b);
  CHECK(b == d1);
  // a result gets the tally once, when the scope that ran the flow ends
  gyro::AveragingResult res;
  { const gyro::detail::AddTallyOnExit<gyro::detail::MarkedPointFlow<Options>> add(flow, res); }
  CHECK(res.micro_cycles == 3 * opt.micro_cycles);
  CHECK(res.strip_width == flow.tally().strip_width);
}

TEST_CASE("the macro points are reported as they are found, and those before an early end are kept",
          "[analysis][averaging]") {
  // on_macro_point streams the marked trajectory (the CLI writes a row per point as the run goes): it sees
  // exactly AveragingResult::macro_points, in order; an exception thrown from inside the run (an interrupt
  // polled by the micro-integrations, here the callback itself after 5 points) leaves the caller the points
  // so far, which are the complete run's first 5, bit for bit (the same computation up to there).
  for (const auto macro : {AveragingOptions::Macro::adaptive, AveragingOptions::Macro::paper}) {
    const auto g = gyro_at(1e-4, 0.3);
    const auto ic = CardanInitial::released(0.3, 0.2);
    AveragingOptions opt;
    opt.macro = macro;
    std::vector<gyro::MacroPoint> seen;
    opt.on_macro_point = [&](const gyro::MacroPoint& m) { seen.push_back(m); };
    const auto avg = gyro::marked_point_average(g, ic, 2 * M_PI, opt);
    REQUIRE(avg.fallback.empty());
    REQUIRE(seen.size() == avg.macro_points.size());
    REQUIRE(seen.size() > 5);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      CHECK(seen[i].t == avg.macro_points[i].t);
      CHECK(seen[i].alpha == avg.macro_points[i].alpha);
      CHECK(seen[i].beta_dot == avg.macro_points[i].beta_dot);
    }
    struct Stop {};
    std::vector<gyro::MacroPoint> early;
    opt.on_macro_point = [&](const gyro::MacroPoint& m) {
      early.push_back(m);
      if (early.size() == 5) throw Stop{};
    };
    CHECK_THROWS_AS(gyro::marked_point_average(g, ic, 2 * M_PI, opt), Stop);
    REQUIRE(early.size() == 5);
    for (std::size_t i = 0; i < 5; ++i) {
      CHECK(early[i].t == avg.macro_points[i].t);
      CHECK(early[i].beta == avg.macro_points[i].beta);
    }
  }
}

TEST_CASE("a run resumed from a macro-step checkpoint continues bit for bit, its totals those of the whole run",
          "[analysis][averaging]") {
  // the adaptive driver stopped after its 4th checkpoint (an exception from the callback, as an interrupt) and
  // resumed from it reports the uninterrupted run's remaining macro points and the same result, exactly: the
  // start is recomputed to the same numbers and the macro integrator is restored bit for bit
  const auto g = gyro_at(1e-4, 0.3);
  const auto ic = CardanInitial::released(0.3, 0.2);
  AveragingOptions opt;
  std::vector<gyro::MacroPoint> all;
  opt.on_macro_point = [&](const gyro::MacroPoint& m) { all.push_back(m); };
  long saves = 0;
  opt.on_checkpoint = [&](std::vector<unsigned char>) { ++saves; };
  const auto ref = gyro::marked_point_average(g, ic, 2 * M_PI, opt);
  REQUIRE(ref.fallback.empty());
  REQUIRE(saves > 6);

  struct Stop {};
  std::vector<gyro::MacroPoint> seen;
  std::vector<unsigned char> state;
  std::size_t rows_at_state = 0;
  opt.on_macro_point = [&](const gyro::MacroPoint& m) { seen.push_back(m); };
  saves = 0;
  opt.on_checkpoint = [&](std::vector<unsigned char> s) {
    state = std::move(s), rows_at_state = seen.size();
    if (++saves == 4) throw Stop{};
  };
  CHECK_THROWS_AS(gyro::marked_point_average(g, ic, 2 * M_PI, opt), Stop);
  seen.resize(rows_at_state);
  opt.on_checkpoint = nullptr;
  opt.resume_from = state;
  const auto res = gyro::marked_point_average(g, ic, 2 * M_PI, opt);
  REQUIRE(seen.size() == all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    CHECK(seen[i].t == all[i].t);
    CHECK(seen[i].alpha == all[i].alpha);
    CHECK(seen[i].beta_dot == all[i].beta_dot);
  }
  CHECK(res.final_point.t == ref.final_point.t);
  CHECK(res.final_point.alpha == ref.final_point.alpha);
  CHECK(res.macro_steps == ref.macro_steps);
  CHECK(res.micro_cycles == ref.micro_cycles);
  CHECK(res.strip_width == ref.strip_width);
  CHECK(res.first_kind.size() == ref.first_kind.size());

  auto bad = state;
  bad[0] = 'x';
  opt.resume_from = bad;
  CHECK_THROWS_AS(gyro::marked_point_average(g, ic, 2 * M_PI, opt), gyro::InvalidParameter);
  opt.resume_from = {};
  opt.macro = AveragingOptions::Macro::paper;
  opt.on_checkpoint = [](std::vector<unsigned char>) {};
  CHECK_THROWS_AS(gyro::marked_point_average(g, ic, 2 * M_PI, opt), gyro::InvalidParameter);
}
