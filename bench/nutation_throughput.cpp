// Benchmark (issue 7): nutation throughput of the Cardan gyro (1.1)-(1.2), gyro's drivers against the peers a
// user would pick, each tuned to the same end error against a long-double reference, timed interleaved in one
// process.
//
//   nutation_throughput [--cycles N] [--reps R] [--csv FILE] [--scaling] [--long] [--no-check]
//                       [--python PATH] [--heyoka-script FILE] [--no-heyoka]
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
// Issue 13 adds gyro's Taylor driver (include/gyro/ode/taylor.hpp) and heyoka (Taylor's method, LLVM JIT; PyPI
// heyoka, installed into .venv by `scripts/setup.sh bench`), run by bench/heyoka_nutation.py as a co-process of
// this program, so its runs interleave with gyro's; its JIT compile time is reported apart and not counted.
// The 1e-11 target is run for the drivers that reach it fast (gyro dop853, gyro taylor, heyoka); batches of 4
// trajectories compare gyro's ensemble driver with heyoka's batch mode per trajectory at 1e-9 and 1e-11 (batches of
// 4 and of gyro's widest lanes, 8 with AVX-512, against heyoka's batch of the same width); the DOP853 ensemble is
// compared with gyro dop853 alone. --only-taylor runs only gyro dop853, gyro taylor, heyoka and the ensembles.
// Without
// heyoka (no venv, no package) the benchmark says so and runs the rest. Each figure is the median of `reps`
// interleaved repetitions; the load average is printed before and after (a shared machine). A ratio against heyoka
// is the median of the repetitions' own ratios (gyro's run and heyoka's next to it in time, so both see the same
// moment of a shared machine, whose speed drifts by tens of per cent over seconds), not the ratio of the medians.
//
// Exit status 1 when one of issue 7's or 13's acceptance figures is missed (unless --no-check).

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/arkode.hpp"
#include "gyro/ode/cvode.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/dop853_ensemble.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/ode/taylor_ensemble.hpp"
#include "gyro/generated/taylor_kernels.hpp"

namespace {

using Model = gyro::CardanGyro<double>;
using State = Model::State;

struct Run {
  State x;
  long steps = 0;
  long rhs = 0;
  double seconds = 0;
  double cpu_seconds = 0;  // thread CPU time (the ensemble rows; heyoka's time.thread_time)
};

struct Method {
  std::string name;
  std::function<Run(double rtol, double t_end)> run;
  double min_target = 0;  ///< the smallest target error it is tuned to (the slow peers stop at 1e-9)
};

/// heyoka, run by bench/heyoka_nutation.py in a co-process: one command line in, one result line out.
class HeyokaPeer {
 public:
  HeyokaPeer(const std::string& python, const std::string& script, const gyro::CardanParameters& p, double alpha0,
             double beta0) {
    if (access(python.c_str(), X_OK) != 0) {
      status_ = "no Python at " + python + " (scripts/setup.sh bench installs .venv with heyoka)";
      return;
    }
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) {
      status_ = "pipe failed";
      return;
    }
    std::signal(SIGPIPE, SIG_IGN);  // a peer that dies is reported, not a reason to die
    pid_ = fork();
    if (pid_ == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      execl(python.c_str(), python.c_str(), script.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    to_ = fdopen(in[1], "w");
    from_ = fdopen(out[0], "r");
    std::fprintf(to_, "init %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p.P, p.Q, p.R, p.S, p.a,
                 p.phi, p.omega, p.Omega, alpha0, beta0);
    std::fflush(to_);
    const std::string reply = read_line();
    if (reply.rfind("ok ", 0) == 0) {
      available_ = true;
      status_ = "heyoka " + reply.substr(3);
    } else {
      status_ = reply.empty() ? "the peer script did not start (" + python + " " + script + ")" : reply;
    }
  }
  ~HeyokaPeer() {
    if (to_) {
      std::fprintf(to_, "quit\n");
      std::fclose(to_);
    }
    if (from_) std::fclose(from_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  HeyokaPeer(const HeyokaPeer&) = delete;
  HeyokaPeer& operator=(const HeyokaPeer&) = delete;
  bool available() const { return available_; }
  const std::string& status() const { return status_; }
  /// One propagation to t_end at tolerance tol (lanes > 0: the batch integrator, lane 0's state; seconds for all
  /// lanes together). The JIT compile of a new tolerance is added to jit_seconds, not to the run's time.
  Run run(double tol, double t_end, int lanes = 0) {
    if (lanes > 0)
      std::fprintf(to_, "batch %.17g %.17g %d\n", tol, t_end, lanes);
    else
      std::fprintf(to_, "run %.17g %.17g\n", tol, t_end);
    std::fflush(to_);
    const std::string line = read_line();
    Run r;
    double jit = 0;
    if (std::sscanf(line.c_str(), "%lf %lf %lf %lf %ld %lf %lf %lf", &r.x[0], &r.x[1], &r.x[2], &r.x[3], &r.steps,
                    &r.seconds, &jit, &r.cpu_seconds) != 8)
      throw std::runtime_error("heyoka peer: unexpected reply '" + line + "'");
    r.rhs = r.steps;  // one Taylor expansion per step
    jit_seconds_ += jit;
    if (jit > 0) ++compiles_;
    return r;
  }
  double jit_seconds() const { return jit_seconds_; }
  int compiles() const { return compiles_; }

 private:
  std::string read_line() {
    std::string s;
    if (!from_) return s;
    for (int c; (c = std::fgetc(from_)) != EOF && c != '\n';) s.push_back(static_cast<char>(c));
    return s;
  }
  pid_t pid_ = -1;
  FILE* to_ = nullptr;
  FILE* from_ = nullptr;
  bool available_ = false;
  std::string status_;
  double jit_seconds_ = 0;
  int compiles_ = 0;
};

std::string load_average() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
  return buf;
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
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
  std::vector<double> seconds;  // of each repetition, in order
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
/// The median over the repetitions of a[i] / b[i] (times of runs made next to each other).
double paired_ratio(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) r.push_back(a[i] / b[i]);
  return median(r);
}

}  // namespace

int main(int argc, char** argv) {
  double cycles = 2e4;
  int reps = 5;
  std::string csv = "nutation_throughput.csv";
  bool scaling = false, long_scaling = false, check = true, use_heyoka = true, only_taylor = false;
  std::string python = GYRO_BENCH_PYTHON, heyoka_script = GYRO_BENCH_HEYOKA_SCRIPT;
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
    else if (a == "--python" && i + 1 < argc)
      python = argv[++i];
    else if (a == "--heyoka-script" && i + 1 < argc)
      heyoka_script = argv[++i];
    else if (a == "--no-heyoka")
      use_heyoka = false;
    else if (a == "--only-taylor")
      only_taylor = true;
    else {
      std::fprintf(stderr,
                   "usage: %s [--cycles N] [--reps R] [--csv FILE] [--scaling] [--long] [--no-check] [--python PATH] "
                   "[--heyoka-script FILE] [--no-heyoka] [--only-taylor]\n",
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
  for (auto& m : methods) m.min_target = m.name == "gyro dop853" ? 1e-11 : 1e-9;
  // --only-taylor: gyro dop853, gyro taylor, heyoka and the ensembles (no issue-7 peers, no issue-7 checks)
  if (only_taylor) methods.resize(1);
  methods.push_back({"gyro taylor",
                     [&](double rtol, double te) {
                       gyro::TaylorOptions o;
                       o.tolerances.rtol = rtol;
                       o.tolerances.atol = rtol;
                       return from_result(gyro::integrate_taylor(model, 0.0, x0, te, gyro::NoObserver{}, o));
                     },
                     1e-11});
  std::printf("load average before: %s\n", load_average().c_str());
  std::unique_ptr<HeyokaPeer> heyoka;
  if (use_heyoka) heyoka = std::make_unique<HeyokaPeer>(python, heyoka_script, p, 0.3, 0.2);
  if (heyoka && heyoka->available()) {
    std::printf("peer: %s (taylor_adaptive, compact_mode=False), via %s\n", heyoka->status().c_str(),
                heyoka_script.c_str());
    methods.push_back({"heyoka", [&](double tol, double te) { return heyoka->run(tol, te); }, 1e-11});
  } else {
    std::printf("peer heyoka: not available (%s); running the rest\n",
                use_heyoka ? heyoka->status().c_str() : "--no-heyoka");
  }

  // the RHS cost is measured again between the timed runs (the least of all measurements is used), so that
  // on a shared machine the floor and the runs see the same conditions
  double rhs_ns = rhs_cost_ns(model, x0, 40'000);

  std::vector<Row> rows;
  for (double target : {1e-6, 1e-9, 1e-11}) {
    std::vector<Tuned> tuned;
    std::vector<std::size_t> active;  // the methods tuned to this target
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const auto& m = methods[k];
      if (target < m.min_target) {
        tuned.push_back({});
        continue;
      }
      active.push_back(k);
      const double start = target == 1e-6 ? 1e-4 : (target == 1e-9 ? 1e-7 : 1e-9);
      tuned.push_back(tune(m, target, t_end, ref, start));
      std::fprintf(stderr, "tuned %-24s target %.0e: rtol %.3e error %.3e%s\n", m.name.c_str(), target,
                   tuned.back().rtol, tuned.back().error, tuned.back().met ? "" : " (floor)");
    }
    // timed runs, interleaved: the median of `reps`
    std::vector<std::vector<Run>> runs(methods.size());
    for (int rep = 0; rep < reps; ++rep)
      for (std::size_t k : active) {
        runs[k].push_back(methods[k].run(tuned[k].rtol, t_end));
        rhs_ns = std::min(rhs_ns, rhs_cost_ns(model, x0, 4'000));
      }
    for (std::size_t k : active) {
      auto& rk = runs[k];
      std::vector<double> seconds;  // in run order, for the paired ratios
      for (const Run& x : rk) seconds.push_back(x.seconds);
      std::sort(rk.begin(), rk.end(), [](const Run& a, const Run& b) { return a.seconds < b.seconds; });
      const Run& r = rk[rk.size() / 2];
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
      row.seconds = std::move(seconds);
      rows.push_back(row);
    }
  }

  const auto find = [&](const std::string& name, double target) -> const Row& {
    for (const auto& r : rows)
      if (r.method == name && r.target == target) return r;
    std::abort();
  };
  const auto has = [&](const std::string& name, double target) {
    return std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.method == name && r.target == target; });
  };
  // the ratio columns need the peers at this target (the slow ones stop at 1e-9)
  const auto ratio = [&](const Row& r, const std::string& peer) {
    return has(peer, r.target) ? r.cycles_per_s / find(peer, r.target).cycles_per_s
                               : std::numeric_limits<double>::quiet_NaN();
  };
  std::printf("\n%-24s %7s %10s %7s %9s %9s %10s %9s %9s %8s %8s\n", "method", "target", "rtol", "met", "steps/cyc",
              "RHS/cyc", "cycles/s", "end err", "drift", "xCVODE", "xBoost");
  for (const auto& r : rows)
    std::printf("%-24s %7.0e %10.3e %7s %9.1f %9.1f %10.4g %9.2e %9.2e %8.2f %8.2f\n", r.method.c_str(), r.target,
                r.rtol, r.met ? "yes" : "FLOOR", r.steps_per_cycle, r.rhs_per_cycle, r.cycles_per_s, r.error, r.drift,
                ratio(r, "plain CVODE adams"), ratio(r, "Boost.Odeint rkf78"));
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
  for (const auto& r : rows)
    out << r.method << ',' << r.target << ',' << r.rtol << ',' << (r.met ? 1 : 0) << ',' << r.steps_per_cycle << ','
        << r.rhs_per_cycle << ',' << r.cycles_per_s << ',' << r.error << ',' << r.drift << ','
        << ratio(r, "plain CVODE adams") << ',' << ratio(r, "Boost.Odeint rkf78") << '\n';
  out << "floor," << 1e-6 << ",,," << ',' << d6.rhs_per_cycle << ',' << floor_cps << ",,,,\n";
  std::printf("CSV: %s\n", csv.c_str());

  // issue 13: gyro's fastest driver at each target against heyoka
  const bool with_heyoka = has("heyoka", 1e-6);
  std::printf("\ngyro's fastest against heyoka (median cycles/s of %d interleaved runs; ratio: the median of the "
              "runs' own ratios; load average now %s):\n", reps, load_average().c_str());
  std::printf("%7s  %-12s %10s %9s  %10s %9s %10s  %8s\n", "target", "gyro best", "cycles/s", "end err", "heyoka tol",
              "end err", "cycles/s", "ratio");
  std::vector<double> ratios;
  for (double target : {1e-6, 1e-9, 1e-11}) {
    const Row* best = nullptr;
    for (const auto& r : rows)
      if (r.target == target && r.met && r.method.rfind("gyro ", 0) == 0 && (!best || r.cycles_per_s > best->cycles_per_s))
        best = &r;
    if (!best) {
      std::printf("%7.0e  no gyro driver met the target\n", target);
      ratios.push_back(0);
      continue;
    }
    if (with_heyoka) {
      const Row& h = find("heyoka", target);
      ratios.push_back(paired_ratio(h.seconds, best->seconds));
      std::printf("%7.0e  %-12s %10.4g %9.2e  %10.3e %9.2e %10.4g  %8.2f\n", target, best->method.substr(5).c_str(),
                  best->cycles_per_s, best->error, h.rtol, h.error, h.cycles_per_s, ratios.back());
    } else {
      std::printf("%7.0e  %-12s %10.4g %9.2e  (heyoka not available)\n", target, best->method.substr(5).c_str(),
                  best->cycles_per_s, best->error);
    }
  }
  // batches of L trajectories, per trajectory: gyro's Taylor ensemble driver against heyoka's batch mode of the
  // same width (4, and gyro's widest here: 8 with AVX-512), each at the tolerance its scalar form was tuned to
  // (identical trajectories: the end error is lane 0's); wall time (median) and thread CPU time (median)
  const int widest = gyro::ensemble_lanes<Model>();
  std::printf("\nbatches of L trajectories, per trajectory (median of %d interleaved runs, ratios the median of "
              "the runs' own; gyro's widest lanes here: %d):\n", reps, widest);
  std::printf("%7s %3s  %12s %12s %9s  %12s %12s %9s  %8s %8s\n", "target", "L", "ensemble c/s", "(CPU c/s)",
              "end err", "heyoka batch", "(CPU c/s)", "end err", "ratio", "CPU rat.");
  std::vector<double> batch_ratios;  // at gyro's widest
  for (double target : {1e-9, 1e-11}) {
    for (int lanes : {4, 8}) {
      if (lanes > widest && lanes != 4) continue;
      const Row& gt = find("gyro taylor", target);
      const std::vector<Model> lane_models(static_cast<std::size_t>(lanes), model);
      const std::vector<State> lane_x0(static_cast<std::size_t>(lanes), x0);
      std::vector<double> gs, gc, hs, hc;
      State gx = x0, hx = x0;
      for (int rep = 0; rep < reps; ++rep) {
        gyro::TaylorOptions o;
        o.tolerances.rtol = o.tolerances.atol = gt.rtol;
        const double t0 = now_seconds(), c0 = thread_seconds();
        const auto e = lanes == 8 ? gyro::integrate_taylor_ensemble<8>(std::span<const Model>(lane_models),
                                                                      std::span<const State>(lane_x0), 0.0, t_end, o)
                                  : gyro::integrate_taylor_ensemble<4>(std::span<const Model>(lane_models),
                                                                      std::span<const State>(lane_x0), 0.0, t_end, o);
        gc.push_back((thread_seconds() - c0) / lanes);
        gs.push_back((now_seconds() - t0) / lanes);
        gx = e[0].x;
        if (with_heyoka) {
          const Run h = heyoka->run(find("heyoka", target).rtol, t_end, lanes);
          hs.push_back(h.seconds / lanes);
          hc.push_back(h.cpu_seconds / lanes);
          hx = h.x;
        }
      }
      const double g_cps = cycles / median(gs), g_cpu = cycles / median(gc);
      if (with_heyoka) {
        const double h_cps = cycles / median(hs), h_cpu = cycles / median(hc);
        const double ratio = paired_ratio(hs, gs), cpu_ratio = paired_ratio(hc, gc);
        if (lanes == widest) batch_ratios.push_back(ratio);
        std::printf("%7.0e %3d  %12.4g %12.4g %9.2e  %12.4g %12.4g %9.2e  %8.2f %8.2f\n", target, lanes, g_cps, g_cpu,
                    (gx - ref).lpNorm<Eigen::Infinity>(), h_cps, h_cpu, (hx - ref).lpNorm<Eigen::Infinity>(),
                    ratio, cpu_ratio);
      } else {
        std::printf("%7.0e %3d  %12.4g %12.4g %9.2e  (heyoka not available)\n", target, lanes, g_cps, g_cpu,
                    (gx - ref).lpNorm<Eigen::Infinity>());
      }
    }
  }
  // the DOP853 ensemble (integrate_dop853_ensemble) per trajectory against gyro dop853 alone, both at dop853's
  // tuned tolerance, interleaved; thread CPU time
  std::printf("\nDOP853 ensemble, per trajectory, against gyro dop853 (median thread CPU time of %d runs):\n", reps);
  std::printf("%7s %3s  %12s %9s  %12s %9s  %8s\n", "target", "L", "ensemble c/s", "end err", "dop853 c/s", "end err",
              "ratio");
  for (double target : {1e-6, 1e-9}) {
    const Row& gd = find("gyro dop853", target);
    for (int lanes : {4, 8}) {
      if (lanes > widest && lanes != 4) continue;
      const std::vector<Model> lane_models(static_cast<std::size_t>(lanes), model);
      const std::vector<State> lane_x0(static_cast<std::size_t>(lanes), x0);
      gyro::Dop853Options o;
      o.tolerances.rtol = o.tolerances.atol = gd.rtol;
      std::vector<double> es, ds;
      State ex = x0, dxs = x0;
      for (int rep = 0; rep < reps; ++rep) {
        double c0 = thread_seconds();
        const auto e = lanes == 8 ? gyro::integrate_dop853_ensemble<8>(std::span<const Model>(lane_models),
                                                                      std::span<const State>(lane_x0), 0.0, t_end, o)
                                  : gyro::integrate_dop853_ensemble<4>(std::span<const Model>(lane_models),
                                                                      std::span<const State>(lane_x0), 0.0, t_end, o);
        es.push_back((thread_seconds() - c0) / lanes);
        ex = e[0].x;
        c0 = thread_seconds();
        dxs = gyro::integrate_dop853(model, 0.0, x0, t_end, gyro::NoObserver{}, o).x;
        ds.push_back(thread_seconds() - c0);
      }
      std::sort(es.begin(), es.end());
      std::sort(ds.begin(), ds.end());
      const double e_cps = cycles / es[es.size() / 2], d_cps = cycles / ds[ds.size() / 2];
      std::printf("%7.0e %3d  %12.4g %9.2e  %12.4g %9.2e  %8.2f\n", target, lanes, e_cps,
                  (ex - ref).lpNorm<Eigen::Infinity>(), d_cps, (dxs - ref).lpNorm<Eigen::Infinity>(), e_cps / d_cps);
    }
  }
  // the averaging driver's micro-integrations (analysis/marked_point_averaging.hpp: M + 2 = 5 first-kind points,
  // at most 7.5 nutation cycles from a marked point, rtol = atol = 1e-13) cannot use the Taylor driver through
  // the common interface: their model is the Cardan gyro with the event dF/dt added by with_events, a lambda on
  // double that cannot be recorded, and no kernel is generated for it. What they would gain: the same short run
  // without the event, Taylor (its construction, the tape recording, included) against DOP853, thread CPU time
  std::printf("\nmicro-integration workload (7.5 cycles at rtol = atol = 1e-13, no events; median of %d x 200 "
              "runs, CPU):\n", reps);
  {
    const double te = 7.5 * cycle;
    std::vector<double> ts, ds;
    State tx = x0, dxx = x0;
    for (int rep = 0; rep < reps; ++rep) {
      gyro::TaylorOptions to;
      to.tolerances.rtol = to.tolerances.atol = 1e-13;
      gyro::Dop853Options dopt;
      dopt.tolerances.rtol = dopt.tolerances.atol = 1e-13;
      double c0 = thread_seconds();
      for (int k = 0; k < 200; ++k) tx = gyro::integrate_taylor(model, 0.0, x0, te, gyro::NoObserver{}, to).x;
      ts.push_back((thread_seconds() - c0) / 200);
      c0 = thread_seconds();
      for (int k = 0; k < 200; ++k) dxx = gyro::integrate_dop853(model, 0.0, x0, te, gyro::NoObserver{}, dopt).x;
      ds.push_back((thread_seconds() - c0) / 200);
    }
    std::sort(ts.begin(), ts.end());
    std::sort(ds.begin(), ds.end());
    const double tt = ts[ts.size() / 2], dd = ds[ds.size() / 2];
    std::printf("  taylor %.1f us per run, dop853 %.1f us per run: taylor / dop853 speed %.2f (|x_taylor - x_dop853| "
                "%.1e)\n", 1e6 * tt, 1e6 * dd, dd / tt, (tx - dxx).lpNorm<Eigen::Infinity>());
  }
  if (heyoka && heyoka->available())
    std::printf("heyoka JIT compile: %.2f s over %d integrators (not in its cycles/s)\n", heyoka->jit_seconds(),
                heyoka->compiles());

  if (scaling) {
    std::printf("\nscaling at the 1e-6 tolerances (cycles/s; max RSS):\n");
    std::vector<double> counts = {2e4, 2e5};
    if (long_scaling) counts.push_back(2e6);
    for (const char* name : {"gyro dop853", "gyro taylor", "gyro cvode adams", "Boost.Odeint rkf78"}) {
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
  if (!only_taylor) {  // the issue-7 peers ran
    std::printf("\nissue 7 acceptance:\n");
    require(d6.met && d6.cycles_per_s >= 1.4 * find("Boost.Odeint rkf78", 1e-6).cycles_per_s,
            "dop853 >= 1.4x Boost.Odeint rkf78 at 1e-6");
    require(d6.cycles_per_s >= 15 * find("plain CVODE adams", 1e-6).cycles_per_s, "dop853 >= 15x plain CVODE at 1e-6");
    require(fraction >= 0.7, "dop853 >= 70 % of the floor at 1e-6");
    require(find("gyro dop853", 1e-9).met, "dop853 reaches end error <= 1e-9");
    require(find("gyro cvode long_run", 1e-9).error <= 1e-8, "gyro cvode long_run reaches <= 1e-8");
  }
  std::printf("\nissue 13 acceptance:\n");
  require(find("gyro taylor", 1e-11).met || find("gyro dop853", 1e-11).met, "gyro reaches end error <= 1e-11");
  if (with_heyoka) {
    require(ratios[0] >= 1, "gyro's fastest >= heyoka at 1e-6");
    require(ratios[1] >= 1, "gyro's fastest >= heyoka at 1e-9");
    require(ratios[2] >= 1, "gyro's fastest >= heyoka at 1e-11");
    require(batch_ratios[0] >= 1, "gyro's ensemble >= heyoka batch per trajectory at 1e-9");
    require(batch_ratios[1] >= 1, "gyro's ensemble >= heyoka batch per trajectory at 1e-11");
  } else {
    std::printf("SKIP: the heyoka ratios (heyoka not available)\n");
  }
  return ok ? 0 : 1;
}
