// gyro.cardan(...) and gyro.CardanGyro: the Cardan gyro (Smolitsky 1967, seed 000) as `gyro cardan` runs it
// (apps/commands/cardan.cpp): the same options, defaults, validation, library calls, columns and summary keys.
// The Python package integrates with DOP853 only (no SUNDIALS): --driver auto, dop853 or averaged (the
// marked-point averaging driver, its micro-integrations DOP853 too); --curve traces the curves of sections 1 and 4.

#include <nanobind/eigen/dense.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>

#include "common.hpp"
#include "gyro/analysis/level_curves.hpp"
#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/analysis/potential_trajectory.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::py {
namespace {

using State = CardanGyro<double>::State;

struct CardanOptions {
  std::string scenario;
  CardanParameters par;
  double alpha0, beta0;
  std::string push;
  std::optional<double> chi1, chi2, t_end, revolutions, dt_out;
  double rtol, atol;
  std::string driver;
  long max_steps;
  bool marks;
  std::string macro;  // driver="averaged"
  double t1_periods;
  int micro_cycles;
  double macro_tol, micro_tol;
  std::string curve;
};

/// The number as typed: the shortest decimal that reads back as the same double (the CLI's messages).
std::string typed(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

/// A traced curve's 2-state model behind a std::function (see run_curve).
struct Curve2 {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Vector2d;
  std::function<void(double, const State&, State&)> f;
  void rhs(double t, const State& x, State& dx) const { f(t, x, dx); }
};

/// curve=...: the kinematic trajectory (1.9) Phi = Phi0, the potential trajectory F = F0 (schedule D = cos beta
/// + mu p/2), integrated by DOP853 over t_end (default the return time T), or the energy trajectory K = 0 traced
/// by continuation; as `gyro cardan --curve` (apps/commands/cardan.cpp run_curve).
Result run_curve(const CardanOptions& o, const CardanGyro<double>& gyro, const CardanInitial& ic,
                 const Tolerances& tol) {
  const auto& par = gyro.parameters();
  if (o.driver != "auto" && o.driver != "dop853")
    throw InvalidParameter("driver", "auto or dop853 with --curve (the curves are integrated by DOP853)",
                           "'" + o.driver + "'");
  if (o.marks) throw InvalidParameter("marks", "no --marks with --curve (a traced curve has no marked points)", "True");
  Summary s;
  s.add("model", "cardan gyro (seed 000), traced curve");
  s.add("curve", o.curve);
  s.add("mu = omega/Omega", par.mu());
  s.add("alpha0 [rad]", o.alpha0);
  s.add("beta0 [rad]", o.beta0);
  s.add("return time T = 2pi/(omega Phi0) [s]", gyro.return_time());
  nb::dict columns;
  if (o.curve == "kinematic" || o.curve == "potential") {
    const double span = o.t_end ? *o.t_end
                        : o.revolutions ? *o.revolutions * 2 * std::numbers::pi / par.omega
                                        : gyro.return_time();
    detail::require_positive("t-end", span);
    const double dt_out = o.dt_out.value_or(span / 1000);
    detail::require_positive("dt-out", dt_out);
    Dop853Options dop;
    dop.tolerances = tol;
    dop.max_steps = o.max_steps;
    dop.output = OutputSchedule::uniform(dt_out);
    Columns csv({"t", "alpha", "beta"});
    const Eigen::Vector2d x0(o.alpha0, o.beta0);
    double drift = 0;
    SignalPoll poll;
    // both curves through one type-erased 2-state model and observer: one DOP853 instantiation, not two (the
    // same arithmetic in the same order, so the CLI's numbers)
    const auto trace = [&](const Curve2& model, const std::function<double(const Eigen::Vector2d&)>& invariant,
                           const char* name) {
      const double I0 = invariant(x0);
      const Polled<Curve2> polled(model, poll);
      const std::function<bool(double, const Eigen::Vector2d&)> observer = [&](double t, const Eigen::Vector2d& x) {
        require_finite_state(t, x,
                             "the state is not finite at this output (tolerances too loose, or the "
                             "parameters beyond the model's range)");
        csv.row({t, x[0], x[1]});
        drift = std::max(drift, std::abs(invariant(x) - I0));
        poll.poll();
        return true;
      };
      const auto r = run_released([&] { return integrate_dop853(polled, 0.0, x0, span, observer, dop); });
      s.add("t_end [s]", r.t);
      s.add(std::string("max |") + name + " - its start value|", drift);
      s.add("steps", r.stats.steps);
    };
    const auto traced = [&](const auto& m, const char* name) {
      trace(Curve2{[&m](double t, const Eigen::Vector2d& x, Eigen::Vector2d& dx) { m.rhs(t, x, dx); }},
            [&m](const Eigen::Vector2d& x) { return m.first_integral(0.0, x); }, name);
    };
    if (o.curve == "kinematic") {
      traced(KinematicTrajectory<double>(par), "Phi");
    } else {
      const PotentialTrajectory<double> pot(par, PotentialSchedule::half_p);
      s.add("schedule", "alpha_dot = omega F_beta/(Omega D), beta_dot = -omega F_alpha/(Omega D), D = cos beta + mu p/2");
      traced(pot, "F/Omega");
    }
    s.add("rows written", csv.rows());
    columns = csv.to_dict();
  } else if (o.curve == "energy") {
    std::vector<Point2> pts;
    try {
      // the CLI's tracer settings (apps/commands/cardan.cpp): steps of 2e-3 rad keep the Newton correction
      // converging across the strip beside the well's edge
      LevelCurveOptions lo;
      lo.step = 2e-3;
      lo.max_points = 5000;
      pts = energy_trajectory(gyro, ic, Point2(o.alpha0, o.beta0), 1e-2, lo);
    } catch (const InvalidParameter&) {
      const double K = energy_function_K(gyro, ic, o.alpha0, o.beta0);
      throw InvalidParameter(
          "curve", "a start with a zero of K within 0.01 rad along grad F for the energy trajectory K = 0 (section 4)",
          "'" + o.curve + "' from (alpha0, beta0) = (" + typed(o.alpha0) + ", " + typed(o.beta0) + ") with chi = (" +
              typed(ic.chi1) + ", " + typed(ic.chi2) + ")" + " (K = " + detail::format_value(K) +
              " there and no sign change nearby)");
    }
    Columns csv({"alpha", "beta"});
    for (const auto& q : pts) csv.row({q[0], q[1]});
    s.add("points", static_cast<long>(pts.size()));
    s.add("rows written", csv.rows());
    columns = csv.to_dict();
  } else {
    throw InvalidParameter("curve", "kinematic, potential or energy", "'" + o.curve + "'");
  }
  s.add("status", "completed");
  return Result{columns, s.to_dict()};
}

/// driver="averaged": the marked-point averaging driver (section 5), as `gyro cardan --driver averaged`
/// (apps/commands/cardan.cpp run_averaged): the macro points as rows, the marked points met as .marks.
/// The averaging options of the CLI's --macro, --t1-periods, --micro-cycles, --macro-tol, --micro-tol,
/// --max-steps (apps/commands/cardan.cpp run_averaged), the micro-integrations polling `poll`.
BasicAveragingOptions<PolledDop853Options> averaging_options(const std::string& macro, double t1_periods,
                                                             int micro_cycles, double macro_tol, double micro_tol,
                                                             long max_steps, SignalPoll& poll) {
  BasicAveragingOptions<PolledDop853Options> ao;
  if (macro == "paper")
    ao.macro = AveragingMacro::paper;
  else if (macro != "adaptive")
    throw InvalidParameter("macro", "paper or adaptive", "'" + macro + "'");
  ao.t1_periods = t1_periods;
  ao.micro_cycles = micro_cycles;
  require_tolerance("macro-tol", macro_tol);
  ao.macro_tol = macro_tol;
  ao.fit_degree = std::min(3, micro_cycles);
  PolledDop853Options micro;
  require_tolerance("micro-tol", micro_tol);
  micro.tolerances.rtol = micro.tolerances.atol = micro_tol;
  if (max_steps < 1) throw InvalidParameter("max-steps", "an integer >= 1", std::to_string(max_steps));
  micro.max_steps = max_steps;
  micro.poll = &poll;
  ao.micro = micro;
  ao.validate();
  return ao;
}

/// The marked points' columns t, alpha, beta, alpha_dot, beta_dot, F.
nb::dict marked_point_columns(const std::vector<MarkedPoint<double>>& pts) {
  Columns c({"t", "alpha", "beta", "alpha_dot", "beta_dot", "F"});
  for (const auto& m : pts) c.row({m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot, m.F});
  return c.to_dict();
}

/// gyro.marked_point_average(gyro, initial, t_end, ...): the driver's whole result.
nb::dict marked_point_average_py(const CardanGyro<double>& gyro, const CardanInitial& ic, double t_end,
                                 const std::string& macro, double t1_periods, int micro_cycles, double macro_tol,
                                 double micro_tol, long max_steps) {
  SignalPoll poll;
  const auto ao = averaging_options(macro, t1_periods, micro_cycles, macro_tol, micro_tol, max_steps, poll);
  const auto res = run_released([&] { return marked_point_average(gyro, ic, t_end, ao); });
  Columns mp({"t", "alpha", "beta", "alpha_dot", "beta_dot"});
  for (const auto& m : res.macro_points) mp.row({m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot});
  nb::dict d;
  d["macro_points"] = mp.to_dict();
  d["first_kind"] = marked_point_columns(res.first_kind);
  d["second_kind"] = marked_point_columns(res.second_kind);
  const auto& f = res.final_point;
  nb::dict fp;
  fp["t"] = f.t, fp["alpha"] = f.alpha, fp["beta"] = f.beta, fp["alpha_dot"] = f.alpha_dot,
  fp["beta_dot"] = f.beta_dot, fp["F"] = f.F;
  d["final_point"] = fp;
  d["strip_width"] = res.strip_width;
  d["return_time"] = res.return_time ? nb::cast(*res.return_time) : nb::none();
  d["macro_steps"] = res.macro_steps;
  d["rejected_macro_steps"] = res.rejected_macro_steps;
  d["micro_cycles"] = res.micro_cycles;
  d["skipped_cycles"] = res.skipped_cycles;
  d["fallback"] = res.fallback;
  d["wall_seconds"] = res.wall_seconds;
  return d;
}

/// driver="averaged": the marked-point averaging driver (section 5), as `gyro cardan --driver averaged`
/// (apps/commands/cardan.cpp run_averaged): the macro points as rows, the marked points met as .marks.
Result run_averaged(const CardanOptions& o, const CardanGyro<double>& gyro, const CardanInitial& ic, double t_end) {
  SignalPoll poll;
  const auto ao = averaging_options(o.macro, o.t1_periods, o.micro_cycles, o.macro_tol, o.micro_tol, o.max_steps, poll);
  const auto res = run_released([&] { return marked_point_average(gyro, ic, t_end, ao); });

  Columns csv({"t", "alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"});
  const double E0 = gyro.first_integral(0, ic.state(gyro));
  const auto row = [&](double t, double a, double b, double ad, double bd) {
    csv.row({t, a, b, ad, bd, gyro.first_integral(t, CardanGyro<double>::State(a, b, ad, bd)) - E0});
  };
  for (const auto& m : res.macro_points) row(m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot);
  const auto& f = res.final_point;
  if (res.macro_points.empty() || f.t > res.macro_points.back().t) row(f.t, f.alpha, f.beta, f.alpha_dot, f.beta_dot);
  Columns mk({"t", "alpha", "beta", "kind", "F"});
  if (o.marks) {
    std::vector<MarkedPoint<double>> all(res.first_kind);
    all.insert(all.end(), res.second_kind.begin(), res.second_kind.end());
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.t < y.t; });
    for (const auto& m : all) mk.row({m.t, m.alpha, m.beta, static_cast<double>(static_cast<int>(m.kind)), m.F});
  }
  Summary s;
  s.add("model", "cardan gyro (seed 000), marked-point averaging (section 5)");
  s.add("scenario", o.scenario);
  s.add("driver", "averaged (" + o.macro + " macro step; micro: dop853)");
  s.add("micro tolerance", o.micro_tol);
  s.add("mu = omega/Omega", gyro.parameters().mu());
  s.add("t_end [s]", t_end);
  s.add("final first-kind point t [s]", f.t);
  s.add("final alpha [rad]", f.alpha);
  s.add("final beta [rad]", f.beta);
  if (res.return_time)
    s.add("return time t_N [s]", *res.return_time);
  else
    s.add("return time t_N [s]", "not reached");
  s.add("return time T = 2pi/(omega Phi0) [s]", gyro.return_time());
  s.add("strip width [rad]", res.strip_width);
  s.add("macro steps", res.macro_steps);
  s.add("rejected macro steps", res.rejected_macro_steps);
  s.add("micro cycles integrated", res.micro_cycles);
  s.add("nutation cycles skipped", res.skipped_cycles);
  s.add("fallback", res.fallback.empty() ? "none" : res.fallback);
  s.add("rows written", csv.rows());
  s.add("wall time [s]", res.wall_seconds);
  s.add("status", "completed");
  Result r{csv.to_dict(), s.to_dict()};
  if (o.marks) r.marks = mk.to_dict();
  return r;
}

Result cardan(const CardanOptions& o) {
  const std::string& scenario = o.scenario;
  const std::string& push = o.push;
  const std::string& driver = o.driver;
  const auto &chi1 = o.chi1, &chi2 = o.chi2, &t_end_opt = o.t_end, &revolutions = o.revolutions,
             &dt_out_opt = o.dt_out;
  const double alpha0 = o.alpha0, beta0 = o.beta0, rtol = o.rtol, atol = o.atol;
  const long max_steps = o.max_steps;
  const bool marks = o.marks;
  if (scenario != "none" && scenario != "earth")
    throw InvalidParameter("scenario", "none or earth", "'" + scenario + "'");
  CardanParameters par = o.par;
  if (scenario == "earth") par = CardanInertias::earth_instrument().parameters();
  const CardanGyro<double> gyro(par);

  CardanInitial ic;
  if (chi1 || chi2) {
    if (!(chi1 && chi2)) throw InvalidParameter("chi1/chi2", "both --chi1 and --chi2", "only one");
    ic = {alpha0, beta0, *chi1, *chi2};
  } else if (push == "compensating" || (push.empty() && driver != "averaged")) {
    ic = CardanInitial::compensating(gyro, alpha0, beta0);
  } else if (push == "released" || push.empty()) {  // the averaged driver's default: released
    ic = CardanInitial::released(alpha0, beta0);
  } else {
    throw InvalidParameter("push", "compensating or released", "'" + push + "'");
  }
  const State x0 = ic.state(gyro);

  if (t_end_opt && revolutions) throw InvalidParameter("t-end", "either --t-end or --revolutions", "both");
  double t_end = scenario == "earth" ? 600.0 : 2 * std::numbers::pi / par.omega;
  if (t_end_opt) t_end = *t_end_opt;
  if (revolutions) {
    detail::require_positive("revolutions", *revolutions);
    t_end = *revolutions * 2 * std::numbers::pi / par.omega;
  }
  detail::require_positive("t-end", t_end);
  if (dt_out_opt) detail::require_positive("dt-out", *dt_out_opt);  // nan, -1, 0 are refused, not the default
  const double dt_out = dt_out_opt.value_or(t_end / 1000);
  detail::require_positive("dt-out", dt_out);
  if (max_steps < 1) throw InvalidParameter("max-steps", "an integer >= 1", std::to_string(max_steps));

  Tolerances tol;
  require_tolerance("rtol", rtol);
  require_tolerance("atol", atol, false);
  tol.rtol = rtol;
  tol.atol = atol;
  tol.validate(4);
  if (!o.curve.empty()) return run_curve(o, gyro, ic, tol);
  if (driver == "averaged") return run_averaged(o, gyro, ic, t_end);
  if (driver != "auto" && driver != "dop853")
    throw InvalidParameter("driver", "auto, dop853 or averaged (the Python package integrates with DOP853 only)",
                           "'" + driver + "'");
  Dop853Options dop;
  dop.tolerances = tol;
  dop.output = OutputSchedule::uniform(dt_out);
  dop.max_steps = max_steps;
  dop.validate(4);

  const double E0 = gyro.first_integral(0, x0);
  Columns csv({"t", "alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"});
  Columns mk({"t", "alpha", "beta", "kind", "F"});
  long n_first = 0, n_second = 0;
  SignalPoll poll;
  auto observer = observe(
      [&](double t, const State& x) {
        require_finite_state(t, x,
                             "the state is not finite at this output (tolerances too loose, or the parameters "
                             "beyond the model's range)");
        csv.row({t, x[0], x[1], x[2], x[3], gyro.first_integral(t, x) - E0});
        poll.poll();
        return true;
      },
      [&](const Event<double, 4>& e) {
        const auto m = to_marked_point(gyro, e);
        (m.kind == MarkKind::first ? n_first : n_second)++;
        if (marks) mk.row({m.t, m.alpha, m.beta, static_cast<double>(static_cast<int>(m.kind)), m.F});
        return true;
      });
  const Polled<CardanGyro<double>> polled(gyro, poll);
  const auto res = run_released([&] {
    if (marks)  // the event function of marked_point_events, on the polled model
      return integrate(
          with_events<1>(
              polled, [&gyro](double, const State& x, Eigen::Matrix<double, 1, 1>& g) { g[0] = gyro.dF_dt(x); }, {0}),
          0.0, x0, t_end, observer, dop);
    return integrate(polled, 0.0, x0, t_end, observer, dop);
  });

  const double A = gyro.nutation_frequency(beta0);
  Summary s;
  s.add("model", "cardan gyro (seed 000, eqs. 1.1-1.2)");
  s.add("scenario", scenario);
  // the package has DOP853 only: its auto is DOP853 where the CLI's picks its Taylor driver, at rtol <= 1e-9
  // (gyro::cli::auto_driver, apps/cli/driver.hpp; docs/python.md); above, both say the same
  constexpr double kCliTaylorMaxRtol = 1e-9;
  s.add("driver", driver != "auto"            ? driver
                  : rtol > kCliTaylorMaxRtol ? std::string("dop853 (auto: fastest for this model at this tolerance)")
                                             : std::string("dop853 (auto: the Python package's driver)"));
  s.add("mu = omega/Omega", par.mu());
  s.add("t_end [s]", res.t);
  s.add("nutation frequency A [rad/s]", A);
  s.add("nutation cycles", std::abs(A) * res.t / (2 * std::numbers::pi));
  s.add("return time T [s]", gyro.return_time());
  s.add("final alpha [rad]", res.x[0]);
  s.add("final beta [rad]", res.x[1]);
  s.add("first integral drift", gyro.first_integral(res.t, res.x) - E0);
  s.add("steps", res.stats.steps);
  s.add("rhs evaluations", res.stats.rhs_evals);
  s.add("rejected steps", res.stats.error_test_failures);
  if (marks) {
    s.add("marked points, first kind", n_first);
    s.add("marked points, second kind", n_second);
  }
  s.add("rows written", csv.rows());
  s.add("wall time [s]", res.stats.wall_seconds);
  s.add("status", "completed");
  Result r{csv.to_dict(), s.to_dict()};
  if (marks) r.marks = mk.to_dict();
  return r;
}

constexpr const char* kCardanDoc = R"(Direct run of the Cardan gyro (seed 000, eqs. 1.1-1.2), as `gyro cardan`.

Keyword arguments are the CLI's long options with '-' -> '_' and the same defaults:
  scenario     'none' or 'earth' (Earth rate, 1000 rev/s, phi 60 deg; replaces P..Omega)
  P, Q, R, S   inertia ratios (I0 + I1y)/I, (I0 + I1z + I2z)/I, (I0 + I1z - I1x)/I, (I1z - I1y + I2x - I2y)/I [-]
  a            imbalance m g lambda/(I Omega) [-];  phi [rad]
  omega        base rate [rad/s] > 0;  Omega: rotor axial rate [rad/s] != 0
  alpha0, beta0  initial angles [rad], |beta0| < pi/2
  push         'compensating' (default) or 'released';  chi1, chi2: alpha_dot(0)/omega, beta_dot(0)/omega (both)
  t_end [s]    (default one base revolution 2 pi/omega; earth: 600 s) or revolutions (in 2 pi/omega)
  dt_out [s]   output interval (None: t_end/1000);  rtol, atol: DOP853 tolerances;  max_steps: step limit
  driver       'auto', 'dop853' or 'averaged' (marked-point averaging, section 5; default push 'released')
  marks        True: also the marked points (zeros of dF/dt) in .marks: t, alpha, beta, kind (1 min, 2 max of F), F
  macro        averaged: 'adaptive' (error-controlled macro step) or 'paper' (Euler step over t1);
  t1_periods   averaged, paper: extrapolation span in nutation periods;  micro_cycles: cycles per micro-integration
  macro_tol [rad] averaged, adaptive: macro tolerance;  micro_tol: rtol = atol of the micro-integrations
  curve        'kinematic' (Phi = Phi0, columns t, alpha, beta), 'potential' (F = F0, D = cos beta + mu p/2;
               t, alpha, beta) or 'energy' (K = 0 by continuation; alpha, beta) instead of a run; span t_end
               (default the return time T)

Returns a Result: .columns t [s], alpha, beta [rad], alpha_dot, beta_dot [rad/s], first_integral_residual
[rad^2/s^2]; .summary the CLI's summary. Raises ValueError for a bad value, gyro.SolverError when DOP853 fails,
KeyboardInterrupt on Ctrl-C (the GIL is released during the run).)";

}  // namespace

void bind_cardan(nb::module_& m) {
  using namespace nb::literals;
  const CardanParameters d;
  const CardanInitial ic0;
  const AveragingOptions ad;
  m.def(
      "cardan",
      [](const std::string& scenario, double P, double Q, double R, double S, double a, double phi, double omega,
         double Omega, double alpha0, double beta0, const std::string& push, std::optional<double> chi1,
         std::optional<double> chi2, std::optional<double> t_end, std::optional<double> revolutions,
         std::optional<double> dt_out, double rtol, double atol, const std::string& driver, long max_steps,
         bool marks, const std::string& macro, double t1_periods, int micro_cycles, double macro_tol,
         double micro_tol, const std::string& curve) {
        return cardan({scenario, CardanParameters{P, Q, R, S, a, phi, omega, Omega}, alpha0, beta0, push, chi1, chi2,
                       t_end, revolutions, dt_out, rtol, atol, driver, max_steps, marks, macro, t1_periods,
                       micro_cycles, macro_tol, micro_tol, curve});
      },
      nb::kw_only(), "scenario"_a = "none", "P"_a = d.P, "Q"_a = d.Q, "R"_a = d.R, "S"_a = d.S, "a"_a = d.a,
      "phi"_a = d.phi, "omega"_a = d.omega, "Omega"_a = d.Omega, "alpha0"_a = ic0.alpha0, "beta0"_a = ic0.beta0,
      "push"_a = "", "chi1"_a = nb::none(), "chi2"_a = nb::none(), "t_end"_a = nb::none(),
      "revolutions"_a = nb::none(), "dt_out"_a = nb::none(), "rtol"_a = 1e-10, "atol"_a = 1e-12, "driver"_a = "auto",
      "max_steps"_a = 1'000'000'000L, "marks"_a = false, "macro"_a = "adaptive", "t1_periods"_a = ad.t1_periods,
      "micro_cycles"_a = ad.micro_cycles, "macro_tol"_a = ad.macro_tol, "micro_tol"_a = AveragingOptions::kMicroTolerance,
      "curve"_a = "", kCardanDoc);

  m.def("marked_point_average", &marked_point_average_py, "gyro"_a, "initial"_a, "t_end"_a, nb::kw_only(),
        "macro"_a = "adaptive", "t1_periods"_a = ad.t1_periods, "micro_cycles"_a = ad.micro_cycles,
        "macro_tol"_a = ad.macro_tol, "micro_tol"_a = AveragingOptions::kMicroTolerance, "max_steps"_a = 1'000'000'000L,
        "The marked-point averaging driver (section 5) from `initial` to t_end [s]: a dict with macro_points (the "
        "first-kind marked trajectory: t [s], alpha, beta [rad], alpha_dot, beta_dot [rad/s] with the rates (4.1)), "
        "first_kind and second_kind (the marked points met in its micro and direct integrations, with F [rad/s]), "
        "final_point (the last first-kind point at or before t_end), strip_width [rad], return_time [s] or None, "
        "macro_steps, rejected_macro_steps, micro_cycles, skipped_cycles, fallback ('' or why it integrated "
        "directly), wall_seconds. The options are gyro.cardan's for driver='averaged'.");

  nb::class_<CardanParameters>(m, "CardanParameters",
                               "Dimensionless parameters of the Cardan gyro (section 1 of Smolitsky 1967)")
      .def(nb::init<>())
      .def(
          "__init__",
          [](CardanParameters* p, double P, double Q, double R, double S, double a, double phi, double omega,
             double Omega) { new (p) CardanParameters{P, Q, R, S, a, phi, omega, Omega}; },
          nb::kw_only(), "P"_a = d.P, "Q"_a = d.Q, "R"_a = d.R, "S"_a = d.S, "a"_a = d.a, "phi"_a = d.phi,
          "omega"_a = d.omega, "Omega"_a = d.Omega)
      .def_rw("P", &CardanParameters::P, "(I0 + I1y)/I [-]")
      .def_rw("Q", &CardanParameters::Q, "(I0 + I1z + I2z)/I [-]")
      .def_rw("R", &CardanParameters::R, "(I0 + I1z - I1x)/I [-]")
      .def_rw("S", &CardanParameters::S, "(I1z - I1y + I2x - I2y)/I [-]")
      .def_rw("a", &CardanParameters::a, "imbalance m g lambda/(I Omega) [-]")
      .def_rw("phi", &CardanParameters::phi, "phi [rad]: the base rate axis makes pi/2 - phi with Z")
      .def_rw("omega", &CardanParameters::omega, "base rate omega [rad/s] > 0")
      .def_rw("Omega", &CardanParameters::Omega, "rotor axial rate Omega [rad/s] != 0")
      .def_prop_ro("mu", &CardanParameters::mu, "mu = omega/Omega [-]")
      .def("validate", &CardanParameters::validate, "raises ValueError naming the first bad parameter")
      .def_static(
          "earth_instrument", [] { return CardanInertias::earth_instrument().parameters(); },
          "the 'earth' scenario: Earth rate, 1000 rev/s, phi 60 deg")
      .def("__repr__", [](const CardanParameters& p) {
        return "CardanParameters(P=" + detail::format_value(p.P) + ", Q=" + detail::format_value(p.Q) +
               ", R=" + detail::format_value(p.R) + ", S=" + detail::format_value(p.S) +
               ", a=" + detail::format_value(p.a) + ", phi=" + detail::format_value(p.phi) +
               ", omega=" + detail::format_value(p.omega) + ", Omega=" + detail::format_value(p.Omega) + ")";
      });

  using G = CardanGyro<double>;
  nb::class_<G>(m, "CardanGyro",
                "The Cardan gyro (1.1)-(1.2) on a base rotating at omega about e = cos(phi) X + sin(phi) Z.\n"
                "State x = (alpha, beta [rad], alpha_dot, beta_dot [rad/s]); time in seconds.")
      .def(nb::init<const CardanParameters&>(), "parameters"_a, "raises ValueError for bad parameters")
      .def_prop_ro("parameters", &G::parameters)
      .def_prop_ro("kappa", &G::kappa, "kappa = a - sin(phi) [-]")
      .def_prop_ro("mu", &G::mu, "omega/Omega [-]")
      .def("f", &G::f, "beta"_a, "f(beta) = Q - R sin^2(beta) [-]")
      .def("Phi", &G::Phi, "alpha"_a, "beta"_a, "Phi = kappa sin(beta) - cos(phi) cos(alpha) cos(beta) [-]")
      .def("Phi_alpha", &G::Phi_alpha, "alpha"_a, "beta"_a, "dPhi/dalpha [1/rad]")
      .def("Phi_beta", &G::Phi_beta, "alpha"_a, "beta"_a, "dPhi/dbeta [1/rad]")
      .def("Psi", &G::Psi, "alpha"_a, "beta"_a, "Psi = (R cos^2(gamma) + S cos^2(phi) sin^2(alpha))/2 [-]")
      .def("p", &G::p, "alpha"_a, "beta"_a, "p = (R - P) cos(phi) cos(alpha) - 2 R cos(beta) cos(gamma) [-]")
      .def("F", &G::F, "alpha"_a, "beta"_a, "F = Omega Phi + omega Psi [rad/s]")
      .def("cos_gamma", &G::cos_gamma, "alpha"_a, "beta"_a, "cos(gamma) = e . x1 [-]")
      .def(
          "rhs",
          [](const G& g, double t, const G::State& x) {
            G::State dx;
            g.rhs(t, x, dx);
            return dx;
          },
          "t"_a, "x"_a, "dx/dt of (1.1)-(1.2) at (t [s], x)")
      .def("first_integral", &G::first_integral, "t"_a, "x"_a,
           "f alpha_dot^2 + P beta_dot^2 + 2 omega F [rad^2/s^2], constant along solutions (1.4)")
      .def("nutation_frequency", &G::nutation_frequency, "beta0"_a,
           "A = Omega cos(beta0)/sqrt(P f(beta0)) [rad/s]")
      .def("return_time", &G::return_time, "T = 2 pi/(omega Phi0) [s], Phi0 = sqrt(kappa^2 + cos^2 phi)")
      .def(
          "compensating_state",
          [](const G& g, double alpha0, double beta0) { return CardanInitial::compensating(g, alpha0, beta0).state(g); },
          "alpha0"_a, "beta0"_a, "x(0) with the compensating push chi = chi* (1.9)")
      .def(
          "released_state",
          [](const G& g, double alpha0, double beta0) { return CardanInitial::released(alpha0, beta0).state(g); },
          "alpha0"_a, "beta0"_a, "x(0) of the released gyro (rates 0)");
}

}  // namespace gyro::py
