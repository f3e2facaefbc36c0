// The ARKODE ERKStep driver's body, compiled once for every model (include/gyro/ode/arkode.hpp).

#include "gyro/ode/arkode.hpp"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <memory>

#include "sundials_internal.hpp"

namespace gyro::detail {

namespace {

struct ArkodeDeleter {
  void operator()(void* mem) const { ERKStepFree(&mem); }
};

int no_postprocess(double, N_Vector, void*) { return 0; }

ARKODE_ERKTableID arkode_table_id(ArkodeOptions::Table t) {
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
bool needs_fsal_workaround(ArkodeOptions::Table t) {
  const std::unique_ptr<ARKodeButcherTableMem, void (*)(ARKodeButcherTable)> B(
      ARKodeButcherTable_LoadERK(arkode_table_id(t)), ARKodeButcherTable_Free);
  if (!B) return true;  // unknown: the no-op post-processing function is always safe
  const int s = B->stages;
  if (B->c[s - 1] != 1) return false;
  for (int j = 0; j < s; ++j)
    if (B->A[s - 1][j] != B->b[j]) return true;
  return false;
}

/// With exact_output the stop time is each output time, so outputs are stepped to, not interpolated.
struct ArkodeBackend final : SundialsBackend {
  void* mem = nullptr;
  N_Vector y = nullptr;
  Callbacks* cb = nullptr;
  bool exact_output = true;

  long steps() override {
    long n = 0;
    ERKStepGetNumSteps(mem, &n);
    return n;
  }
  void set_step_budget(long n) override { ERKStepSetMaxNumSteps(mem, n); }
  int solve(double tout, bool one_step, double* t) override {
    if (exact_output && !one_step)
      if (int f = ERKStepSetStopTime(mem, tout); f < 0)
        throw sundials_error("ERKStepSetStopTime", f, arkode_flag_name, *t, cb->capture);
    return ERKStepEvolve(mem, tout, y, t, one_step ? ARK_ONE_STEP : ARK_NORMAL);
  }
  int root_info(int* found) override { return ERKStepGetRootInfo(mem, found); }
};

}  // namespace

SundialsRun run_arkode(const SundialsModel& model, double t0, double* x, double t_end,
                       const SundialsObserver& observer, const ArkodeOptions& opt, SolveStats& stats) {
  const int N = model.n;
  Stopwatch clock;
  SunContext ctx;
  Callbacks cb;
  cb.model = &model;
  const auto check = [&](int flag, const char* call) {
    if (cb.error) std::rethrow_exception(cb.error);
    if (flag < 0) throw sundials_error(call, flag, arkode_flag_name, t0, cb.capture);
  };

  NVectorPtr y = make_vector(N, x, ctx);
  std::unique_ptr<void, ArkodeDeleter> mem(ERKStepCreate(rhs_callback, t0, y.get(), ctx));
  if (!mem) throw SolverError("ERKStepCreate", "NULL", t0);
  void* ark = mem.get();
  check(ERKStepSetErrHandlerFn(ark, capture_sundials_error, &cb.capture), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(ark, &cb), "ERKStepSetUserData");
  // every "t + h = t" warning reaches the stall check
  check(ERKStepSetMaxHnilWarns(ark, 1000000), "ERKStepSetMaxHnilWarns");
  check(ERKStepSetTableNum(ark, arkode_table_id(opt.table)), "ERKStepSetTableNum");

  NVectorPtr atolv;
  if (opt.fixed_step > 0) {
    check(ERKStepSetFixedStep(ark, opt.fixed_step), "ERKStepSetFixedStep");
  } else if (opt.tolerances.atol_vector.empty()) {
    check(ERKStepSStolerances(ark, opt.tolerances.rtol, opt.tolerances.atol), "ERKStepSStolerances");
  } else {
    atolv = make_vector(N, opt.tolerances.atol_vector.data(), ctx);
    check(ERKStepSVtolerances(ark, opt.tolerances.rtol, atolv.get()), "ERKStepSVtolerances");
  }
  if (opt.fsal_workaround && needs_fsal_workaround(opt.table))
    check(ERKStepSetPostprocessStepFn(ark, no_postprocess), "ERKStepSetPostprocessStepFn");
  if (opt.hold_step_lb >= 0 || opt.hold_step_ub >= 0)
    check(ERKStepSetFixedStepBounds(ark, opt.hold_step_lb >= 0 ? opt.hold_step_lb : 1.0,
                                    opt.hold_step_ub >= 0 ? opt.hold_step_ub : 1.5),
          "ERKStepSetFixedStepBounds");
  if (opt.initial_step > 0) check(ERKStepSetInitStep(ark, opt.initial_step), "ERKStepSetInitStep");
  if (opt.max_step > 0) check(ERKStepSetMaxStep(ark, opt.max_step), "ERKStepSetMaxStep");
  check(ERKStepSetStopTime(ark, t_end), "ERKStepSetStopTime");
  std::vector<int> directions = model.directions;
  if (model.n_events > 0) {
    check(ERKStepRootInit(ark, model.n_events, events_callback), "ERKStepRootInit");
    check(ERKStepSetRootDirection(ark, directions.data()), "ERKStepSetRootDirection");
  }

  ArkodeBackend backend;
  backend.mem = ark;
  backend.y = y.get();
  backend.cb = &cb;
  backend.max_steps = opt.max_steps;
  backend.exact_output = opt.exact_output;
  backend.too_much_work = ARK_TOO_MUCH_WORK;
  backend.root_return = ARK_ROOT_RETURN;
  backend.call = "ERKStepEvolve";
  backend.prefix = "ARK_";
  backend.flag_name = arkode_flag_name;

  SundialsRun run;
  run.termination = sundials_loop(backend, opt.output, t0, t_end, y.get(), observer, cb, stats, run.t);
  const double* yd = N_VGetArrayPointer(y.get());
  std::copy(yd, yd + N, x);
  ERKStepGetNumSteps(ark, &stats.steps);
  ERKStepGetNumRhsEvals(ark, &stats.rhs_evals);
  ERKStepGetNumErrTestFails(ark, &stats.error_test_failures);
  stats.wall_seconds = clock.seconds();
  return run;
}

}  // namespace gyro::detail
