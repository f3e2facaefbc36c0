#pragma once
/// @file
/// The ARKODE ERKStep driver with SUNDIALS' high-order explicit tables.
///
/// Two defects of SUNDIALS 6.4.1 are handled here:
///  - ERKStep treats a table with c[s-1] = 1 as first-same-as-last even when its last row of A is not b
///    (fixed upstream in 6.7.0): Verner 8(5)6 then runs at order 3 and Fehlberg 13(7)8 at order 7.
///    Installing a (no-op) step post-processing function disables the faulty reuse: the driver does so
///    (`fsal_workaround`, on by default) for the tables that need it, i.e. not for Dormand–Prince 7(4)5,
///    which is truly first-same-as-last and keeps its saved stage. tests/ode/arkode_test.cpp measures
///    the orders with the workaround on and off.
///  - ERKStep holds h fixed while the proposed ratio stays in [1, 1.5] and sums t += h; over many
///    oscillation cycles the biased round-off becomes a phase error. `long_run()` sets
///    ERKStepSetFixedStepBounds(1, 1) so h keeps adapting.
/// SUNDIALS is built in double precision: models with Scalar = double only.

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/detail/sundials_loop.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Options of integrate_arkode. Defaults in brackets.
struct ArkodeOptions {
  enum class Table {
    fehlberg_13_7_8,       ///< ARKODE_FEHLBERG_13_7_8, order 8
    verner_8_5_6,          ///< ARKODE_VERNER_8_5_6, order 6
    dormand_prince_7_4_5,  ///< ARKODE_DORMAND_PRINCE_7_4_5, order 5
  };
  Table table = Table::fehlberg_13_7_8;  ///< [fehlberg_13_7_8]
  Tolerances tolerances;                 ///< [rtol 1e-8, atol 1e-10]
  OutputSchedule output;                 ///< [end_only]
  long max_steps = 1'000'000'000;        ///< steps over the whole run [1e9]
  double fixed_step = 0;                 ///< > 0: constant steps, no error control [0]
  double initial_step = 0;               ///< 0 = ARKODE's estimate [0]
  double max_step = 0;                   ///< 0 = unbounded [0]
  /// Uniform output: step exactly to each output time instead of interpolating. ERKStep's interpolant
  /// has degree <= 5, far below the tables' orders: interpolated outputs at rtol 1e-10 are ~5e-7 off
  /// (measured on the unit oscillator), stepped ones as accurate as the steps. [true]
  bool exact_output = true;
  bool fsal_workaround = true;  ///< no-op post-processing fn where the table needs it (file comment) [true]
  /// ERKStepSetFixedStepBounds: h is held while eta = h_new/h lies in [lb, ub] (SUNDIALS' default
  /// [1, 1.5]); 6.4.1 silently ignores bounds with lb > 1 or ub < 1, so validate() rejects them.
  double hold_step_lb = -1;  ///< <= 1, or < 0 for SUNDIALS' default 1 [-1]
  double hold_step_ub = -1;  ///< >= 1, or < 0 for SUNDIALS' default 1.5 [-1]

  /// The given table with the long-run remedy on: h is held only when eta is exactly 1.
  ///
  /// Measured on a harmonic oscillator (omega = 1, x0 = (1, 0), atol = rtol/100), Fehlberg 13(7)8 with
  /// SUNDIALS 6.4.1, end error after 1e4 periods, rtol 1e-10 / 1e-11 / 1e-12 / 1e-13:
  ///   default bounds [1, 1.5]:  2.6e-7 / 2.2e-7 / 4.0e-7 / 3.5e-7 (a floor)
  ///   long_run [1, 1]:          1.1e-6 / 1.1e-7 / 1.2e-8 / 5.8e-10 (falls with the tolerance)
  /// (tests/ode/arkode_test.cpp checks this at 2e3 periods, and at 1e4 in its [.slow] case.)
  static ArkodeOptions long_run(Table table, double rtol, double atol) {
    ArkodeOptions o;
    o.table = table;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    o.hold_step_lb = 1.0;
    o.hold_step_ub = 1.0;
    return o;
  }
  /// The classical order of the table.
  static int order(Table t) {
    switch (t) {
      case Table::fehlberg_13_7_8:
        return 8;
      case Table::verner_8_5_6:
        return 6;
      case Table::dormand_prince_7_4_5:
        return 5;
    }
    return 0;
  }

  void validate(int n) const {
    if (fixed_step == 0) tolerances.validate(n);
    output.validate();
    if (max_steps < 1) throw InvalidParameter("max_steps", "an integer >= 1", std::to_string(max_steps));
    detail::require_non_negative("fixed_step", fixed_step);
    detail::require_non_negative("initial_step", initial_step);
    detail::require_non_negative("max_step", max_step);
    if (std::isnan(hold_step_lb) || std::isnan(hold_step_ub))
      throw InvalidParameter("hold_step", "finite bounds", "nan");
    if (hold_step_lb > 1)
      throw InvalidParameter("hold_step_lb", "a value <= 1 (or < 0 for the default)",
                             detail::format_value(hold_step_lb));
    if (hold_step_ub >= 0 && hold_step_ub < 1)
      throw InvalidParameter("hold_step_ub", "a value >= 1 (or < 0 for the default)",
                             detail::format_value(hold_step_ub));
  }
};

namespace detail {

struct ArkodeDeleter {
  void operator()(void* mem) const { ERKStepFree(&mem); }
};
inline int no_postprocess(realtype, N_Vector, void*) { return 0; }
inline ARKODE_ERKTableID arkode_table_id(ArkodeOptions::Table t) {
  switch (t) {
    case ArkodeOptions::Table::fehlberg_13_7_8:
      return ARKODE_FEHLBERG_13_7_8;
    case ArkodeOptions::Table::verner_8_5_6:
      return ARKODE_VERNER_8_5_6;
    case ArkodeOptions::Table::dormand_prince_7_4_5:
      return ARKODE_DORMAND_PRINCE_7_4_5;
  }
  return ARKODE_FEHLBERG_13_7_8;
}

/// True when 6.4.1's ERKStep would wrongly reuse the last stage of `t` as the next step's first:
/// c[s-1] = 1 but the last row of A differs from b.
inline bool needs_fsal_workaround(ArkodeOptions::Table t) {
  const std::unique_ptr<ARKodeButcherTableMem, void (*)(ARKodeButcherTable)> B(
      ARKodeButcherTable_LoadERK(arkode_table_id(t)), ARKodeButcherTable_Free);
  if (!B) return true;  // unknown: the no-op post-processing function is always safe
  const int s = B->stages;
  if (B->c[s - 1] != 1) return false;
  for (int j = 0; j < s; ++j)
    if (B->A[s - 1][j] != B->b[j]) return true;
  return false;
}

}  // namespace detail

/// Integrates `model` from (t0, x0) to t_end with ARKODE ERKStep.
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError for any failed SUNDIALS call, naming the call, the flag and the time reached.
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate_arkode(const M& model, double t0, const typename M::State& x0,
                                                    double t_end, Observer&& observer = {},
                                                    const ArkodeOptions& opt = {}) {
  static_assert(std::is_same_v<typename M::Scalar, realtype>,
                "integrate_arkode needs a double model (SUNDIALS is built in double); use integrate_dop853 "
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
    if (flag < 0) throw detail::sundials_error(call, flag, detail::arkode_flag_name, t0, cb.capture);
  };
  detail::NVectorPtr y(N_VNew_Serial(N, ctx));
  if (!y) throw SolverError("N_VNew_Serial", "NULL", t0);
  detail::view<N>(y.get()) = x0;
  std::unique_ptr<void, detail::ArkodeDeleter> mem(ERKStepCreate(detail::rhs_trampoline<M>, t0, y.get(), ctx));
  if (!mem) throw SolverError("ERKStepCreate", "NULL", t0);
  void* ark = mem.get();
  check(ERKStepSetErrHandlerFn(ark, detail::capture_sundials_error, &cb.capture), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(ark, &cb), "ERKStepSetUserData");
  check(ERKStepSetMaxHnilWarns(ark, 1000000),
        "ERKStepSetMaxHnilWarns");  // every "t + h = t" warning reaches the stall check
  check(ERKStepSetTableNum(ark, detail::arkode_table_id(opt.table)), "ERKStepSetTableNum");
  detail::NVectorPtr atolv;
  if (opt.fixed_step > 0) {
    check(ERKStepSetFixedStep(ark, opt.fixed_step), "ERKStepSetFixedStep");
  } else if (opt.tolerances.atol_vector.empty()) {
    check(ERKStepSStolerances(ark, opt.tolerances.rtol, opt.tolerances.atol), "ERKStepSStolerances");
  } else {
    atolv.reset(N_VNew_Serial(N, ctx));
    for (int i = 0; i < N; ++i) NV_Ith_S(atolv.get(), i) = opt.tolerances.atol_vector[static_cast<std::size_t>(i)];
    check(ERKStepSVtolerances(ark, opt.tolerances.rtol, atolv.get()), "ERKStepSVtolerances");
  }
  if (opt.fsal_workaround && detail::needs_fsal_workaround(opt.table))
    check(ERKStepSetPostprocessStepFn(ark, detail::no_postprocess), "ERKStepSetPostprocessStepFn");
  if (opt.hold_step_lb >= 0 || opt.hold_step_ub >= 0)
    check(ERKStepSetFixedStepBounds(ark, opt.hold_step_lb >= 0 ? opt.hold_step_lb : 1.0,
                                    opt.hold_step_ub >= 0 ? opt.hold_step_ub : 1.5),
          "ERKStepSetFixedStepBounds");
  if (opt.initial_step > 0) check(ERKStepSetInitStep(ark, opt.initial_step), "ERKStepSetInitStep");
  if (opt.max_step > 0) check(ERKStepSetMaxStep(ark, opt.max_step), "ERKStepSetMaxStep");
  check(ERKStepSetStopTime(ark, t_end), "ERKStepSetStopTime");
  std::vector<int> directions = detail::event_directions(model);
  if constexpr (HasEvents<M>) {
    check(ERKStepRootInit(ark, M::kEventCount, detail::events_trampoline<M>), "ERKStepRootInit");
    check(ERKStepSetRootDirection(ark, directions.data()), "ERKStepSetRootDirection");
  }

  SolveResult<double, N> result{t0, x0, {}, Termination::reached_end};
  // Steps in chunks of kStepChunk: between chunks, a parked exception is rethrown and a solver whose
  // step fell below round-off (it only warns, then crawls on) is stopped with a SolverError.
  const auto evolve = [&](double tout, bool one_step, double* t) {
    while (true) {
      long steps = 0;
      ERKStepGetNumSteps(mem.get(), &steps);
      const long left = opt.max_steps - steps;
      if (left <= 0) return ARK_TOO_MUCH_WORK;
      ERKStepSetMaxNumSteps(mem.get(), std::min(left, detail::kStepChunk));
      if (opt.exact_output && !one_step) check(ERKStepSetStopTime(ark, tout), "ERKStepSetStopTime");
      const long warnings_before = cb.capture.round_off_warnings;
      const int flag = ERKStepEvolve(mem.get(), tout, y.get(), t, one_step ? ARK_ONE_STEP : ARK_NORMAL);
      if (flag != ARK_TOO_MUCH_WORK || cb.error || left <= detail::kStepChunk) return flag;
      if (cb.capture.round_off_warnings - warnings_before >= 10)
        throw detail::stalled_error("ERKStepEvolve", "ARK_", *t, cb.recoverable_failures, cb.capture);
    }
  };
  const auto root_info = [&](int* found) { return ERKStepGetRootInfo(ark, found); };
  double t = t0;
  result.termination = detail::sundials_loop(model, opt.output, t0, t_end, y.get(), observer, evolve, root_info,
                                             {ARK_SUCCESS, ARK_TSTOP_RETURN, ARK_ROOT_RETURN}, cb, "ERKStepEvolve",
                                             detail::arkode_flag_name, result.stats, t);
  result.t = t;
  result.x = detail::view<N>(y.get());
  SolveStats& s = result.stats;
  ERKStepGetNumSteps(ark, &s.steps);
  ERKStepGetNumRhsEvals(ark, &s.rhs_evals);
  ERKStepGetNumErrTestFails(ark, &s.error_test_failures);
  s.wall_seconds = clock.seconds();
  return result;
}

}  // namespace gyro
