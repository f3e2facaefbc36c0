// The CVODE driver's body, compiled once for every model (include/gyro/ode/cvode.hpp).

#include "gyro/ode/cvode.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>

#include "sundials_internal.hpp"

namespace gyro::detail {

namespace {

int jacobian_callback(double t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                      N_Vector) noexcept {
  auto* cb = static_cast<Callbacks*>(user_data);
  try {
    const SundialsModel& m = *cb->model;
    double* jac = SM_DATA_D(J);  // SUNDenseMatrix stores column-major, like Eigen's default
    m.jacobian(m.model, t, N_VGetArrayPointer(y), jac);
    for (long i = 0; i < static_cast<long>(m.n) * m.n; ++i)
      if (!std::isfinite(jac[i])) return 1;
    return 0;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

int projection_callback(double t, N_Vector ycur, N_Vector corr, double, N_Vector, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks*>(user_data);
  try {
    const SundialsModel& m = *cb->model;
    double* c = N_VGetArrayPointer(corr);
    m.project(m.model, t, N_VGetArrayPointer(ycur), c);
    for (int i = 0; i < m.n; ++i)
      if (!std::isfinite(c[i])) return 1;
    return 0;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

struct CvodeBackend final : SundialsBackend {
  void* mem = nullptr;
  N_Vector y = nullptr;

  long steps() override {
    long n = 0;
    CVodeGetNumSteps(mem, &n);
    return n;
  }
  void set_step_budget(long n) override { CVodeSetMaxNumSteps(mem, n); }
  int solve(double tout, bool one_step, double* t) override {
    return CVode(mem, tout, y, t, one_step ? CV_ONE_STEP : CV_NORMAL);
  }
  int root_info(int* found) override { return CVodeGetRootInfo(mem, found); }
};

}  // namespace

SundialsRun run_cvode(const SundialsModel& model, double t0, double* x, double t_end, const SundialsObserver& observer,
                      const CvodeOptions& opt, SolveStats& stats) {
  const int N = model.n;
  Stopwatch clock;
  SunContext ctx;
  Callbacks cb;
  cb.model = &model;
  const auto check = [&](int flag, const char* call) {
    if (cb.error) std::rethrow_exception(cb.error);
    if (flag < 0) throw sundials_error(call, flag, cvode_flag_name, t0, cb.capture);
  };

  NVectorPtr y = make_vector(N, x, ctx);
  std::unique_ptr<void, CvodeDeleter> mem(CVodeCreate(opt.method == CvodeOptions::Method::adams ? CV_ADAMS : CV_BDF, ctx));
  if (!mem) throw SolverError("CVodeCreate", "NULL", t0);
  void* cv = mem.get();
  check(CVodeSetErrHandlerFn(cv, capture_sundials_error, &cb.capture), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv, rhs_callback, t0, y.get()), "CVodeInit");
  check(CVodeSetUserData(cv, &cb), "CVodeSetUserData");
  // every "t + h = t" warning reaches the stall check
  check(CVodeSetMaxHnilWarns(cv, 1000000), "CVodeSetMaxHnilWarns");

  NVectorPtr atolv;
  if (opt.tolerances.atol_vector.empty()) {
    check(CVodeSStolerances(cv, opt.tolerances.rtol, opt.tolerances.atol), "CVodeSStolerances");
  } else {
    atolv = make_vector(N, opt.tolerances.atol_vector.data(), ctx);
    check(CVodeSVtolerances(cv, opt.tolerances.rtol, atolv.get()), "CVodeSVtolerances");
  }

  MatrixPtr A;
  LinearSolverPtr LS;
  NonlinearSolverPtr NLS;
  if (opt.iteration == CvodeOptions::Iteration::newton) {
    A.reset(SUNDenseMatrix(N, N, ctx));
    LS.reset(SUNLinSol_Dense(y.get(), A.get(), ctx));
    check(CVodeSetLinearSolver(cv, LS.get(), A.get()), "CVodeSetLinearSolver");
    if (model.jacobian) check(CVodeSetJacFn(cv, jacobian_callback), "CVodeSetJacFn");
  } else {
    NLS.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx));
    check(CVodeSetNonlinearSolver(cv, NLS.get()), "CVodeSetNonlinearSolver");
  }
  if (opt.max_order > 0) check(CVodeSetMaxOrd(cv, opt.max_order), "CVodeSetMaxOrd");
  if (opt.initial_step > 0) check(CVodeSetInitStep(cv, opt.initial_step), "CVodeSetInitStep");
  if (opt.max_step > 0) check(CVodeSetMaxStep(cv, opt.max_step), "CVodeSetMaxStep");
  check(CVodeSetStopTime(cv, t_end), "CVodeSetStopTime");
  if (opt.hold_step_eta_min >= 0 || opt.hold_step_eta_max >= 0)
    check(CVodeSetEtaFixedStepBounds(cv, opt.hold_step_eta_min >= 0 ? opt.hold_step_eta_min : 0.0,
                                     opt.hold_step_eta_max >= 0 ? opt.hold_step_eta_max : 1.5),
          "CVodeSetEtaFixedStepBounds");
  std::vector<int> directions = model.directions;
  if (model.n_events > 0) {
    check(CVodeRootInit(cv, model.n_events, events_callback), "CVodeRootInit");
    check(CVodeSetRootDirection(cv, directions.data()), "CVodeSetRootDirection");
  }
  if (model.project && opt.project && opt.method == CvodeOptions::Method::bdf)
    check(CVodeSetProjFn(cv, projection_callback), "CVodeSetProjFn");

  CvodeBackend backend;
  backend.mem = cv;
  backend.y = y.get();
  backend.max_steps = opt.max_steps;
  backend.too_much_work = CV_TOO_MUCH_WORK;
  backend.root_return = CV_ROOT_RETURN;
  backend.call = "CVode";
  backend.prefix = "CV_";
  backend.flag_name = cvode_flag_name;

  SundialsRun run;
  run.termination = sundials_loop(backend, opt.output, t0, t_end, y.get(), observer, cb, stats, run.t);
  const double* yd = N_VGetArrayPointer(y.get());
  std::copy(yd, yd + N, x);
  const long events = stats.events;
  CVodeGetNumSteps(cv, &stats.steps);
  CVodeGetNumRhsEvals(cv, &stats.rhs_evals);
  CVodeGetNumErrTestFails(cv, &stats.error_test_failures);
  CVodeGetNumNonlinSolvIters(cv, &stats.nonlinear_iterations);
  CVodeGetNumNonlinSolvConvFails(cv, &stats.nonlinear_failures);
  if (opt.iteration == CvodeOptions::Iteration::newton) {
    long lin_rhs = 0;
    CVodeGetNumJacEvals(cv, &stats.jacobian_evals);
    CVodeGetNumLinRhsEvals(cv, &lin_rhs);
    stats.rhs_evals += lin_rhs;
  }
  stats.events = events;
  stats.wall_seconds = clock.seconds();
  return run;
}

}  // namespace gyro::detail
