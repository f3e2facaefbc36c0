#pragma once
/// @file
/// The CVODE driver: variable-order Adams (non-stiff, the default for oscillatory runs) or BDF (stiff),
/// with Newton iteration on a dense linear system (the model's analytic Jacobian when it has one) or
/// fixed-point iteration; root finding for the model's events; projection onto the model's invariant
/// manifold where the model supplies `project` (BDF only, a CVODE restriction).
///
/// SUNDIALS is built in double precision: this driver takes models with Scalar = double. The long
/// double reference path is integrate_dop853.

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/detail/sundials_loop.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Options of integrate_cvode. Defaults in brackets.
struct CvodeOptions {
  enum class Method { adams, bdf };
  enum class Iteration { newton, fixed_point };
  Method method = Method::adams;            ///< [adams]
  Iteration iteration = Iteration::newton;  ///< [newton, dense linear solver]
  Tolerances tolerances;                    ///< [rtol 1e-8, atol 1e-10]
  OutputSchedule output;                    ///< [end_only]
  long max_steps = 1'000'000'000;           ///< steps over the whole run before SolverError [1e9]
  int max_order = 0;                        ///< 0 = method maximum (Adams 12, BDF 5) [0]
  double initial_step = 0;                  ///< 0 = CVODE's estimate [0]
  double max_step = 0;                      ///< 0 = unbounded [0]
  bool project = true;                      ///< use the model's `project` if it has one (BDF) [true]
  /// CVodeSetEtaFixedStepBounds: CVODE keeps h unchanged while the proposed ratio eta = h_new/h lies
  /// strictly inside (eta_min, eta_max) (SUNDIALS' default (0, 1.5)). Over many oscillation cycles a held
  /// step with t += h turns biased round-off into phase error; `long_run()` narrows the band so h keeps
  /// moving. SUNDIALS 6.4.1 silently replaces an eta_min outside [0, 1) or an eta_max <= 1 by its
  /// default (so (1, 1) is a no-op there): validate() rejects such values instead.
  double hold_step_eta_min = -1;  ///< in [0, 1), or < 0 for SUNDIALS' default 0 [-1]
  double hold_step_eta_max = -1;  ///< > 1, or < 0 for SUNDIALS' default 1.5 [-1]

  /// Adams with the long-run remedy on: h is held only while |eta - 1| < 1e-3.
  ///
  /// Measured on a harmonic oscillator (omega = 1, x0 = (1, 0), atol = rtol/100) with SUNDIALS 6.4.1,
  /// end error after 1e4 periods, rtol 1e-10 / 1e-11 / 1e-12 / 1e-13:
  ///   default bounds (0, 1.5):     1.3e-6 / 1.0e-6 / 2.0e-6 / 1.2e-6 (a floor, whatever the tolerance)
  ///   long_run (0.999, 1.001):     2.5e-6 / 3.2e-7 / 4.6e-8 / 1.1e-8 (falls with the tolerance)
  /// (tests/ode/cvode_test.cpp checks this at 2e3 periods, and at 1e4 in its [.slow] case.)
  /// At loose tolerances the default is as good or better: holding h keeps the steps smaller.
  static CvodeOptions long_run(double rtol, double atol) {
    CvodeOptions o;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    o.hold_step_eta_min = 0.999;
    o.hold_step_eta_max = 1.001;
    return o;
  }

  void validate(int n) const {
    tolerances.validate(n);
    output.validate();
    if (max_steps < 1) throw InvalidParameter("max_steps", "an integer >= 1", std::to_string(max_steps));
    const int top = method == Method::adams ? 12 : 5;
    if (max_order < 0 || max_order > top)
      throw InvalidParameter("max_order", "0..." + std::to_string(top), std::to_string(max_order));
    detail::require_non_negative("initial_step", initial_step);
    detail::require_non_negative("max_step", max_step);
    if (hold_step_eta_min >= 0 && !(hold_step_eta_min < 1))
      throw InvalidParameter("hold_step_eta_min", "a value in [0, 1) (or < 0 for the default)",
                             detail::format_value(hold_step_eta_min));
    if (hold_step_eta_max >= 0 && !(hold_step_eta_max > 1))
      throw InvalidParameter("hold_step_eta_max", "a value > 1 (or < 0 for the default)",
                             detail::format_value(hold_step_eta_max));
    if (std::isnan(hold_step_eta_min) || std::isnan(hold_step_eta_max))
      throw InvalidParameter("hold_step_eta", "finite bounds", "nan");
  }
};

namespace detail {

template <class M>
int jacobian_trampoline(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                        N_Vector) noexcept {
  auto* cb = static_cast<Callbacks<M>*>(user_data);
  try {
    const typename M::State x = view<M::kStateSize>(y);
    MatrixOf<M> jac;
    cb->model->jacobian(t, x, jac);
    // SUNDenseMatrix stores column-major, like Eigen's default
    Eigen::Map<MatrixOf<M>>(SM_DATA_D(J)) = jac;
    return jac.allFinite() ? 0 : 1;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

template <class M>
int projection_trampoline(realtype t, N_Vector ycur, N_Vector corr, realtype, N_Vector, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks<M>*>(user_data);
  try {
    const typename M::State x = view<M::kStateSize>(ycur);
    typename M::State p = x;
    cb->model->project(t, p);
    view<M::kStateSize>(corr) = p - x;
    return p.allFinite() ? 0 : 1;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

}  // namespace detail

/// Integrates `model` from (t0, x0) to t_end with CVODE, calling `observer` as `options.output` says.
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError for any failed SUNDIALS call, naming the call, the flag and the time reached.
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate_cvode(const M& model, double t0, const typename M::State& x0, double t_end,
                                                   Observer&& observer = {}, const CvodeOptions& opt = {}) {
  static_assert(std::is_same_v<typename M::Scalar, realtype>,
                "integrate_cvode needs a double model (SUNDIALS is built in double); use integrate_dop853 "
                "for long double");
  constexpr int N = M::kStateSize;
  opt.validate(N);
  detail::validate_span(t0, x0, t_end);
  detail::Stopwatch clock;

  detail::SunContext ctx;
  detail::Callbacks<M> cb;
  cb.model = &model;
  const auto check = [&](int flag, const char* call) {
    if (cb.error) std::rethrow_exception(cb.error);
    if (flag < 0) throw detail::sundials_error(call, flag, detail::cvode_flag_name, t0, cb.capture);
  };

  detail::NVectorPtr y(N_VNew_Serial(N, ctx));
  if (!y) throw SolverError("N_VNew_Serial", "NULL", t0);
  detail::view<N>(y.get()) = x0;
  std::unique_ptr<void, detail::CvodeDeleter> mem(
      CVodeCreate(opt.method == CvodeOptions::Method::adams ? CV_ADAMS : CV_BDF, ctx));
  if (!mem) throw SolverError("CVodeCreate", "NULL", t0);
  void* cv = mem.get();
  check(CVodeSetErrHandlerFn(cv, detail::capture_sundials_error, &cb.capture), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv, detail::rhs_trampoline<M>, t0, y.get()), "CVodeInit");
  check(CVodeSetUserData(cv, &cb), "CVodeSetUserData");
  check(CVodeSetMaxHnilWarns(cv, 1000000),
        "CVodeSetMaxHnilWarns");  // every "t + h = t" warning reaches the stall check

  detail::NVectorPtr atolv;
  if (opt.tolerances.atol_vector.empty()) {
    check(CVodeSStolerances(cv, opt.tolerances.rtol, opt.tolerances.atol), "CVodeSStolerances");
  } else {
    atolv.reset(N_VNew_Serial(N, ctx));
    for (int i = 0; i < N; ++i) NV_Ith_S(atolv.get(), i) = opt.tolerances.atol_vector[static_cast<std::size_t>(i)];
    check(CVodeSVtolerances(cv, opt.tolerances.rtol, atolv.get()), "CVodeSVtolerances");
  }

  detail::MatrixPtr A;
  detail::LinearSolverPtr LS;
  detail::NonlinearSolverPtr NLS;
  if (opt.iteration == CvodeOptions::Iteration::newton) {
    A.reset(SUNDenseMatrix(N, N, ctx));
    LS.reset(SUNLinSol_Dense(y.get(), A.get(), ctx));
    check(CVodeSetLinearSolver(cv, LS.get(), A.get()), "CVodeSetLinearSolver");
    if constexpr (HasJacobian<M>) check(CVodeSetJacFn(cv, detail::jacobian_trampoline<M>), "CVodeSetJacFn");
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
  std::vector<int> directions = detail::event_directions(model);
  if constexpr (HasEvents<M>) {
    check(CVodeRootInit(cv, M::kEventCount, detail::events_trampoline<M>), "CVodeRootInit");
    check(CVodeSetRootDirection(cv, directions.data()), "CVodeSetRootDirection");
  }
  if constexpr (HasProjection<M>) {
    if (opt.project && opt.method == CvodeOptions::Method::bdf)
      check(CVodeSetProjFn(cv, detail::projection_trampoline<M>), "CVodeSetProjFn");
  }

  SolveResult<double, N> result{t0, x0, {}, Termination::reached_end};
  // Steps in chunks of kStepChunk: between chunks, a parked exception is rethrown and a solver whose
  // step fell below round-off (it only warns, then crawls on) is stopped with a SolverError.
  const auto evolve = [&](double tout, bool one_step, double* t) {
    while (true) {
      long steps = 0;
      CVodeGetNumSteps(mem.get(), &steps);
      const long left = opt.max_steps - steps;
      if (left <= 0) return CV_TOO_MUCH_WORK;
      CVodeSetMaxNumSteps(mem.get(), std::min(left, detail::kStepChunk));
      const long warnings_before = cb.capture.round_off_warnings;
      const int flag = CVode(mem.get(), tout, y.get(), t, one_step ? CV_ONE_STEP : CV_NORMAL);
      if (flag != CV_TOO_MUCH_WORK || cb.error || left <= detail::kStepChunk) return flag;
      if (cb.capture.round_off_warnings - warnings_before >= 10)
        throw detail::stalled_error("CVode", "CV_", *t, cb.recoverable_failures, cb.capture);
    }
  };
  const auto root_info = [&](int* found) { return CVodeGetRootInfo(cv, found); };
  const auto collect = [&] {
    SolveStats& s = result.stats;
    CVodeGetNumSteps(cv, &s.steps);
    CVodeGetNumRhsEvals(cv, &s.rhs_evals);
    CVodeGetNumErrTestFails(cv, &s.error_test_failures);
    CVodeGetNumNonlinSolvIters(cv, &s.nonlinear_iterations);
    CVodeGetNumNonlinSolvConvFails(cv, &s.nonlinear_failures);
    if (opt.iteration == CvodeOptions::Iteration::newton) {
      long lin_rhs = 0;
      CVodeGetNumJacEvals(cv, &s.jacobian_evals);
      CVodeGetNumLinRhsEvals(cv, &lin_rhs);
      s.rhs_evals += lin_rhs;
    }
    s.wall_seconds = clock.seconds();
  };
  double t = t0;
  result.termination = detail::sundials_loop(model, opt.output, t0, t_end, y.get(), observer, evolve, root_info,
                                             {CV_SUCCESS, CV_TSTOP_RETURN, CV_ROOT_RETURN}, cb, "CVode",
                                             detail::cvode_flag_name, result.stats, t);
  result.t = t;
  result.x = detail::view<N>(y.get());
  const long events = result.stats.events;
  collect();
  result.stats.events = events;
  return result;
}

}  // namespace gyro
