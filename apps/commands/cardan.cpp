// `gyro cardan`: a direct run of the Cardan gyro (seed 000), streaming CSV.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "cli/checkpoint.hpp"
#include "cli/command.hpp"
#include "cli/csv.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/analysis/level_curves.hpp"
#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/analysis/potential_trajectory.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/generated/taylor_kernels.hpp"
#include "cli/driver.hpp"

namespace {

using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;

struct Options {
  std::string scenario = "none";
  CardanParameters par;
  double alpha0 = 0.3, beta0 = 0.2;
  std::string push;  // default: compensating (direct), released (averaged)
  std::optional<double> chi1, chi2;
  std::optional<double> t_end, revolutions;
  std::optional<double> dt_out;  // not given: chosen from the span
  double rtol = 1e-10, atol = 1e-12;
  std::string driver = "auto";
  std::string out = "-", marks, summary;
  long max_steps = 1'000'000'000;
  // --driver averaged
  std::string macro = "adaptive";
  double t1_periods = 150, macro_tol = 1e-8;
  double micro_tol = gyro::AveragingOptions::kMicroTolerance;  // the micro-integrations' rtol = atol, not --rtol
  std::string micro_driver = "dop853";
  int micro_cycles = 3;
  std::string curve;  // --curve: kinematic, potential or energy (empty: a run of the equations of motion)
  std::vector<const CLI::Option*> instrument;  // --P ... --Omega, which --scenario earth sets
  gyro::cli::CheckpointOptions checkpoint;     // --checkpoint, --checkpoint-every, --resume
};

using gyro::cli::require_finite_state;

/// A number as the user would type it: the shortest decimal that reads back as the same double.
std::string typed(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

/// `--curve`: the traced curves of section 1 and 4 from the start (alpha0, beta0) — the kinematic trajectory (1.9)
/// Phi = Phi0 and the potential trajectory F = F0 with its schedule (the paper's denominator cos beta + mu p/2,
/// include/gyro/analysis/potential_trajectory.hpp), integrated by DOP853 at --rtol/--atol over --t-end (default:
/// the return time T), and the energy trajectory K = 0 traced by continuation (no schedule: no t column).
int run_curve(const Options& o, const CardanGyro<double>& gyro, const CardanInitial& ic, const gyro::Tolerances& tol) {
  const auto& par = gyro.parameters();
  if (o.driver != "auto" && o.driver != "dop853")
    throw gyro::InvalidParameter("driver", "auto or dop853 with --curve (the curves are integrated by DOP853)",
                                 "'" + o.driver + "'");
  if (!o.marks.empty())
    throw gyro::InvalidParameter("marks", "no --marks with --curve (a traced curve has no marked points)",
                                 "'" + o.marks + "'");
  if (!o.checkpoint.path.empty() || !o.checkpoint.resume.empty())
    throw gyro::InvalidParameter(o.checkpoint.path.empty() ? "resume" : "checkpoint",
                                 "no checkpoints with --curve (a traced curve is a short run)",
                                 "'" + (o.checkpoint.path.empty() ? o.checkpoint.resume : o.checkpoint.path) + "'");
  gyro::cli::Summary s;
  s.add("model", "cardan gyro (seed 000), traced curve");
  s.add("curve", o.curve);
  s.add("mu = omega/Omega", par.mu());
  s.add("alpha0 [rad]", o.alpha0);
  s.add("beta0 [rad]", o.beta0);
  s.add("return time T = 2pi/(omega Phi0) [s]", gyro.return_time());
  long rows = 0;
  bool stopped = false;
  if (o.curve == "kinematic" || o.curve == "potential") {
    // the span: --t-end or --revolutions as given, else one return time T of the kinematic trajectory
    const double span = o.t_end ? *o.t_end
                        : o.revolutions ? *o.revolutions * 2 * std::numbers::pi / par.omega
                                        : gyro.return_time();
    gyro::detail::require_positive("t-end", span);
    const double dt_out = o.dt_out.value_or(span / 1000);
    gyro::detail::require_positive("dt-out", dt_out);
    gyro::Dop853Options dop;
    dop.tolerances = tol;
    dop.max_steps = o.max_steps;
    dop.output = gyro::OutputSchedule::uniform(dt_out);
    gyro::cli::CsvWriter csv(o.out, {"t", "alpha", "beta"});
    const Eigen::Vector2d x0(o.alpha0, o.beta0);
    double drift = 0;
    const auto trace = [&](const auto& model, const char* invariant) {
      const double I0 = model.first_integral(0.0, x0);
      gyro::SolveResult<double, 2> r{};
      double t_last = 0;
      try {
        // the right-hand side polls the interrupt flag: a span whose outputs are far apart (--t-end 1e96, found
        // by tests/fuzz/cli_args_fuzz.cpp) stops within a step too
        r = gyro::integrate_dop853(
            gyro::cli::InterruptibleModel(model), 0.0, x0, span,
            [&](double t, const Eigen::Vector2d& x) {
              require_finite_state(t, x);
              csv.row({t, x[0], x[1]});
              t_last = t;
              drift = std::max(drift, std::abs(model.first_integral(t, x) - I0));
              return !gyro::cli::interrupted();
            },
            dop);
        stopped = r.termination != gyro::Termination::reached_end;
      } catch (const gyro::cli::Interrupted&) {
        stopped = true;
        r.t = t_last;  // the last row's time
      }
      s.add("t_end [s]", r.t);
      s.add(std::string("max |") + invariant + " - its start value|", drift);
      s.add("steps", r.stats.steps);
    };
    if (o.curve == "kinematic") {
      trace(gyro::KinematicTrajectory<double>(par), "Phi");
    } else {
      const gyro::PotentialTrajectory<double> pot(par, gyro::PotentialSchedule::half_p);
      s.add("schedule", "alpha_dot = omega F_beta/(Omega D), beta_dot = -omega F_alpha/(Omega D), D = cos beta + mu p/2");
      trace(pot, "F/Omega");
    }
    csv.close();
    rows = csv.rows();
  } else if (o.curve == "energy") {
    std::vector<gyro::Point2> pts;
    try {
      // K changes by O(Omega^3) across the strip beside the well's edge: steps of 2e-3 rad keep the tracer's
      // Newton correction converging for mu down to 1e-4 (1e-2 fails there)
      gyro::LevelCurveOptions lo;
      lo.step = 2e-3;
      lo.max_points = 5000;
      pts = gyro::energy_trajectory(gyro, ic, gyro::Point2(o.alpha0, o.beta0), 1e-2, lo);
    } catch (const gyro::InvalidParameter&) {
      const double K = gyro::energy_function_K(gyro, ic, o.alpha0, o.beta0);
      throw gyro::InvalidParameter(
          "curve",
          "a start with a zero of K within 0.01 rad along grad F for the energy trajectory K = 0 (section 4)",
          "'" + o.curve + "' from (alpha0, beta0) = (" + typed(o.alpha0) + ", " + typed(o.beta0) +
              ") with chi = (" + typed(ic.chi1) + ", " + typed(ic.chi2) + ")" +
              " (K = " + gyro::detail::format_value(K) + " there and no sign change nearby)");
    }
    gyro::cli::CsvWriter csv(o.out, {"alpha", "beta"});
    for (const auto& q : pts) csv.row({q[0], q[1]});
    csv.close();
    rows = csv.rows();
    s.add("points", static_cast<long>(pts.size()));
  } else {
    throw gyro::InvalidParameter("curve", "kinematic, potential or energy", "'" + o.curve + "'");
  }
  s.add("rows written", rows);
  return gyro::cli::finish_run("cardan", s, stopped, o.summary);
}

/// `--driver averaged`: the marked-point averaging driver (include/gyro/analysis/marked_point_averaging.hpp), its
/// micro-integrations on the driver of `Micro` (interruptible options of taylor or dop853).
template <class Micro>
int run_averaged_with(const Options& o, const CardanGyro<double>& gyro, const CardanInitial& ic, double t_end) {
  // the micro-integrations poll the interrupt flag (cli/run_control.hpp): Interrupted escapes the driver
  gyro::BasicAveragingOptions<Micro> ao;
  if (o.macro == "paper")
    ao.macro = gyro::AveragingMacro::paper;
  else if (o.macro != "adaptive")
    throw gyro::InvalidParameter("macro", "paper or adaptive", "'" + o.macro + "'");
  ao.t1_periods = o.t1_periods;
  ao.micro_cycles = o.micro_cycles;
  gyro::cli::require_tolerance("macro-tol", o.macro_tol);
  ao.macro_tol = o.macro_tol;
  ao.fit_degree = std::min(3, o.micro_cycles);
  Micro micro;
  gyro::cli::require_tolerance("micro-tol", o.micro_tol);
  micro.tolerances.rtol = micro.tolerances.atol = o.micro_tol;
  micro.max_steps = o.max_steps;
  ao.micro = micro;
  // checkpoints after each accepted macro step (the driver's state then, gyro/analysis/marked_point_averaging.hpp)
  std::optional<gyro::cli::Checkpoint> resumed;
  if (!o.checkpoint.resume.empty()) {
    resumed = gyro::cli::read_checkpoint(o.checkpoint.resume, "cardan", "averaged");
    ao.resume_from = resumed->state;
  }
  if (!o.checkpoint.path.empty()) ao.on_checkpoint = [](std::vector<unsigned char>) {};  // set below; validated now
  ao.validate();  // every option before any output (the outputs open at their first row)
  gyro::cli::CsvWriter csv(o.out, {"t", "alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"});
  std::unique_ptr<gyro::cli::CsvWriter> marks;
  if (!o.marks.empty())
    marks = std::make_unique<gyro::cli::CsvWriter>(o.marks, std::vector<std::string>{"t", "alpha", "beta", "kind", "F"},
                                                   "marks");
  std::vector<gyro::cli::CsvWriter*> outputs{&csv};
  if (marks) outputs.push_back(marks.get());
  if (resumed) gyro::cli::resume_outputs(o.checkpoint.resume, *resumed, outputs);
  gyro::cli::Checkpointer checkpointer(o.checkpoint, "cardan", "averaged", outputs, resumed ? resumed->wall_seconds : 0);
  const double E0 = gyro.first_integral(0, ic.state(gyro));
  double t_row = resumed ? resumed->t : 0;
  const auto row = [&](double t, double a, double b, double ad, double bd) {
    csv.row({t, a, b, ad, bd, gyro.first_integral(t, CardanGyro<double>::State(a, b, ad, bd)) - E0});
    t_row = t;
  };
  // a row per macro point as the driver finds it, so an interrupted run keeps every row up to there
  ao.on_macro_point = [&](const gyro::MacroPoint& m) { row(m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot); };
  // the last macro step's checkpoint, written when due; an interrupt inside a macro step writes it then
  std::optional<gyro::cli::Checkpoint> pending;
  if (checkpointer.enabled())
    ao.on_checkpoint = [&](std::vector<unsigned char> state) {
      pending = checkpointer.snapshot(t_row, {}, std::move(state));
      const auto due = checkpointer.due();
      if (due == gyro::CheckpointAction::none || due == gyro::CheckpointAction::stop) return;
      checkpointer.write(*pending);
      pending.reset();
      if (due == gyro::CheckpointAction::save_and_stop) throw gyro::cli::Interrupted();
    };
  gyro::AveragingResult res;
  try {
    res = gyro::marked_point_average(gyro, ic, t_end, ao);
  } catch (const gyro::cli::Interrupted&) {
    if (pending) checkpointer.write(*pending);
    // the marked points are sorted and written when the run completes: an interrupted run's marks CSV keeps
    // its header
    csv.close();
    if (marks) marks->close();
    std::cerr << "gyro cardan: interrupted after " << csv.rows() << " macro points\n";
    gyro::cli::Summary s;
    s.add("model", "cardan gyro (seed 000), marked-point averaging (section 5)");
    s.add("scenario", o.scenario);
    s.add("driver", "averaged (" + o.macro + " macro step; micro: " + o.micro_driver + ")");
    s.add("t_end [s]", t_end);
    s.add("rows written", csv.rows());
    if (resumed) s.add("resumed at t [s]", resumed->t);
    if (checkpointer.enabled()) s.add("checkpoints written", checkpointer.written());
    return gyro::cli::finish_run("cardan", s, true, o.summary);
  }
  const auto& f = res.final_point;
  if (res.macro_points.empty() || f.t > res.macro_points.back().t) row(f.t, f.alpha, f.beta, f.alpha_dot, f.beta_dot);
  if (marks) {
    std::vector<gyro::MarkedPoint<double>> all(res.first_kind);
    all.insert(all.end(), res.second_kind.begin(), res.second_kind.end());
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.t < y.t; });
    for (const auto& m : all) marks->row({m.t, m.alpha, m.beta, static_cast<double>(static_cast<int>(m.kind)), m.F});
    marks->close();
  }
  csv.close();
  gyro::cli::Summary s;
  s.add("model", "cardan gyro (seed 000), marked-point averaging (section 5)");
  s.add("scenario", o.scenario);
  s.add("driver", "averaged (" + o.macro + " macro step; micro: " + o.micro_driver + ")");
  s.add("micro tolerance", o.micro_tol);
  s.add("mu = omega/Omega", gyro.parameters().mu());
  s.add("t_end [s]", t_end);
  s.add("final first-kind point t [s]", f.t);
  s.add("final alpha [rad]", f.alpha);
  s.add("final beta [rad]", f.beta);
  // the run may end before the marked trajectory returns (the flagship Earth day ends 0.1 s short of T)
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
  if (resumed) s.add("resumed at t [s]", resumed->t);
  if (checkpointer.enabled()) s.add("checkpoints written", checkpointer.written());
  s.add("wall time [s]", res.wall_seconds + (resumed ? resumed->wall_seconds : 0));
  return gyro::cli::finish_run("cardan", s, false, o.summary);
}

int run_averaged(const Options& o, const CardanGyro<double>& gyro, const CardanInitial& ic, double t_end) {
  if (o.micro_driver == "taylor") return run_averaged_with<gyro::cli::InterruptibleTaylorOptions>(o, gyro, ic, t_end);
  if (o.micro_driver == "dop853") return run_averaged_with<gyro::cli::InterruptibleDop853Options>(o, gyro, ic, t_end);
  throw gyro::InvalidParameter("micro-driver", "taylor or dop853", "'" + o.micro_driver + "'");
}

int run(const Options& o) {
  CardanParameters par = o.par;
  if (o.scenario == "earth") {
    // the scenario is the instrument: an option it would override silently is an error
    for (const CLI::Option* opt : o.instrument)
      if (opt->count() > 0)
        throw gyro::InvalidParameter("scenario", "no " + opt->get_name() + " with --scenario earth (it sets the instrument)",
                                     "earth and " + opt->get_name() + " " + opt->results().back());
    par = gyro::CardanInertias::earth_instrument().parameters();
    // the instrument's effective values, as the summary's options record them: exact (1.4000000000000001, not
    // the 1.4 of the inertias' ratio rounded), so that typing them reproduces this run bit for bit (the averaged
    // Earth day is sensitive to an ulp of Q: docs/averaging.md)
    const double values[] = {par.P, par.Q, par.R, par.S, par.a, par.phi, par.omega, par.Omega};
    for (std::size_t i = 0; i < o.instrument.size() && i < std::size(values); ++i)
      for (auto& in : gyro::cli::run_inputs())
        if (in.option == o.instrument[i]->get_name()) in.value = typed(values[i]);
  }
  const CardanGyro<double> gyro(par);

  CardanInitial ic;
  if (o.chi1 || o.chi2) {
    if (!(o.chi1 && o.chi2)) throw gyro::InvalidParameter("chi1/chi2", "both --chi1 and --chi2", "only one");
    ic = {o.alpha0, o.beta0, *o.chi1, *o.chi2};
  } else if (o.push == "compensating" || (o.push.empty() && o.driver != "averaged")) {
    ic = CardanInitial::compensating(gyro, o.alpha0, o.beta0);
  } else if (o.push == "released" || o.push.empty()) {
    ic = CardanInitial::released(o.alpha0, o.beta0);
  } else {
    throw gyro::InvalidParameter("push", "compensating or released", "'" + o.push + "'");
  }
  const auto x0 = ic.state(gyro);

  if (o.t_end && o.revolutions) throw gyro::InvalidParameter("t-end", "either --t-end or --revolutions", "both");
  double t_end = o.scenario == "earth" ? 600.0 : 2 * std::numbers::pi / par.omega;
  if (o.t_end) t_end = *o.t_end;
  if (o.revolutions) {
    gyro::detail::require_positive("revolutions", *o.revolutions);
    t_end = *o.revolutions * 2 * std::numbers::pi / par.omega;
  }
  gyro::detail::require_positive("t-end", t_end);
  if (o.dt_out) gyro::detail::require_positive("dt-out", *o.dt_out);  // nan, -1, 0 are refused, not the default
  const double dt_out = o.dt_out.value_or(t_end / 1000);
  gyro::detail::require_positive("dt-out", dt_out);
  if (o.max_steps < 1) throw gyro::InvalidParameter("max-steps", "an integer >= 1", std::to_string(o.max_steps));

  gyro::Tolerances tol;
  gyro::cli::require_tolerance("rtol", o.rtol);
  gyro::cli::require_tolerance("atol", o.atol, false);
  tol.rtol = o.rtol;
  tol.atol = o.atol;
  tol.validate(4);
  std::vector<gyro::cli::OutputPath> csvs{{"out", o.out}};
  if (!o.marks.empty()) csvs.push_back({"marks", o.marks});
  gyro::cli::validate_checkpoint_options(o.checkpoint, csvs);
  if (!o.curve.empty()) return run_curve(o, gyro, ic, tol);
  if (o.driver == "averaged") return run_averaged(o, gyro, ic, t_end);
  // auto: the Taylor driver, the fastest for this model at the tolerances it is run at (bench/nutation_throughput,
  // docs/benchmarks.md), or dop853 where it is (gyro::cli::auto_driver); --marks too (the marked-point model has
  // its own kernel, the event dF/dt in its DAG)
  const std::string driver = o.driver == "auto" ? gyro::cli::auto_driver(tol) : o.driver;
  const bool checkpointing = !o.checkpoint.path.empty() || !o.checkpoint.resume.empty();
  if (checkpointing && driver != "taylor" && driver != "dop853")
    throw gyro::InvalidParameter("driver",
                                 "taylor, dop853 or averaged with --checkpoint or --resume (a SUNDIALS driver's saved "
                                 "state replays its run from the start)",
                                 "'" + driver + "'");
  gyro::TaylorOptions topt;
  gyro::cli::DriverOptions dopt;
  if (driver == "taylor") {
    topt.tolerances = tol;
    topt.output = gyro::OutputSchedule::uniform(dt_out);
    topt.max_steps = o.max_steps;
    topt.validate(4);
  } else {
    dopt = gyro::cli::driver_options(driver, tol);
    gyro::cli::set_output(dopt, gyro::OutputSchedule::uniform(dt_out));
    std::visit([&](auto& d) {
      d.max_steps = o.max_steps;
      d.validate(4);  // every option before any output
    }, dopt);
  }

  // a checkpoint holds the run's driver, its options (checked on --resume) and these figures of the summary
  const std::string run_kind = "direct " + driver;
  std::optional<gyro::cli::Checkpoint> resumed;
  if (!o.checkpoint.resume.empty()) resumed = gyro::cli::read_checkpoint(o.checkpoint.resume, "cardan", run_kind);
  constexpr std::size_t kFigures = 7;  // n_first, n_second, t_last, x_last
  if (resumed && resumed->figures.size() != kFigures)
    throw gyro::InvalidParameter("resume", "a checkpoint of this run", "'" + o.checkpoint.resume + "' (corrupt figures)");

  const double E0 = gyro.first_integral(0, x0);
  gyro::cli::CsvWriter csv(o.out, {"t", "alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"});
  std::unique_ptr<gyro::cli::CsvWriter> marks;
  if (!o.marks.empty())
    marks = std::make_unique<gyro::cli::CsvWriter>(o.marks, std::vector<std::string>{"t", "alpha", "beta", "kind", "F"},
                                                   "marks");
  std::vector<gyro::cli::CsvWriter*> outputs{&csv};
  if (marks) outputs.push_back(marks.get());
  if (resumed) gyro::cli::resume_outputs(o.checkpoint.resume, *resumed, outputs);
  gyro::cli::Checkpointer checkpointer(o.checkpoint, "cardan", run_kind, outputs, resumed ? resumed->wall_seconds : 0);
  gyro::cli::Progress progress(0, t_end);
  long n_first = 0, n_second = 0;
  double t_last = 0;
  CardanGyro<double>::State x_last = x0;
  if (resumed) {
    const auto& f = resumed->figures;
    n_first = static_cast<long>(f[0]), n_second = static_cast<long>(f[1]), t_last = f[2];
    x_last = CardanGyro<double>::State(f[3], f[4], f[5], f[6]);
  }
  // checkpoints between two steps (gyro/ode/schedule.hpp); an interrupt then stops the run at the next one
  const gyro::ScheduleCheckpoints sched = checkpointer.schedule(
      [&] {
        return std::vector<double>{double(n_first), double(n_second), t_last, x_last[0], x_last[1], x_last[2], x_last[3]};
      },
      resumed ? &*resumed : nullptr);
  auto observer = gyro::observe(
      [&](double t, const CardanGyro<double>::State& x) {
        require_finite_state(t, x);
        csv.row({t, x[0], x[1], x[2], x[3], gyro.first_integral(t, x) - E0});
        t_last = t;
        x_last = x;
        progress.update(t);
        return checkpointing || !gyro::cli::interrupted();  // checkpointing: stopped between two steps
      },
      [&](const gyro::Event<double, 4>& e) {
        const auto m = gyro::to_marked_point(gyro, e);
        (m.kind == gyro::MarkKind::first ? n_first : n_second)++;
        if (marks) marks->row({m.t, m.alpha, m.beta, static_cast<double>(static_cast<int>(m.kind)), m.F});
        return true;
      });

  gyro::SolveResult<double, 4> res{};
  try {
    // every driver polls the interrupt flag: DOP853 and the SUNDIALS drivers at every right-hand side (a run
    // whose steps stall between outputs stops too; InterruptibleModel, bit for bit the model's arithmetic),
    // the Taylor driver at every step (its kernel is generated from the model itself)
    // a non-owning pointer: the gyro outlives the run
    const auto shared = std::shared_ptr<const CardanGyro<double>>(std::shared_ptr<const CardanGyro<double>>(), &gyro);
    if (checkpointing) {
      // integrate_taylor's and integrate_dop853's loop, checkpointed between steps; the interrupt is polled there
      const gyro::detail::Stopwatch clock;
      const auto run_loop = [&](auto& in) {
        if (!resumed) {
          in.reset(0.0, x0);
          in.set_stop_time(t_end);
        }
        return gyro::detail::run_schedule(in, 0.0, x0, t_end, observer, gyro::OutputSchedule::uniform(dt_out), false, clock,
                                          {}, &sched);
      };
      if (driver == "taylor" && marks) {
        gyro::TaylorIntegrator<gyro::CardanMarks<double>> in(gyro::marked_point_events(gyro), topt);
        res = run_loop(in);
      } else if (driver == "taylor") {
        gyro::TaylorIntegrator<CardanGyro<double>> in(shared, topt);
        res = run_loop(in);
      } else if (marks) {
        const auto model = gyro::marked_point_events(gyro);
        gyro::Dop853Integrator<std::decay_t<decltype(model)>> in(model, std::get<gyro::Dop853Options>(dopt));
        res = run_loop(in);
      } else {
        gyro::Dop853Integrator<CardanGyro<double>> in(shared, std::get<gyro::Dop853Options>(dopt));
        res = run_loop(in);
      }
      res.stats.wall_seconds = checkpointer.wall_seconds();
    } else if (driver == "taylor") {
      // integrate_taylor's loop over an integrator that polls the interrupt flag at every step
      const gyro::cli::InterruptibleTaylorOptions interruptible(topt);
      if (marks)
        res = gyro::cli::integrate(gyro::marked_point_events(gyro), 0.0, x0, t_end, observer, interruptible);
      else
        res = gyro::cli::integrate(gyro, 0.0, x0, t_end, observer, interruptible);
    } else if (marks) {
      const auto model = gyro::marked_point_events(gyro);
      res = gyro::cli::integrate(gyro::cli::InterruptibleModel(model), 0.0, x0, t_end, observer, dopt);
    } else {
      res = gyro::cli::integrate(gyro::cli::InterruptibleModel(gyro), 0.0, x0, t_end, observer, dopt);
    }
  } catch (const gyro::cli::Interrupted&) {
    // stopped inside a step: the rows up to the last output are kept
    progress.finish();
    res.t = t_last;
    res.x = x_last;
    res.termination = gyro::Termination::observer_stop;
  } catch (const gyro::SolverError&) {
    progress.finish();
    csv.close();
    if (marks) marks->close();
    std::cerr << "gyro cardan: run stopped at t = " << t_last << " s; " << csv.rows() << " complete rows written\n";
    throw;
  }
  progress.finish();
  csv.close();
  if (marks) marks->close();

  const double A = gyro.nutation_frequency(par.Omega > 0 ? o.beta0 : o.beta0);
  gyro::cli::Summary s;
  s.add("model", "cardan gyro (seed 000, eqs. 1.1-1.2)");
  s.add("scenario", o.scenario);
  s.add("driver", o.driver == "auto" ? driver + " (auto: fastest for this model at this tolerance)" : driver);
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
  if (resumed) s.add("resumed at t [s]", resumed->t);
  if (!o.checkpoint.path.empty()) s.add("checkpoints written", checkpointer.written());
  s.add("wall time [s]", res.stats.wall_seconds);
  const bool stopped = res.termination != gyro::Termination::reached_end;
  std::cerr << (stopped ? "gyro cardan: interrupted at t = " + std::to_string(res.t) + " s\n" : "");
  return gyro::cli::finish_run("cardan", s, stopped, o.summary);
}

const bool registered = gyro::cli::register_command(
    {"cardan", "direct integration of the Cardan-suspended gyroscope on a rotating base (seed 000)",
     [](CLI::App& sub) -> gyro::cli::RunFn {
       auto o = std::make_shared<Options>();
       sub.add_option("--scenario", o->scenario, "named scenario: none or earth (Earth rate, 1000 rev/s, phi 60 deg)")
           ->check(CLI::IsMember({"none", "earth"}))
           ->capture_default_str();
       o->instrument.push_back(sub.add_option("--P", o->par.P, "(I0 + I1y)/I")->capture_default_str());
       o->instrument.push_back(sub.add_option("--Q", o->par.Q, "(I0 + I1z + I2z)/I")->capture_default_str());
       o->instrument.push_back(sub.add_option("--R", o->par.R, "(I0 + I1z - I1x)/I")->capture_default_str());
       o->instrument.push_back(sub.add_option("--S", o->par.S, "(I1z - I1y + I2x - I2y)/I")->capture_default_str());
       o->instrument.push_back(sub.add_option("--a", o->par.a, "imbalance m g lambda/(I Omega)")->capture_default_str());
       o->instrument.push_back(sub.add_option("--phi", o->par.phi, "phi [rad]")->capture_default_str());
       o->instrument.push_back(sub.add_option("--omega", o->par.omega, "base rate omega [rad/s] > 0")->capture_default_str());
       o->instrument.push_back(sub.add_option("--Omega", o->par.Omega, "rotor axial rate Omega [rad/s], != 0")->capture_default_str());
       sub.add_option("--alpha0", o->alpha0, "alpha(0) [rad]")->capture_default_str();
       sub.add_option("--beta0", o->beta0, "beta(0) [rad], |beta0| < pi/2")->capture_default_str();
       sub.add_option("--push", o->push,
                      "initial rates: compensating (chi = chi*) or released (chi = 0); default: compensating, "
                      "released with --driver averaged (the compensating push leaves no nutation to step over)");
       sub.add_option("--chi1", o->chi1, "alpha_dot(0)/omega (with --chi2, overrides --push)");
       sub.add_option("--chi2", o->chi2, "beta_dot(0)/omega");
       sub.add_option("--t-end", o->t_end, "end time [s] (default: one base revolution; earth: 600 s)");
       sub.add_option("--revolutions", o->revolutions, "end time in base revolutions 2 pi/omega");
       sub.add_option("--dt-out", o->dt_out, "output interval [s] (default: span/1000)");
       sub.add_option("--rtol", o->rtol, "relative tolerance")->capture_default_str();
       sub.add_option("--atol", o->atol, "absolute tolerance")->capture_default_str();
       sub.add_option("--driver", o->driver,
                      "auto (the fastest for the tolerance), taylor, dop853, cvode-adams, cvode-adams-fixed-point, "
                      "cvode-bdf, "
                      "arkode-fehlberg78, arkode-verner65, arkode-dp745, or averaged "
                      "(marked-point averaging, section 5)")
           ->capture_default_str();
       sub.add_option("--max-steps", o->max_steps, "step limit")->capture_default_str();
       sub.add_option("--macro", o->macro, "averaged: paper (Euler step over t1) or adaptive (error-controlled)")
           ->capture_default_str();
       sub.add_option("--t1-periods", o->t1_periods, "averaged, paper: extrapolation span in nutation periods")
           ->capture_default_str();
       sub.add_option("--micro-cycles", o->micro_cycles, "averaged: nutation cycles per micro-integration")
           ->capture_default_str();
       sub.add_option("--macro-tol", o->macro_tol, "averaged, adaptive: macro tolerance [rad]")->capture_default_str();
       sub.add_option("--micro-tol", o->micro_tol,
                      "averaged: rtol = atol of the micro-integrations (--rtol/--atol are the direct drivers')")
           ->capture_default_str();
       sub.add_option("--micro-driver", o->micro_driver,
                      "averaged: the micro-integrations' driver, dop853 or taylor (docs/averaging.md: which is faster)")
           ->capture_default_str();
       sub.add_option("--out", o->out, "trajectory CSV (- = stdout)")->capture_default_str();
       sub.add_option("--marks", o->marks, "marked points CSV: t,alpha,beta,kind,F (kind 1: min of F, 2: max)");
       sub.add_option("--summary", o->summary, "write the summary as JSON");
       gyro::cli::add_checkpoint_options(sub, o->checkpoint);
       sub.add_option("--curve", o->curve,
                      "write a traced curve instead of a run: kinematic (Phi = Phi0, with t), potential (F = F0 "
                      "with the schedule D = cos beta + mu p/2, with t) or energy (K = 0, no t); CSV "
                      "t,alpha,beta or alpha,beta; span --t-end (default: the return time T)");
       return [o] { return run(*o); };
     }});

}  // namespace
