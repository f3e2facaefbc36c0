// The CVODE driver's body, compiled once for every model (include/gyro/ode/cvode.hpp).

#include "gyro/ode/cvode.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <memory>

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

class CvodeSession final : public SessionBase {
 public:
  CvodeSession(const SundialsModel& model, const CvodeOptions& opt)
      : SessionBase(model, opt.max_steps, "CVode", "CV_", cvode_flag_name, CV_TOO_MUCH_WORK, CV_ROOT_RETURN),
        opt_(opt) {}

 protected:
  int reinit(double t0) override { return CVodeReInit(mem_.get(), t0, y_.get()); }
  /// CVodeReInit: order 1, a new first step, the counters from zero
  int jump() override { return CVodeReInit(mem_.get(), t_, y_.get()); }
  bool jump_resets_counters() const override { return true; }
  SolveStats raw_stats() const override {
    SolveStats s;
    void* cv = mem_.get();
    check(CVodeGetNumSteps(cv, &s.steps), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(cv, &s.rhs_evals), "CVodeGetNumRhsEvals");
    check(CVodeGetNumErrTestFails(cv, &s.error_test_failures), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvIters(cv, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
    check(CVodeGetNumNonlinSolvConvFails(cv, &s.nonlinear_failures), "CVodeGetNumNonlinSolvConvFails");
    if (opt_.iteration == CvodeOptions::Iteration::newton) {
      long lin_rhs = 0;
      check(CVodeGetNumJacEvals(cv, &s.jacobian_evals), "CVodeGetNumJacEvals");
      check(CVodeGetNumLinRhsEvals(cv, &lin_rhs), "CVodeGetNumLinRhsEvals");
      s.rhs_evals += lin_rhs;
    }
    return s;
  }
  int solve_one_step(double* t) override {
    return CVode(mem_.get(), has_stop_ ? stop_ : t_ + 1, y_.get(), t, CV_ONE_STEP);
  }
  int root_info(int* found) override { return CVodeGetRootInfo(mem_.get(), found); }
  int steps_taken(long* n) const override { return CVodeGetNumSteps(mem_.get(), n); }
  int last_step(double* h) const override { return CVodeGetLastStep(mem_.get(), h); }
  int interpolate(double t, N_Vector out) const override { return CVodeGetDky(mem_.get(), t, 0, out); }
  int apply_stop_time(double t) override { return CVodeSetStopTime(mem_.get(), t); }

  void create(double t0) override {
    const int N = cb_.model->n;
    mem_.reset(CVodeCreate(opt_.method == CvodeOptions::Method::adams ? CV_ADAMS : CV_BDF, ctx_));
    if (!mem_) throw SolverError("CVodeCreate", "NULL", t0);
    void* cv = mem_.get();
    check(CVodeSetErrHandlerFn(cv, capture_sundials_error, &cb_.capture), "CVodeSetErrHandlerFn");
    check(CVodeInit(cv, rhs_callback, t0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(cv, &cb_), "CVodeSetUserData");
    // every "t + h = t" warning reaches the stall check
    check(CVodeSetMaxHnilWarns(cv, 1000000), "CVodeSetMaxHnilWarns");
    // one step per call: the step budget is gyro's (max_steps over the whole run), not CVODE's per-call limit
    check(CVodeSetMaxNumSteps(cv, -1), "CVodeSetMaxNumSteps");
    if (opt_.tolerances.atol_vector.empty()) {
      check(CVodeSStolerances(cv, opt_.tolerances.rtol, opt_.tolerances.atol), "CVodeSStolerances");
    } else {
      atol_ = make_vector(N, opt_.tolerances.atol_vector.data(), ctx_);
      check(CVodeSVtolerances(cv, opt_.tolerances.rtol, atol_.get()), "CVodeSVtolerances");
    }
    if (opt_.iteration == CvodeOptions::Iteration::newton) {
      A_.reset(SUNDenseMatrix(N, N, ctx_));
      LS_.reset(SUNLinSol_Dense(y_.get(), A_.get(), ctx_));
      check(CVodeSetLinearSolver(cv, LS_.get(), A_.get()), "CVodeSetLinearSolver");
      if (cb_.model->jacobian) check(CVodeSetJacFn(cv, jacobian_callback), "CVodeSetJacFn");
    } else {
      NLS_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_));
      check(CVodeSetNonlinearSolver(cv, NLS_.get()), "CVodeSetNonlinearSolver");
    }
    if (opt_.max_order > 0) check(CVodeSetMaxOrd(cv, opt_.max_order), "CVodeSetMaxOrd");
    if (opt_.initial_step > 0) check(CVodeSetInitStep(cv, opt_.initial_step), "CVodeSetInitStep");
    if (opt_.max_step > 0) check(CVodeSetMaxStep(cv, opt_.max_step), "CVodeSetMaxStep");
    if (opt_.hold_step_eta_min >= 0 || opt_.hold_step_eta_max >= 0)
      check(CVodeSetEtaFixedStepBounds(cv, opt_.hold_step_eta_min >= 0 ? opt_.hold_step_eta_min : 0.0,
                                       opt_.hold_step_eta_max >= 0 ? opt_.hold_step_eta_max : 1.5),
            "CVodeSetEtaFixedStepBounds");
    if (cb_.model->n_events > 0) {
      directions_ = cb_.model->directions;
      check(CVodeRootInit(cv, cb_.model->n_events, events_callback), "CVodeRootInit");
      check(CVodeSetRootDirection(cv, directions_.data()), "CVodeSetRootDirection");
    }
    if (cb_.model->project && opt_.project && opt_.method == CvodeOptions::Method::bdf)
      check(CVodeSetProjFn(cv, projection_callback), "CVodeSetProjFn");
  }

 private:
  CvodeOptions opt_;
  std::unique_ptr<void, CvodeDeleter> mem_;
  MatrixPtr A_;
  LinearSolverPtr LS_;
  NonlinearSolverPtr NLS_;
  std::vector<int> directions_;
};

}  // namespace

std::unique_ptr<SundialsSession> make_session(const SundialsModel& model, const CvodeOptions& opt) {
  return std::make_unique<CvodeSession>(model, opt);
}

}  // namespace gyro::detail
