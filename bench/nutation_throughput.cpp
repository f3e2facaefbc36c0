// Benchmark (issue 7): nutation throughput of the Cardan gyro (1.1)-(1.2), gyro's drivers against the peers a
// user would pick, each tuned to the same end error against a long-double reference, timed interleaved in one
// process.
//
//   nutation_throughput [--cycles N] [--reps R] [--csv FILE] [--scaling] [--long] [--no-check]
//
// Problem: P=1.2, Q=1.5, R=1.1, S=0.2, a=0, phi=0.5, omega=1, Omega=1e4, alpha0=0.3, beta0=0.2, zero rates;
// one cycle = 2 pi / A with A = Omega cos(beta0) / sqrt(P f(beta0)); N = 2e4 cycles by default.
// End error = max-norm of the final state minus the reference (DOP853 in long double, rtol 1.1e-18: gyro's
// smallest admissible tolerance, 10 long double epsilons).
//
// Methods: gyro dop853, gyro cvode (Adams, Newton), gyro cvode long_run, gyro arkode (Fehlberg 13(7)8, default
// and long_run); plain
// CVODE (Adams, Newton, dense linear solver, CVode(t_end, CV_NORMAL)) through its C API; Boost.Odeint
// runge_kutta_fehlberg78 in a controlled stepper with integrate_adaptive. Each is tuned by a search over rtol
// (atol = rtol) to the loosest tolerance meeting the target end error (1e-6, 1e-9); a method that cannot
// meet a target is reported at its best error ("floor").
//
// Exit status 1 when one of issue 7's acceptance figures is missed (unless --no-check).

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"

namespace {

using Model = gyro::CardanGyro<double>;
using State = Model::State;

struct Run {
  State x;
  long steps = 0;
  long rhs = 0;
  double seconds = 0;
};

struct Method {
  std::string name;
  std::function<Run(double rtol, double t_end)> run;
};

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// ---------- plain CVODE, the way its examples do it ----------
int plain_rhs(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* m = static_cast<const Model*>(user_data);
  const State x(NV_Ith_S(y, 0), NV_Ith_S(y, 1), NV_Ith_S(y, 2), NV_Ith_S(y, 3));
  State dx;
  m->rhs(t, x, dx);
  for (int i = 0; i < 4; ++i) NV_Ith_S(ydot, i) = dx[i];
  return 0;
}

void check_flag(int flag, const char* call) {
  if (flag < 0) {
    std::fprintf(stderr, "plain CVODE: %s failed with %d\n", call, flag);
    std::exit(2);
  }
}

Run plain_cvode(const Model& m, const State& x0, double rtol, double t_end) {
  const double t_start = now_seconds();
  SUNContext ctx = nullptr;
  check_flag(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(4, ctx);
  for (int i = 0; i < 4; ++i) NV_Ith_S(y, i) = x0[i];
  void* cv = CVodeCreate(CV_ADAMS, ctx);
  check_flag(CVodeInit(cv, plain_rhs, 0.0, y), "CVodeInit");
  check_flag(CVodeSetUserData(cv, const_cast<Model*>(&m)), "CVodeSetUserData");
  check_flag(CVodeSStolerances(cv, rtol, rtol), "CVodeSStolerances");
  SUNMatrix A = SUNDenseMatrix(4, 4, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  check_flag(CVodeSetLinearSolver(cv, LS, A), "CVodeSetLinearSolver");
  check_flag(CVodeSetMaxNumSteps(cv, 2'000'000'000L), "CVodeSetMaxNumSteps");
  double t = 0;
  check_flag(CVode(cv, t_end, y, &t, CV_NORMAL), "CVode");
  Run r;
  for (int i = 0; i < 4; ++i) r.x[i] = NV_Ith_S(y, i);
  long nfe = 0, nfels = 0;
  CVodeGetNumSteps(cv, &r.steps);
  CVodeGetNumRhsEvals(cv, &nfe);
  CVodeGetNumLinRhsEvals(cv, &nfels);
  r.rhs = nfe + nfels;
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  CVodeFree(&cv);
  SUNContext_Free(&ctx);
  r.seconds = now_seconds() - t_start;
  return r;
}

// ---------- Boost.Odeint rkf78 ----------
// GCC 12 flags odeint's stepper copy (its scratch arrays are copied before first use) as -Wuninitialized;
// that is odeint's code, harmless here, and silenced for this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
Run boost_rkf78(const Model& m, const State& x0, double rtol, double t_end) {
  namespace odeint = boost::numeric::odeint;
  using state_type = std::array<double, 4>;
  const double t_start = now_seconds();
  long rhs = 0;
  const auto sys = [&](const state_type& x, state_type& dxdt, double t) {
    const State xv(x[0], x[1], x[2], x[3]);
    State dx;
    m.rhs(t, xv, dx);
    for (int i = 0; i < 4; ++i) dxdt[static_cast<std::size_t>(i)] = dx[i];
    ++rhs;
  };
  state_type x{x0[0], x0[1], x0[2], x0[3]};
  // what make_controlled(rtol, rtol, runge_kutta_fehlberg78<state_type>()) builds, without copying the
  // uninitialised temporary stepper (GCC 12 -Wuninitialized)
  using checker = odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations>;
  odeint::controlled_runge_kutta<odeint::runge_kutta_fehlberg78<state_type>> stepper{checker(rtol, rtol)};
  const std::size_t steps = odeint::integrate_adaptive(stepper, sys, x, 0.0, t_end, 1e-6);
  Run r;
  r.x = State(x[0], x[1], x[2], x[3]);
  r.steps = static_cast<long>(steps);
  r.rhs = rhs;
  r.seconds = now_seconds() - t_start;
  return r;
}

#pragma GCC diagnostic pop

template <class Result>
Run from_result(const Result& res) {
  return Run{res.x, res.stats.steps, res.stats.rhs_evals, res.stats.wall_seconds};
}

/// ns per RHS evaluation at full throughput: independent evaluations over 256 nearby states, so the
/// figure is the least an integrator can pay per RHS (the floor is then an upper bound on cycles/s).
double rhs_cost_ns(const Model& m, const State& x0, long rounds) {
  std::vector<State> xs(256);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double d = 1e-3 * static_cast<double>(i);
    xs[i] = x0 + State(d, -d, 10 * d, -10 * d);
  }
  double best = 1e30, checksum = 0;
  for (int rep = 0; rep < 3; ++rep) {
    const double t0 = now_seconds();
    State dx, acc = State::Zero();
    for (long r = 0; r < rounds; ++r)
      for (const auto& x : xs) {
        m.rhs(0.0, x, dx);
        acc += dx;
      }
    best = std::min(best, (now_seconds() - t0) / static_cast<double>(rounds * static_cast<long>(xs.size())) * 1e9);
    checksum += acc.sum();
  }
  if (!std::isfinite(checksum)) std::printf("(non-finite RHS checksum)\n");
  return best;
}

struct Tuned {
  double rtol = 0;
  double error = 0;
  bool met = false;
};

/// The loosest rtol (decades down from `start`, then four bisections in log rtol, i.e. to a factor 10^(1/16))
/// with end error <= target.
Tuned tune(const Method& m, double target, double t_end, const State& ref, double start) {
  const auto err = [&](double rtol) {
    const Run r = m.run(rtol, t_end);
    return (r.x - ref).lpNorm<Eigen::Infinity>();
  };
  Tuned best{start, 1e300, false};
  double fail = 0, pass = 0;
  for (double rtol = start; rtol >= 0.99e-14; rtol /= 10) {
    const double e = err(rtol);
    if (e < best.error) best = {rtol, e, false};
    if (e <= target) {
      pass = rtol;
      best = {rtol, e, true};
      break;
    }
    fail = rtol;
  }
  if (pass == 0) return best;  // a floor: the best error reached
  if (fail > 0) {
    for (int i = 0; i < 4; ++i) {
      const double mid = std::sqrt(fail * pass);
      const double e = err(mid);
      if (e <= target) {
        pass = mid;
        best = {mid, e, true};
      } else {
        fail = mid;
      }
    }
  }
  return best;
}

struct Row {
  std::string method;
  double target = 0, rtol = 0;
  bool met = false;
  double steps_per_cycle = 0, rhs_per_cycle = 0, cycles_per_s = 0, error = 0, drift = 0;
};

}  // namespace

int main(int argc, char** argv) {
  double cycles = 2e4;
  int reps = 3;
  std::string csv = "nutation_throughput.csv";
  bool scaling = false, long_scaling = false, check = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cycles" && i + 1 < argc)
      cycles = std::atof(argv[++i]);
    else if (a == "--reps" && i + 1 < argc)
      reps = std::atoi(argv[++i]);
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else if (a == "--scaling")
      scaling = true;
    else if (a == "--long")
      scaling = long_scaling = true;
    else if (a == "--no-check")
      check = false;
    else {
      std::fprintf(stderr, "usage: %s [--cycles N] [--reps R] [--csv FILE] [--scaling] [--long] [--no-check]\n",
                   argv[0]);
      return 2;
    }
  }

  gyro::CardanParameters p;  // P=1.2, Q=1.5, R=1.1, S=0.2, a=0, phi=0.5, omega=1, Omega=1e4
  const Model model(p);
  const State x0 = gyro::CardanInitial::released(0.3, 0.2).state(model);
  const double A = model.nutation_frequency(0.2);
  const double cycle = 2 * M_PI / A;
  const double t_end = cycles * cycle;
  std::printf("Cardan gyro, Omega = %g, A = %.6f rad/s, one cycle = %.6e s, %.0f cycles, t_end = %.6f s\n", p.Omega, A,
              cycle, cycles, t_end);

  // reference: DOP853 in long double at its tightest admissible tolerance
  const double t_ref = now_seconds();
  const gyro::CardanGyro<long double> model_l(p);
  gyro::Dop853Options ref_opt;
  ref_opt.tolerances.rtol = 1.1e-18;
  ref_opt.tolerances.atol = 1.1e-18;
  const auto ref_l = gyro::integrate_dop853(model_l, 0.0L, x0.cast<long double>().eval(),
                                            static_cast<long double>(t_end), gyro::NoObserver{}, ref_opt);
  const State ref = ref_l.x.cast<double>();
  std::printf("reference: long double DOP853, rtol 1.1e-18, %ld steps, %.1f s\n", ref_l.stats.steps,
              now_seconds() - t_ref);

  const auto integral0 = model.first_integral(0, x0);
  std::vector<Method> methods = {
      {"gyro dop853",
       [&](double rtol, double te) {
         gyro::Dop853Options o;
         o.tolerances.rtol = rtol;
         o.tolerances.atol = rtol;
         return from_result(gyro::integrate_dop853(model, 0.0, x0, te, gyro::NoObserver{}, o));
       }},
      {"gyro cvode adams",
       [&](double rtol, double te) {
         gyro::CvodeOptions o;
         o.tolerances.rtol = rtol;
         o.tolerances.atol = rtol;
         return from_result(gyro::integrate_cvode(model, 0.0, x0, te, gyro::NoObserver{}, o));
       }},
      {"gyro cvode long_run",
       [&](double rtol, double te) {
         return from_result(
             gyro::integrate_cvode(model, 0.0, x0, te, gyro::NoObserver{}, gyro::CvodeOptions::long_run(rtol, rtol)));
       }},
      {"gyro arkode fehlberg78",
       [&](double rtol, double te) {
         gyro::ArkodeOptions o;
         o.tolerances.rtol = rtol;
         o.tolerances.atol = rtol;
         return from_result(gyro::integrate_arkode(model, 0.0, x0, te, gyro::NoObserver{}, o));
       }},
      {"gyro arkode long_run",
       [&](double rtol, double te) {
         return from_result(gyro::integrate_arkode(
             model, 0.0, x0, te, gyro::NoObserver{},
             gyro::ArkodeOptions::long_run(gyro::ArkodeOptions::Table::fehlberg_13_7_8, rtol, rtol)));
       }},
      {"plain CVODE adams", [&](double rtol, double te) { return plain_cvode(model, x0, rtol, te); }},
      {"Boost.Odeint rkf78", [&](double rtol, double te) { return boost_rkf78(model, x0, rtol, te); }},
  };

  // the RHS cost is measured again between the timed runs (the least of all measurements is used), so that
  // on a shared machine the floor and the runs see the same conditions
  double rhs_ns = rhs_cost_ns(model, x0, 40'000);

  std::vector<Row> rows;
  for (double target : {1e-6, 1e-9}) {
    std::vector<Tuned> tuned;
    for (const auto& m : methods) {
      const double start = target == 1e-6 ? 1e-4 : 1e-7;
      tuned.push_back(tune(m, target, t_end, ref, start));
      std::fprintf(stderr, "tuned %-24s target %.0e: rtol %.3e error %.3e%s\n", m.name.c_str(), target,
                   tuned.back().rtol, tuned.back().error, tuned.back().met ? "" : " (floor)");
    }
    // timed runs, interleaved: the fastest of `reps`
    std::vector<Run> best(methods.size());
    for (int rep = 0; rep < reps; ++rep)
      for (std::size_t k = 0; k < methods.size(); ++k) {
        const Run r = methods[k].run(tuned[k].rtol, t_end);
        if (rep == 0 || r.seconds < best[k].seconds) best[k] = r;
        rhs_ns = std::min(rhs_ns, rhs_cost_ns(model, x0, 4'000));
      }
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const Run& r = best[k];
      Row row;
      row.method = methods[k].name;
      row.target = target;
      row.rtol = tuned[k].rtol;
      row.met = tuned[k].met;
      row.steps_per_cycle = static_cast<double>(r.steps) / cycles;
      row.rhs_per_cycle = static_cast<double>(r.rhs) / cycles;
      row.cycles_per_s = cycles / r.seconds;
      row.error = (r.x - ref).lpNorm<Eigen::Infinity>();
      row.drift = std::abs(model.first_integral(0, r.x) - integral0) / std::abs(integral0);
      rows.push_back(row);
    }
  }

  const auto find = [&](const std::string& name, double target) -> const Row& {
    for (const auto& r : rows)
      if (r.method == name && r.target == target) return r;
    std::abort();
  };
  std::printf("\n%-24s %7s %10s %7s %9s %9s %10s %9s %9s %8s %8s\n", "method", "target", "rtol", "met", "steps/cyc",
              "RHS/cyc", "cycles/s", "end err", "drift", "xCVODE", "xBoost");
  for (const auto& r : rows) {
    const double cv = find("plain CVODE adams", r.target).cycles_per_s;
    const double bo = find("Boost.Odeint rkf78", r.target).cycles_per_s;
    std::printf("%-24s %7.0e %10.3e %7s %9.1f %9.1f %10.4g %9.2e %9.2e %8.2f %8.2f\n", r.method.c_str(), r.target,
                r.rtol, r.met ? "yes" : "FLOOR", r.steps_per_cycle, r.rhs_per_cycle, r.cycles_per_s, r.error, r.drift,
                r.cycles_per_s / cv, r.cycles_per_s / bo);
  }
  std::printf("one RHS evaluation: %.2f ns (least of the measurements between runs)\n", rhs_ns);
  const Row& d6 = find("gyro dop853", 1e-6);
  const double floor_cps = 1e9 / (rhs_ns * d6.rhs_per_cycle);
  const double fraction = d6.cycles_per_s / floor_cps;
  std::printf("\nfloor at 1e-6: %.2f ns/RHS x %.1f RHS/cycle (dop853) = %.4g cycles/s; dop853 reaches %.0f %%\n",
              rhs_ns, d6.rhs_per_cycle, floor_cps, 100 * fraction);

  std::ofstream out(csv);
  out << "method,target_error,rtol,target_met,steps_per_cycle,rhs_per_cycle,cycles_per_s,end_error,"
         "first_integral_drift,ratio_plain_cvode,ratio_boost_rkf78\n";
  out.precision(std::numeric_limits<double>::max_digits10);
  for (const auto& r : rows) {
    const double cv = find("plain CVODE adams", r.target).cycles_per_s;
    const double bo = find("Boost.Odeint rkf78", r.target).cycles_per_s;
    out << r.method << ',' << r.target << ',' << r.rtol << ',' << (r.met ? 1 : 0) << ',' << r.steps_per_cycle << ','
        << r.rhs_per_cycle << ',' << r.cycles_per_s << ',' << r.error << ',' << r.drift << ',' << r.cycles_per_s / cv
        << ',' << r.cycles_per_s / bo << '\n';
  }
  out << "floor," << 1e-6 << ",,," << ',' << d6.rhs_per_cycle << ',' << floor_cps << ",,,,\n";
  std::printf("CSV: %s\n", csv.c_str());

  if (scaling) {
    std::printf("\nscaling at the 1e-6 tolerances (cycles/s; max RSS):\n");
    std::vector<double> counts = {2e4, 2e5};
    if (long_scaling) counts.push_back(2e6);
    for (const char* name : {"gyro dop853", "gyro cvode adams", "Boost.Odeint rkf78"}) {
      for (const auto& m : methods) {
        if (m.name != name) continue;
        const double rtol = find(name, 1e-6).rtol;
        for (double n : counts) {
          const Run r = m.run(rtol, n * cycle);
          std::printf("  %-22s %8.0e cycles: %10.4g cycles/s, %6.1f RHS/cycle, max RSS %ld KiB\n", name, n,
                      n / r.seconds, static_cast<double>(r.rhs) / n, max_rss_kib());
        }
      }
    }
  }

  if (!check) return 0;
  bool ok = true;
  const auto require = [&](bool cond, const char* what) {
    std::printf("%s: %s\n", cond ? "PASS" : "MISS", what);
    ok = ok && cond;
  };
  std::printf("\nissue 7 acceptance:\n");
  require(d6.met && d6.cycles_per_s >= 1.4 * find("Boost.Odeint rkf78", 1e-6).cycles_per_s,
          "dop853 >= 1.4x Boost.Odeint rkf78 at 1e-6");
  require(d6.cycles_per_s >= 15 * find("plain CVODE adams", 1e-6).cycles_per_s, "dop853 >= 15x plain CVODE at 1e-6");
  require(fraction >= 0.7, "dop853 >= 70 % of the floor at 1e-6");
  require(find("gyro dop853", 1e-9).met, "dop853 reaches end error <= 1e-9");
  require(find("gyro cvode long_run", 1e-9).error <= 1e-8, "gyro cvode long_run reaches <= 1e-8");
  return ok ? 0 : 1;
}
