// The ARKODE ERKStep driver's body, compiled once for every model (include/gyro/ode/arkode.hpp).

#include "gyro/ode/arkode.hpp"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <memory>
#include <vector>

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

class ArkodeSession final : public SessionBase {
 public:
  ArkodeSession(const SundialsModel& model, const ArkodeOptions& opt)
      : SessionBase(model, opt.max_steps, "ERKStepEvolve", "ARK_", arkode_flag_name, ARK_TOO_MUCH_WORK,
                    ARK_ROOT_RETURN),
        opt_(opt) {}

 protected:
  int reinit(double t0) override { return ERKStepReInit(mem_.get(), rhs_callback, t0, y_.get()); }
  /// ERKStepReset keeps the step size and the counters
  int jump() override { return ERKStepReset(mem_.get(), t_, y_.get()); }
  bool jump_resets_counters() const override { return false; }
  SolveStats raw_stats() const override {
    SolveStats s;
    check(ERKStepGetNumSteps(mem_.get(), &s.steps), "ERKStepGetNumSteps");
    check(ERKStepGetNumRhsEvals(mem_.get(), &s.rhs_evals), "ERKStepGetNumRhsEvals");
    check(ERKStepGetNumErrTestFails(mem_.get(), &s.error_test_failures), "ERKStepGetNumErrTestFails");
    return s;
  }
  int solve_one_step(double* t) override {
    return ERKStepEvolve(mem_.get(), has_stop_ ? stop_ : t_ + 1, y_.get(), t, ARK_ONE_STEP);
  }
  int root_info(int* found) override { return ERKStepGetRootInfo(mem_.get(), found); }
  int steps_taken(long* n) const override { return ERKStepGetNumSteps(mem_.get(), n); }
  int last_step(double* h) const override { return ERKStepGetLastStep(mem_.get(), h); }
  int interpolate(double t, N_Vector out) const override { return ERKStepGetDky(mem_.get(), t, 0, out); }
  int apply_stop_time(double t) override { return ERKStepSetStopTime(mem_.get(), t); }

  void create(double t0) override {
    const int N = cb_.model->n;
    mem_.reset(ERKStepCreate(rhs_callback, t0, y_.get(), ctx_));
    if (!mem_) throw SolverError("ERKStepCreate", "NULL", t0);
    void* ark = mem_.get();
    check(ERKStepSetErrHandlerFn(ark, capture_sundials_error, &cb_.capture), "ERKStepSetErrHandlerFn");
    check(ERKStepSetUserData(ark, &cb_), "ERKStepSetUserData");
    // every "t + h = t" warning reaches the stall check
    check(ERKStepSetMaxHnilWarns(ark, 1000000), "ERKStepSetMaxHnilWarns");
    check(ERKStepSetMaxNumSteps(ark, -1), "ERKStepSetMaxNumSteps");  // the budget is gyro's max_steps
    check(ERKStepSetTableNum(ark, arkode_table_id(opt_.table)), "ERKStepSetTableNum");
    if (opt_.fixed_step > 0) {
      check(ERKStepSetFixedStep(ark, opt_.fixed_step), "ERKStepSetFixedStep");
    } else if (opt_.tolerances.atol_vector.empty()) {
      check(ERKStepSStolerances(ark, opt_.tolerances.rtol, opt_.tolerances.atol), "ERKStepSStolerances");
    } else {
      atol_ = make_vector(N, opt_.tolerances.atol_vector.data(), ctx_);
      check(ERKStepSVtolerances(ark, opt_.tolerances.rtol, atol_.get()), "ERKStepSVtolerances");
    }
    if (opt_.fsal_workaround && needs_fsal_workaround(opt_.table))
      check(ERKStepSetPostprocessStepFn(ark, no_postprocess), "ERKStepSetPostprocessStepFn");
    if (opt_.hold_step_lb >= 0 || opt_.hold_step_ub >= 0)
      check(ERKStepSetFixedStepBounds(ark, opt_.hold_step_lb >= 0 ? opt_.hold_step_lb : 1.0,
                                      opt_.hold_step_ub >= 0 ? opt_.hold_step_ub : 1.5),
            "ERKStepSetFixedStepBounds");
    if (opt_.initial_step > 0) check(ERKStepSetInitStep(ark, opt_.initial_step), "ERKStepSetInitStep");
    if (opt_.max_step > 0) check(ERKStepSetMaxStep(ark, opt_.max_step), "ERKStepSetMaxStep");
    if (cb_.model->n_events > 0) {
      directions_ = cb_.model->directions;
      check(ERKStepRootInit(ark, cb_.model->n_events, events_callback), "ERKStepRootInit");
      check(ERKStepSetRootDirection(ark, directions_.data()), "ERKStepSetRootDirection");
    }
  }

 private:
  ArkodeOptions opt_;
  std::unique_ptr<void, ArkodeDeleter> mem_;
  std::vector<int> directions_;
};

}  // namespace

std::unique_ptr<SundialsSession> make_session(const SundialsModel& model, const ArkodeOptions& opt) {
  return std::make_unique<ArkodeSession>(model, opt);
}

}  // namespace gyro::detail
