// `gyro gyrocompass`: Floquet stability of the double-rotor gyrocompass in a circulation (seed 001), or with
// --t-end one trajectory of (2.1).
//
// Trajectory (--t-end T [--dt-out dt] [--x1-0 .. --x4-0]): x(0) = (x1-0, .., x4-0) integrated by DOP853 at
// --rtol/--atol, one CSV row t,x1,x2,x3,x4 at t = k dt (never accumulated) and at T; x = (V alpha, beta, gamma,
// 2 B sin(eps0) g delta/(P l)) of (1.3). gyro_gyrocompass.fmu (fmu/gyrocompass.cpp) takes the same parameters.
//
// Stability: one CSV row per parameter point:
//   omega,mu,a,b,abs_lambda_max,stable,lambda1_re,lambda1_im,...,lambda4_im,p,kind,criterion_41
//   [,a_paper,b_paper,a_corrected,b_corrected]      (--series: the O(mu^2) invariants, paper (3.3)-(3.4) vs corrected)
//   ,status,message
// kind: 0 stable, 1 real pair (parametric), 2 complex quadruplet (combination); criterion_41: the paper's
// insufficient test |Re lambda| < 1. status, message as `gyro sweep` writes them (cli/csv.hpp): ok and empty, or
// a failed grid point's row (its omega, mu and p, nan results) with the failure's text; the grid goes on.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "cli/csv.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/analysis/gyrocompass_series.hpp"
#include "gyro/analysis/resonance.hpp"
#include "gyro/models/earth.hpp"
#include "gyro/ode/dop853.hpp"

namespace {

struct Options {
  double g = 1, nu = 0.3, mu = 0.1, omega = 1;
  std::optional<double> p;
  std::optional<double> speed_kn, circulation_min, latitude_deg;
  double earth_radius = 6.371e6, gravity = 9.81;
  std::string earth = "sphere";  // wgs84: R and g from the ellipsoid at --latitude-deg (gyro/models/earth.hpp)
  bool earth_radius_given = false, gravity_given = false;
  std::string omega_range, mu_range, p_range;
  bool series = false, resonances = false;
  double rtol = 1e-12;
  // --t-end: one trajectory
  std::optional<double> t_end, dt_out, atol;
  std::optional<double> x0[4];
  unsigned threads = 0;
  std::string out = "-", summary;
};

/// --t-end: one trajectory of (2.1) at the base point `prm`.
int run_trajectory(const Options& o, const gyro::GyrocompassParams<double>& prm) {
  // a trajectory is one parameter point: the grid options (named as typed) belong to the stability mode
  std::string grid;
  if (!o.omega_range.empty())
    grid = "--omega-range " + o.omega_range;
  else if (!o.mu_range.empty())
    grid = "--mu-range " + o.mu_range;
  else if (!o.p_range.empty())
    grid = "--p-range " + o.p_range;
  else if (o.series)
    grid = "--series";
  else if (o.resonances)
    grid = "--resonances";
  if (!grid.empty())
    throw gyro::InvalidParameter(
        "t-end", "no grid option with a trajectory (--omega-range, --mu-range, --p-range, --series, --resonances)",
        grid);
  const double t_end = *o.t_end;
  gyro::detail::require_positive("t-end", t_end);
  const double dt_out = o.dt_out.value_or(t_end / 1000);
  gyro::detail::require_positive("dt-out", dt_out);
  const gyro::Gyrocompass<double> model(prm);
  constexpr double kDefaultX0[4] = {0, 0.01, 0.01, 0};  // both modes excited: beta(0) = gamma(0) = 0.01 rad
  gyro::Gyrocompass<double>::State x0;
  for (int i = 0; i < 4; ++i) {
    x0[i] = o.x0[i].value_or(kDefaultX0[i]);
    gyro::detail::require_finite("x" + std::to_string(i + 1) + "-0", x0[i]);
  }
  gyro::Dop853Options d;
  if (o.atol) gyro::cli::require_tolerance("atol", *o.atol, false);
  d.tolerances.rtol = o.rtol;
  d.tolerances.atol = o.atol.value_or(1e-14);
  d.tolerances.validate(4);
  d.output = gyro::OutputSchedule::uniform(dt_out);
  d.validate(4);  // every option before any output

  gyro::cli::CsvWriter csv(o.out, {"t", "x1", "x2", "x3", "x4"});
  gyro::cli::Progress progress(0, t_end);
  double t_last = 0;
  gyro::Gyrocompass<double>::State x_last = x0;
  gyro::SolveResult<double, 4> res{};
  try {
    // the right-hand side polls the interrupt flag: a run whose steps stall between outputs stops too
    res = gyro::integrate_dop853(
        gyro::cli::InterruptibleModel(model), 0.0, x0, t_end,
        [&](double t, const gyro::Gyrocompass<double>::State& x) {
          if (!x.allFinite())
            throw gyro::SolverError("the run", "a non-finite state", t, "the state is not finite at this output");
          csv.row({t, x[0], x[1], x[2], x[3]});
          t_last = t;
          x_last = x;
          progress.update(t);
          return !gyro::cli::interrupted();
        },
        d);
  } catch (const gyro::cli::Interrupted&) {
    res.t = t_last;
    res.x = x_last;
    res.termination = gyro::Termination::observer_stop;
  } catch (const gyro::SolverError&) {
    progress.finish();
    csv.close();
    std::cerr << "gyro gyrocompass: run stopped at t = " << t_last << " s; " << csv.rows()
              << " complete rows written\n";
    throw;
  }
  progress.finish();
  csv.close();
  gyro::cli::Summary s;
  s.add("model", "double-rotor gyrocompass in a circulation (seed 001, eq. 2.1), trajectory");
  s.add("g", prm.g);
  s.add("nu [rad/s]", prm.nu);
  s.add("p [rad/s]", prm.p);
  s.add("mu", prm.mu);
  s.add("omega [rad/s]", prm.omega);
  s.add("t_end [s]", res.t);
  for (int i = 0; i < 4; ++i) s.add("final x" + std::to_string(i + 1), res.x[i]);
  s.add("steps", res.stats.steps);
  s.add("rejected steps", res.stats.error_test_failures);
  s.add("rows written", csv.rows());
  const bool stopped = res.termination != gyro::Termination::reached_end;
  std::cerr << (stopped ? "gyro gyrocompass: interrupted at t = " + std::to_string(res.t) + " s\n" : "");
  return gyro::cli::finish_run("gyrocompass", s, stopped, o.summary);
}

int run_gyrocompass(const Options& o) {
  // the base point: nondimensional/SI (g, nu, p, mu, omega) or physical (speed, circulation, latitude)
  gyro::GyrocompassParams<double> base{o.g, o.nu, o.p.value_or(0.8), o.mu, o.omega};
  const bool physical = o.speed_kn || o.circulation_min || o.latitude_deg;
  if (physical) {
    if (!(o.speed_kn && o.circulation_min && o.latitude_deg))
      throw gyro::InvalidParameter("speed-kn", "--speed-kn, --circulation-min and --latitude-deg together",
                                   "only some of them");
    if (!o.p && o.p_range.empty())
      throw gyro::InvalidParameter("p", "--p [rad/s] (or --p-range) with the physical options", "none");
    gyro::GyrocompassPhysical ph;
    ph.speed_kn = *o.speed_kn;
    ph.circulation_min = *o.circulation_min;
    ph.latitude_deg = *o.latitude_deg;
    ph.p = o.p.value_or(1.0);
    ph.earth_radius = o.earth_radius;
    ph.gravity = o.gravity;
    if (o.earth == "wgs84") {
      // the Schuler tuning ν² = γ(φ)/√(MN) and the rate ratio μ = v/(√(MN) U cos φ) on the osculating sphere
      if (o.earth_radius_given || o.gravity_given)
        throw gyro::InvalidParameter(o.earth_radius_given ? "earth-radius" : "gravity",
                                     "no value with --earth wgs84 (the ellipsoid gives R and g at the latitude)",
                                     gyro::detail::format_value(o.earth_radius_given ? o.earth_radius : o.gravity));
      gyro::detail::require_finite("latitude-deg", ph.latitude_deg);
      const auto E = gyro::EarthParameters::wgs84();
      const double phi = ph.latitude_deg * std::numbers::pi / 180;
      ph.earth_radius = E.schuler_radius(phi);
      ph.gravity = E.normal_gravity(phi);
      ph.earth_rate = E.rotation_rate;
    }
    base = gyro::Gyrocompass<double>::params_of(ph);
  } else if (o.earth != "sphere") {
    throw gyro::InvalidParameter("earth", "sphere without the physical options (--speed-kn, --circulation-min, "
                                 "--latitude-deg)", "'" + o.earth + "'");
  }
  (void)gyro::Gyrocompass<double>(base);  // validates before anything is written
  gyro::cli::require_thread_count("threads", o.threads, 0);
  gyro::cli::require_tolerance("rtol", o.rtol);
  if (o.t_end) return run_trajectory(o, base);
  // the trajectory's own options, named as typed, mean nothing to the stability analysis
  const auto trajectory_only = [](const char* name, bool given) {
    if (given) throw gyro::InvalidParameter(name, "--t-end with it (it belongs to a trajectory)", "no --t-end");
  };
  trajectory_only("dt-out", o.dt_out.has_value());
  trajectory_only("atol", o.atol.has_value());
  for (int i = 0; i < 4; ++i)
    trajectory_only(i == 0 ? "x1-0" : i == 1 ? "x2-0" : i == 2 ? "x3-0" : "x4-0", o.x0[i].has_value());

  std::vector<double> omegas{base.omega}, mus{base.mu}, ps{base.p};
  const auto axis_values = [](const gyro::GridAxis& a) {
    std::vector<double> v;
    for (int i = 0; i < a.n; ++i) v.push_back(a[i]);
    return v;
  };
  std::optional<gyro::GridAxis> omega_axis, mu_axis, p_axis;
  if (!o.omega_range.empty()) omega_axis = gyro::parse_grid_axis("omega-range", o.omega_range);
  if (!o.mu_range.empty()) mu_axis = gyro::parse_grid_axis("mu-range", o.mu_range);
  if (!o.p_range.empty()) p_axis = gyro::parse_grid_axis("p-range", o.p_range);
  // the grid's points are held in memory (40 bytes each) before the integrations: bounded, and checked before
  // anything is allocated (a larger study is a `gyro sweep`, which holds nothing per point)
  {
    double total = 1;
    std::string named;
    for (const auto& [name, ax] : {std::pair{"omega-range", &omega_axis}, std::pair{"mu-range", &mu_axis},
                                   std::pair{"p-range", &p_axis}})
      if (*ax) total *= (*ax)->n, named += (named.empty() ? "" : " x ") + std::string(name);
    if (total > gyro::cli::kMaxGridPoints)
      throw gyro::InvalidParameter(named,
                                   "at most " + std::to_string(gyro::cli::kMaxGridPoints) +
                                       " grid points in all (held in memory; larger studies: gyro sweep)",
                                   gyro::detail::format_value(total) + " points");
  }
  if (omega_axis) omegas = axis_values(*omega_axis);
  if (mu_axis) mus = axis_values(*mu_axis);
  if (p_axis) ps = axis_values(*p_axis);
  if (omegas.front() <= 0)
    throw gyro::InvalidParameter("omega-range", "LO > 0", gyro::detail::format_value(omegas.front()));
  if (ps.front() <= 0) throw gyro::InvalidParameter("p-range", "LO > 0", gyro::detail::format_value(ps.front()));
  // the Floquet analysis integrates over the period 2 pi/omega: name the option it came from, not "period"
  if (const double w = *std::min_element(omegas.begin(), omegas.end()); !std::isfinite(2 * std::numbers::pi / w))
    throw gyro::InvalidParameter(!o.omega_range.empty() ? "omega-range" : physical ? "circulation-min" : "omega",
                                 "a circulation frequency whose period 2 pi/omega is finite",
                                 gyro::detail::format_value(w));

  std::vector<gyro::GyrocompassParams<double>> pts;
  for (double p : ps)
    for (double mu : mus)
      for (double w : omegas) {
        auto q = base;
        q.p = p, q.mu = mu, q.omega = w;
        pts.push_back(q);
      }
  // the Floquet integrations poll the interrupt flag (cli/run_control.hpp): Interrupted escapes the library
  gyro::BasicFloquetOptions<gyro::cli::InterruptibleDop853Options> fopt;
  gyro::cli::InterruptibleDop853Options d;
  d.tolerances.rtol = o.rtol;
  d.tolerances.atol = o.rtol * 1e-2;
  d.validate(16);
  fopt.driver = d;

  std::vector<std::string> cols{"omega", "mu", "a", "b", "abs_lambda_max", "stable"};
  for (int i = 1; i <= 4; ++i) {
    cols.push_back("lambda" + std::to_string(i) + "_re");
    cols.push_back("lambda" + std::to_string(i) + "_im");
  }
  for (const char* c : {"p", "kind", "criterion_41"}) cols.emplace_back(c);
  if (o.series)
    for (const char* c : {"a_paper", "b_paper", "a_corrected", "b_corrected"}) cols.emplace_back(c);
  const std::size_t numeric = cols.size();
  for (const char* c : {"status", "message"}) cols.emplace_back(c);
  gyro::cli::CsvWriter csv(o.out, cols);
  long unstable = 0, missed_by_41 = 0, failed = 0;
  // the grid in chunks of a few points per thread, streamed: rows reach the CSV as the grid goes, and an
  // interrupt stops it after the chunk in progress's integrations (each polls the flag)
  const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunk = 4 * static_cast<std::size_t>(threads);
  std::optional<gyro::StabilityPoint> first;  // the single point's result (nothing is kept per grid point)
  long done = 0;
  bool stopped = false;
  for (std::size_t k0 = 0; k0 < pts.size() && !stopped; k0 += chunk) {
    if (gyro::cli::interrupted()) {
      stopped = true;
      break;
    }
    const std::vector<gyro::GyrocompassParams<double>> sub(
        pts.begin() + static_cast<std::ptrdiff_t>(k0),
        pts.begin() + static_cast<std::ptrdiff_t>(std::min(pts.size(), k0 + chunk)));
    // a point that fails (a bad parameter, a solver failure) is a row saying so, and the grid goes on; the
    // single point's failure is the run's (exit 2 or 3)
    for (const auto& [r, error] : gyro::stability_outcomes(sub, o.threads, fopt)) {
      if (error) {
        try {
          std::rethrow_exception(error);
        } catch (const gyro::cli::Interrupted&) {
          stopped = true;
        } catch (...) {
          if (pts.size() == 1) throw;
        }
        if (stopped) break;
        std::vector<double> row(numeric, std::numeric_limits<double>::quiet_NaN());
        row[0] = r.params.omega, row[1] = r.params.mu, row[14] = r.params.p;
        const auto [status, message] = gyro::cli::failure_status(error);
        csv.row(row, std::vector<std::string>{status, message});
        ++failed;
        ++done;
        continue;
      }
      const bool st = r.stability == gyro::Stability::stable;
      unstable += !st;
      missed_by_41 += !st && r.criterion_41;
      std::vector<double> row{r.params.omega, r.params.mu,          r.invariants.a,
                              r.invariants.b, r.max_abs_multiplier, st ? 1.0 : 0.0};
      for (int i = 0; i < 4; ++i) row.push_back(r.multipliers[i].real()), row.push_back(r.multipliers[i].imag());
      row.push_back(r.params.p);
      row.push_back(double(static_cast<int>(r.stability)));
      row.push_back(r.criterion_41 ? 1.0 : 0.0);
      if (o.series) {
        const auto pa = gyro::gyrocompass_invariants_paper(r.params).at(r.params.mu);
        const auto co = gyro::gyrocompass_invariants_corrected(r.params).at(r.params.mu);
        row.insert(row.end(), {pa.a, pa.b, co.a, co.b});
      }
      csv.row(row, std::vector<std::string>{"ok", ""});
      if (!first) first = r;
      ++done;
    }
  }
  csv.close();

  gyro::cli::Summary s;
  s.add("model", "double-rotor gyrocompass in a circulation (seed 001, eq. 2.1)");
  s.add("g", base.g);
  s.add("nu [rad/s]", base.nu);
  s.add("points", done);
  if (done == 1 && pts.size() == 1) {
    s.add("p [rad/s]", base.p);
    s.add("mu", base.mu);
    s.add("omega [rad/s]", base.omega);
    s.add("max |lambda|", first->max_abs_multiplier);
    s.add("verdict", std::string(gyro::to_string(first->stability)));
    s.add("criterion (4.1) (insufficient)", first->criterion_41 ? "stable" : "unstable");
  }
  s.add("unstable points", unstable);
  s.add("unstable points that (4.1) calls stable", missed_by_41);
  if (failed > 0) {
    s.add("points_failed", "points failed (a row with its message)", failed);
    std::cerr << "gyro gyrocompass: " << failed << " of " << done
              << " points failed: their rows say why (status, message)\n";
  }

  if (o.resonances && !stopped) {
    // tongues along the scanned axis (omega-range, else p-range, else omega in [0.2, 3] x the base omega)
    const double xtol = 1e-10;
    std::vector<gyro::UnstableInterval> t;
    std::string axis = "omega";
    try {
      if (p_axis && !omega_axis) {
        axis = "p";
        t = gyro::tongues_in_p(base, *p_axis, xtol * base.omega, fopt);
      } else {
        const gyro::GridAxis ax = omega_axis ? *omega_axis : gyro::GridAxis{0.2 * base.omega, 3 * base.omega, 2000};
        t = gyro::tongues_in_omega(base, ax, xtol * base.omega, fopt);
        const auto cand = gyro::resonance_candidates(base.nu, base.p, ax.lo, ax.hi, 6);
        std::cerr << "gyro gyrocompass: candidate resonances in omega (theory: destabilises?):\n";
        for (const auto& c : cand)
          std::cerr << "  " << c.family << "  k=" << c.k << "  omega=" << c.omega << "  "
                    << (c.destabilises ? "yes, width O(" + c.order + ")" : "no") << "\n";
      }
      std::cerr << "gyro gyrocompass: instability tongues in " << axis << " (mu = " << base.mu << "):\n";
      for (const auto& x : t)
        std::cerr << "  [" << x.lo << ", " << x.hi << "]  width " << x.width() << "  " << gyro::to_string(x.kind)
                  << "  max|lambda| " << x.max_abs_multiplier << " at " << x.at << "\n";
      s.add("tongues found", long(t.size()));
    } catch (const gyro::cli::Interrupted&) {
      stopped = true;
    }
  }
  if (stopped)
    std::cerr << "gyro gyrocompass: interrupted after " << done << " of " << pts.size() << " points\n";
  // a completed grid's summary has no "status" (python/src/gyrocompass.cpp reproduces its keys); an
  // interrupted one says so
  if (stopped) s.add("status", "interrupted");
  gyro::cli::report_summary("gyrocompass", s, o.summary);
  return stopped ? gyro::cli::kExitInterrupted : gyro::cli::kExitOk;
}

const bool registered_gyrocompass = gyro::cli::register_command(
    {"gyrocompass", "Floquet stability of the double-rotor gyrocompass in a circulation (seed 001), or a trajectory",
     [](CLI::App& sub) -> gyro::cli::RunFn {
       auto o = std::make_shared<Options>();
       auto* g = sub.add_option("--g", o->g, "g [m/s^2] (g = nu^2 R), or 1 for nondimensional")->capture_default_str();
       auto* nu = sub.add_option("--nu", o->nu, "Schuler frequency nu [rad/s]")->capture_default_str();
       auto* p = sub.add_option("--p", o->p, "compass frequency p [rad/s] (default 0.8; required with the physical options)");
       auto* mu = sub.add_option("--mu", o->mu, "circulation parameter mu = v/(R U cos phi)")->capture_default_str();
       auto* omega = sub.add_option("--omega", o->omega, "circulation frequency omega = 2 pi/T_c [rad/s]")->capture_default_str();
       auto* speed = sub.add_option("--speed-kn", o->speed_kn, "ship speed [kn] (physical: sets mu, omega, nu; with the next two)");
       auto* circulation = sub.add_option("--circulation-min", o->circulation_min, "circulation period T_c [min]");
       auto* latitude = sub.add_option("--latitude-deg", o->latitude_deg, "latitude [deg], |phi| < 90");
       auto* radius = sub.add_option("--earth-radius", o->earth_radius, "R [m] (physical options)")->capture_default_str();
       auto* gravity = sub.add_option("--gravity", o->gravity, "g [m/s^2] (physical options)")->capture_default_str();
       sub.add_option("--earth", o->earth,
                      "sphere (R, g as given) or wgs84: R = sqrt(M N) and Somigliana's g at --latitude-deg "
                      "(physical options)")
           ->check(CLI::IsMember({"sphere", "wgs84"}))
           ->capture_default_str();
       sub.add_option("--omega-range", o->omega_range, "grid in omega: LO:HI:N")->excludes(omega);
       sub.add_option("--mu-range", o->mu_range, "grid in mu: LO:HI:N")->excludes(mu);
       sub.add_option("--p-range", o->p_range, "grid in p: LO:HI:N")->excludes(p);
       // the physical options set mu, omega, nu and g: given both, one would be dropped silently
       for (CLI::Option* physical : {speed, circulation, latitude}) physical->excludes(mu)->excludes(omega)->excludes(nu)->excludes(g);
       sub.add_flag("--series", o->series, "add the O(mu^2) invariants: paper (3.3)-(3.4) and corrected");
       sub.add_flag("--resonances", o->resonances, "list the instability tongues found (stderr)");
       sub.add_option("--rtol", o->rtol, "DOP853 relative tolerance (of the fundamental matrix, or the trajectory)")
           ->capture_default_str();
       sub.add_option("--t-end", o->t_end,
                      "trajectory mode: integrate x' = A(t) x from t = 0 to t-end [s] "
                      "(CSV t,x1,x2,x3,x4; no grid options)");
       sub.add_option("--dt-out", o->dt_out, "trajectory: output interval [s] (default: t-end/1000)");
       sub.add_option("--x1-0", o->x0[0], "trajectory: x1(0) = V alpha(0) [m/s] (default 0)");
       sub.add_option("--x2-0", o->x0[1], "trajectory: x2(0) = beta(0) [rad] (default 0.01)");
       sub.add_option("--x3-0", o->x0[2], "trajectory: x3(0) = gamma(0) [rad] (default 0.01)");
       sub.add_option("--x4-0", o->x0[3], "trajectory: x4(0) = 2 B sin(eps0) g delta(0)/(P l) [m/s] (default 0)");
       sub.add_option("--atol", o->atol, "trajectory: DOP853 absolute tolerance (default 1e-14; --rtol is shared)");
       sub.add_option("--threads", o->threads, "threads for grids (0: all cores)")->capture_default_str();
       sub.add_option("--out", o->out, "CSV output (- = stdout)")->capture_default_str();
       sub.add_option("--summary", o->summary, "write the summary as JSON");
       return [o, radius, gravity] {
         o->earth_radius_given = radius->count() > 0;
         o->gravity_given = gravity->count() > 0;
         return run_gyrocompass(*o);
       };
     }});

}  // namespace
