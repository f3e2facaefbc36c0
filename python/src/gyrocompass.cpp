// gyro.gyrocompass(...) and gyro.Gyrocompass: the double-rotor gyrocompass in a circulation (Vasilenko &
// Yanishevsky 1968, seed 001) as `gyro gyrocompass` runs it (apps/commands/gyrocompass.cpp): with t_end one
// trajectory of (2.1); without it, Floquet stability at the base point or on a grid. The same options, defaults,
// validation, library calls, columns and summary keys; Ctrl-C stops a Floquet grid too. Not bound yet: --resonances.
// Also gyro.floquet on one model: the monodromy, multipliers, invariants and verdict (analysis/floquet.hpp).

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string_view.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/analysis/gyrocompass_series.hpp"
#include "gyro/analysis/resonance.hpp"
#include "gyro/models/gyrocompass.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::py {
namespace {

using Model = Gyrocompass<double>;

struct GyrocompassOptions {
  double g, nu, mu, omega;
  std::optional<double> p, speed_kn, circulation_min, latitude_deg;
  double earth_radius, gravity;
  std::string omega_range, mu_range, p_range;
  bool series, resonances;
  double rtol;
  std::optional<double> t_end, dt_out, atol;
  std::optional<double> x0[4];
  unsigned threads;
};

/// DOP853 options for the Floquet grid's worker threads, which cannot check for signals themselves (only the
/// main thread runs Python's handlers): `integrate` with them (found by argument-dependent lookup from the
/// library's generic call in floquet.hpp) runs integrate_dop853 unchanged on Flagged(model), which throws
/// Interrupted at its next right-hand side once the caller set `stop`. The same arithmetic, bit for bit.
struct FlaggedDop853Options : Dop853Options {
  const std::atomic<bool>* stop = nullptr;
};

struct StopPoll {
  const std::atomic<bool>* stop;
  void operator()() const {
    if (stop->load(std::memory_order_relaxed)) throw Interrupted{};
  }
};
template <OdeModel M>
class Flagged : public PolledModel<M, StopPoll> {
 public:
  Flagged(const M& model, const std::atomic<bool>* stop) : PolledModel<M, StopPoll>(model, StopPoll{stop}) {}
};

template <OdeModel M, class Observer>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const FlaggedDop853Options& opt) {
  if (opt.stop->load()) throw Interrupted{};
  return integrate_dop853(Flagged<M>(model, opt.stop), t0, x0, t_end, std::forward<Observer>(observer),
                          static_cast<const Dop853Options&>(opt));
}

/// stability_points on a thread of its own, while this (the calling) thread checks for Ctrl-C every 0.1 s with
/// the GIL; a signal stops the workers at their next right-hand side and raises the Python exception.
std::vector<StabilityPoint> stability_points_polled(const std::vector<GyrocompassParams<double>>& pts,
                                                    unsigned threads, const Dop853Options& driver) {
  std::atomic<bool> stop{false};
  BasicFloquetOptions<FlaggedDop853Options> fopt;
  fopt.driver = FlaggedDop853Options{driver, &stop};
  bool interrupted = false;
  std::vector<StabilityPoint> results;
  std::exception_ptr error;
  {
    nb::gil_scoped_release release;
    auto done = std::async(std::launch::async, [&] { return stability_points(pts, threads, fopt); });
    while (done.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      if (interrupted) continue;
      nb::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) interrupted = true, stop = true;
    }
    try {
      results = done.get();
    } catch (...) {
      error = std::current_exception();
    }
  }
  if (interrupted) throw nb::python_error();
  if (error) std::rethrow_exception(error);
  return results;
}

using Floquet = FloquetResult<double, 4>;

/// Floquet analysis of one gyrocompass point, DOP853 at rtol (atol rtol/100, as `gyro gyrocompass`), the GIL
/// released. With the grid's driver options (the same instantiation; a point takes milliseconds, so its flag is
/// never raised).
Floquet floquet_of(const Model& model, double rtol, bool half_period) {
  require_tolerance("rtol", rtol);
  const std::atomic<bool> never{false};
  BasicFloquetOptions<FlaggedDop853Options> opt;
  opt.driver.tolerances.rtol = rtol;
  opt.driver.tolerances.atol = rtol * 1e-2;
  opt.driver.stop = &never;
  opt.use_half_period_symmetry = half_period;
  return run_released([&] { return floquet(model, opt); });
}


Result trajectory(const GyrocompassOptions& o, const GyrocompassParams<double>& prm) {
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
    throw InvalidParameter(
        "t-end", "no grid option with a trajectory (--omega-range, --mu-range, --p-range, --series, --resonances)",
        grid);
  const double t_end = *o.t_end;
  detail::require_positive("t-end", t_end);
  const double dt_out = o.dt_out.value_or(t_end / 1000);
  detail::require_positive("dt-out", dt_out);
  const Model model(prm);
  constexpr double kDefaultX0[4] = {0, 0.01, 0.01, 0};
  Model::State x0;
  for (int i = 0; i < 4; ++i) {
    x0[i] = o.x0[i].value_or(kDefaultX0[i]);
    detail::require_finite(std::string{'x', char('1' + i)} + "-0", x0[i]);
  }
  Dop853Options d;
  if (o.atol) require_tolerance("atol", *o.atol, false);
  d.tolerances.rtol = o.rtol;
  d.tolerances.atol = o.atol.value_or(1e-14);
  d.tolerances.validate(4);
  d.output = OutputSchedule::uniform(dt_out);
  d.validate(4);

  Columns csv({"t", "x1", "x2", "x3", "x4"});
  SignalPoll poll;
  const Polled<Model> polled(model, poll);
  const auto res = run_released([&] {
    return integrate_dop853(
        polled, 0.0, x0, t_end,
        [&](double t, const Model::State& x) {
          require_finite_state(t, x, "the state is not finite at this output");
          csv.row({t, x[0], x[1], x[2], x[3]});
          poll.poll();
          return true;
        },
        d);
  });
  Summary s;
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
  s.add("status", "completed");
  return Result{csv.to_dict(), s.to_dict()};
}

Result gyrocompass(const GyrocompassOptions& o) {
  GyrocompassParams<double> base{o.g, o.nu, o.p.value_or(0.8), o.mu, o.omega};
  const bool physical = o.speed_kn || o.circulation_min || o.latitude_deg;
  if (physical) {
    if (!(o.speed_kn && o.circulation_min && o.latitude_deg))
      throw InvalidParameter("speed-kn", "--speed-kn, --circulation-min and --latitude-deg together",
                             "only some of them");
    if (!o.p && o.p_range.empty())
      throw InvalidParameter("p", "--p [rad/s] (or --p-range) with the physical options", "none");
    GyrocompassPhysical ph;
    ph.speed_kn = *o.speed_kn;
    ph.circulation_min = *o.circulation_min;
    ph.latitude_deg = *o.latitude_deg;
    ph.p = o.p.value_or(1.0);
    ph.earth_radius = o.earth_radius;
    ph.gravity = o.gravity;
    base = Model::params_of(ph);
  }
  (void)Model(base);  // validates
  require_tolerance("rtol", o.rtol);
  if (o.t_end) return trajectory(o, base);
  const auto trajectory_only = [](const char* name, bool given) {
    if (given) throw InvalidParameter(name, "--t-end with it (it belongs to a trajectory)", "no --t-end");
  };
  trajectory_only("dt-out", o.dt_out.has_value());
  trajectory_only("atol", o.atol.has_value());
  for (int i = 0; i < 4; ++i)
    trajectory_only(i == 0 ? "x1-0" : i == 1 ? "x2-0" : i == 2 ? "x3-0" : "x4-0", o.x0[i].has_value());
  if (o.resonances)
    throw InvalidParameter("resonances", "no --resonances in the Python package yet (use the CLI)", "True");

  std::vector<double> omegas{base.omega}, mus{base.mu}, ps{base.p};
  const auto axis_values = [](const GridAxis& a) {
    std::vector<double> v;
    for (int i = 0; i < a.n; ++i) v.push_back(a[i]);
    return v;
  };
  if (!o.omega_range.empty()) omegas = axis_values(parse_grid_axis("omega-range", o.omega_range));
  if (!o.mu_range.empty()) mus = axis_values(parse_grid_axis("mu-range", o.mu_range));
  if (!o.p_range.empty()) ps = axis_values(parse_grid_axis("p-range", o.p_range));
  if (omegas.front() <= 0) throw InvalidParameter("omega-range", "LO > 0", detail::format_value(omegas.front()));
  if (ps.front() <= 0) throw InvalidParameter("p-range", "LO > 0", detail::format_value(ps.front()));
  if (const double w = *std::min_element(omegas.begin(), omegas.end()); !std::isfinite(2 * std::numbers::pi / w))
    throw InvalidParameter(!o.omega_range.empty() ? "omega-range" : physical ? "circulation-min" : "omega",
                           "a circulation frequency whose period 2 pi/omega is finite", detail::format_value(w));

  std::vector<GyrocompassParams<double>> pts;
  for (double p : ps)
    for (double mu : mus)
      for (double w : omegas) {
        auto q = base;
        q.p = p, q.mu = mu, q.omega = w;
        pts.push_back(q);
      }
  Dop853Options d;
  d.tolerances.rtol = o.rtol;
  d.tolerances.atol = o.rtol * 1e-2;
  d.validate(16);
  const auto results = stability_points_polled(pts, o.threads, d);

  std::vector<std::string> cols{"omega", "mu", "a", "b", "abs_lambda_max", "stable"};
  for (int i = 1; i <= 4; ++i) {
    cols.push_back("lambda" + std::to_string(i) + "_re");
    cols.push_back("lambda" + std::to_string(i) + "_im");
  }
  for (const char* c : {"p", "kind", "criterion_41"}) cols.emplace_back(c);
  if (o.series)
    for (const char* c : {"a_paper", "b_paper", "a_corrected", "b_corrected"}) cols.emplace_back(c);
  Columns csv(cols);
  long unstable = 0, missed_by_41 = 0;
  for (const auto& r : results) {
    const bool st = r.stability == Stability::stable;
    unstable += !st;
    missed_by_41 += !st && r.criterion_41;
    std::vector<double> row{r.params.omega, r.params.mu,          r.invariants.a,
                            r.invariants.b, r.max_abs_multiplier, st ? 1.0 : 0.0};
    for (int i = 0; i < 4; ++i) row.push_back(r.multipliers[i].real()), row.push_back(r.multipliers[i].imag());
    row.push_back(r.params.p);
    row.push_back(double(static_cast<int>(r.stability)));
    row.push_back(r.criterion_41 ? 1.0 : 0.0);
    if (o.series) {
      const auto pa = gyrocompass_invariants_paper(r.params).at(r.params.mu);
      const auto co = gyrocompass_invariants_corrected(r.params).at(r.params.mu);
      row.insert(row.end(), {pa.a, pa.b, co.a, co.b});
    }
    csv.row(row);
  }
  Summary s;
  s.add("model", "double-rotor gyrocompass in a circulation (seed 001, eq. 2.1)");
  s.add("g", base.g);
  s.add("nu [rad/s]", base.nu);
  s.add("points", long(results.size()));
  if (results.size() == 1) {
    s.add("p [rad/s]", base.p);
    s.add("mu", base.mu);
    s.add("omega [rad/s]", base.omega);
    s.add("max |lambda|", results[0].max_abs_multiplier);
    s.add("verdict", std::string(to_string(results[0].stability)));
    s.add("criterion (4.1) (insufficient)", results[0].criterion_41 ? "stable" : "unstable");
  }
  s.add("unstable points", unstable);
  s.add("unstable points that (4.1) calls stable", missed_by_41);
  return Result{csv.to_dict(), s.to_dict()};
}

constexpr const char* kGyrocompassDoc = R"(The double-rotor gyrocompass in a circulation (seed 001), as `gyro gyrocompass`.

With t_end: one trajectory of x' = A(t) x (2.1), x = (V alpha [m/s], beta [rad], gamma [rad],
2 B sin(eps0) g delta/(P l) [m/s]) from x(0) = (x1_0, x2_0, x3_0, x4_0) (default (0, 0.01, 0.01, 0)), DOP853 at
rtol/atol (atol default 1e-14), rows at t = k dt_out (default t_end/1000) and t_end: .columns t, x1..x4.
Without t_end: Floquet stability at the base point, or on the grids omega_range/mu_range/p_range ('LO:HI:N'):
.columns omega, mu, a, b, abs_lambda_max, stable, lambda1_re .. lambda4_im, p, kind, criterion_41
[, a_paper, b_paper, a_corrected, b_corrected with series=True].

Keyword arguments are the CLI's long options with '-' -> '_' and the same defaults:
  g [m/s^2] (1: nondimensional), nu [rad/s], p [rad/s] (default 0.8), mu [-], omega [rad/s]
  speed_kn, circulation_min, latitude_deg: the physical description (all three, with p), earth_radius [m],
  gravity [m/s^2];  rtol;  threads (grids; 0: all cores).)";

}  // namespace

void bind_gyrocompass(nb::module_& m) {
  using namespace nb::literals;
  m.def(
      "gyrocompass",
      [](double g, double nu, std::optional<double> p, double mu, double omega, std::optional<double> speed_kn,
         std::optional<double> circulation_min, std::optional<double> latitude_deg, double earth_radius,
         double gravity, const std::string& omega_range, const std::string& mu_range, const std::string& p_range,
         bool series, bool resonances, double rtol, std::optional<double> t_end, std::optional<double> dt_out,
         std::optional<double> x1_0, std::optional<double> x2_0, std::optional<double> x3_0,
         std::optional<double> x4_0, std::optional<double> atol, unsigned threads) {
        GyrocompassOptions o{g,           nu,         mu,      omega,      p,    speed_kn, circulation_min,
                             latitude_deg, earth_radius, gravity, omega_range, mu_range, p_range, series,
                             resonances,   rtol,       t_end,   dt_out,     atol, {x1_0, x2_0, x3_0, x4_0},
                             threads};
        return gyrocompass(o);
      },
      nb::kw_only(), "g"_a = 1.0, "nu"_a = 0.3, "p"_a = nb::none(), "mu"_a = 0.1, "omega"_a = 1.0,
      "speed_kn"_a = nb::none(), "circulation_min"_a = nb::none(), "latitude_deg"_a = nb::none(),
      "earth_radius"_a = 6.371e6, "gravity"_a = 9.81, "omega_range"_a = "", "mu_range"_a = "", "p_range"_a = "",
      "series"_a = false, "resonances"_a = false, "rtol"_a = 1e-12, "t_end"_a = nb::none(), "dt_out"_a = nb::none(),
      "x1_0"_a = nb::none(), "x2_0"_a = nb::none(), "x3_0"_a = nb::none(), "x4_0"_a = nb::none(),
      "atol"_a = nb::none(), "threads"_a = 0u, kGyrocompassDoc);

  using P = GyrocompassParams<double>;
  nb::class_<P>(m, "GyrocompassParams", "Parameters of (2.1): g [m/s^2], nu [rad/s], p [rad/s], mu [-], omega [rad/s]")
      .def(
          "__init__",
          [](P* q, double g, double nu, double p, double mu, double omega) { new (q) P{g, nu, p, mu, omega}; },
          nb::kw_only(), "g"_a = 1.0, "nu"_a = 0.3, "p"_a = 0.8, "mu"_a = 0.1, "omega"_a = 1.0)
      .def_rw("g", &P::g, "gravity [m/s^2], g = nu^2 R (1: nondimensional)")
      .def_rw("nu", &P::nu, "Schuler frequency [rad/s]")
      .def_rw("p", &P::p, "compass frequency [rad/s]")
      .def_rw("mu", &P::mu, "circulation parameter v/(R U cos phi) [-]")
      .def_rw("omega", &P::omega, "circulation frequency 2 pi/T_c [rad/s]");

  nb::class_<Model>(m, "Gyrocompass", "The model (2.1): x' = A(t) x, A(t) = A0 + mu omega sin(omega t) K")
      .def(nb::init<const P&>(), "params"_a, "raises ValueError for bad parameters")
      .def_prop_ro("params", &Model::params)
      .def_prop_ro("A0", [](const Model& g) -> Eigen::Matrix4d { return g.A0(); }, "A0 [1/s]")
      .def_prop_ro("K", [](const Model& g) -> Eigen::Matrix4d { return g.K(); }, "K [-]")
      .def("A", [](const Model& g, double t) -> Eigen::Matrix4d { return g.A(t); }, "t"_a, "A(t) [1/s] at t [s]")
      .def("period", &Model::period, "T = 2 pi/omega [s]")
      .def(
          "rhs",
          [](const Model& g, double t, const Model::State& x) {
            Model::State dx;
            g.rhs(t, x, dx);
            return dx;
          },
          "t"_a, "x"_a, "dx/dt = A(t) x");

  // ------------------------------------------------------------------ Floquet (Vasilenko & Yanishevsky 1968)
  nb::class_<Floquet>(m, "FloquetResult", "The Floquet analysis of x' = A(t) x over one period")
      .def_ro("period", &Floquet::period, "T = 2 pi/omega [s]")
      .def_prop_ro("W", [](const Floquet& f) -> Eigen::Matrix4d { return f.W; }, "the monodromy matrix X(T) [-]")
      .def_prop_ro("multipliers", [](const Floquet& f) -> Eigen::Vector4cd { return f.multipliers; },
                   "the multipliers lambda (eigenvalues of W), by decreasing |lambda|")
      .def_prop_ro("exponents", [](const Floquet& f) -> Eigen::Vector4cd { return f.exponents; },
                   "log(lambda)/T [1/s]")
      .def_ro("max_abs_multiplier", &Floquet::max_abs_multiplier, "max |lambda|")
      .def_prop_ro("stability", [](const Floquet& f) { return std::string(to_string(f.stability)); },
                   "the verdict: 'stable', 'unstable (real pair: parametric)' or 'unstable (complex quadruplet: "
                   "combination)'")
      .def_prop_ro("stable", [](const Floquet& f) { return f.stability == Stability::stable; })
      .def_ro("criterion_41", &Floquet::criterion_41, "the paper's (4.1) |Re lambda| < 1 (insufficient)")
      .def_prop_ro("a", [](const Floquet& f) { return f.invariants.a; }, "a = tr W/2 (3.2)")
      .def_prop_ro("b", [](const Floquet& f) { return f.invariants.b; }, "b = (tr^2 W - tr W^2)/4 (3.2)")
      .def_ro("liouville_residual", &Floquet::liouville_residual, "|det W/exp(int tr A) - 1|")
      .def_ro("palindromy_residual", &Floquet::palindromy_residual, "max |c_k - c_(4-k)| of det(lambda E - W)")
      .def_ro("symplecticity_residual", &Floquet::symplecticity_residual, "||W^T J W - J||/||J||");
  m.def("floquet", &floquet_of, "model"_a, nb::kw_only(), "rtol"_a = 1e-12, "half_period"_a = true,
        "Floquet analysis of a Gyrocompass: the monodromy W (from W = (S X(T/2))^2 with half_period), multipliers, "
        "invariants a, b and the verdict from u = lambda + 1/lambda; DOP853 at rtol (atol rtol/100)");
  m.def(
      "palindromic_invariants",
      [](const Eigen::Matrix4d& W) {
        const auto inv = palindromic_invariants(W);
        return nb::make_tuple(inv.a, inv.b);
      },
      "W"_a, "(a, b) = (tr W/2, (tr^2 W - tr W^2)/4) of a 4x4 monodromy (3.2)");
}

}  // namespace gyro::py
