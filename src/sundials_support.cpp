// The compiled part of gyro's SUNDIALS drivers that CVODE and ARKODE share: context ownership, error
// reporting, the C callbacks and the output / event loop.

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "sundials_internal.hpp"

namespace gyro::detail {

void capture_sundials_error(int error_code, const char* module, const char* function, char* msg, void* user_data) {
  auto* capture = static_cast<ErrorCapture*>(user_data);
  if (capture == nullptr) return;
  std::string text = std::string(module ? module : "?") + "::" + (function ? function : "?") + " (" +
                     std::to_string(error_code) + "): " + (msg ? msg : "");
  if (error_code > 0) {  // CV_WARNING, ARK_WARNING
    if (msg != nullptr && std::string_view(msg).find("t + h = t") != std::string_view::npos)
      ++capture->round_off_warnings;
    capture->warning = std::move(text);
  } else {
    capture->message = std::move(text);
  }
}

namespace {
std::string take_name(char* name) {
  std::string s = name ? name : "UNKNOWN_FLAG";
  std::free(name);  // SUNDIALS allocates the name with malloc
  return s;
}
}  // namespace

std::string cvode_flag_name(int flag) { return take_name(CVodeGetReturnFlagName(flag)); }
std::string arkode_flag_name(int flag) { return take_name(ERKStepGetReturnFlagName(flag)); }

SunContext::SunContext() {
  if (int flag = SUNContext_Create(nullptr, &ctx_); flag != 0)
    throw SolverError("SUNContext_Create", std::to_string(flag), 0.0);
}
SunContext::~SunContext() { SUNContext_Free(&ctx_); }

NVectorPtr make_vector(int n, const double* x, SUNContext ctx) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw SolverError("N_VNew_Serial", "NULL", 0.0);
  double* d = N_VGetArrayPointer(v.get());
  for (int i = 0; i < n; ++i) d[i] = x[i];
  return v;
}

SolverError stalled_error(const std::string& call, const std::string& prefix, double t, long recoverable_failures,
                          const ErrorCapture& capture) {
  const bool rhs = recoverable_failures > 0;
  return SolverError(call, prefix + (rhs ? "REPTD_RHSFUNC_ERR" : "TOO_MUCH_WORK"), t,
                     std::string(rhs ? "the right-hand side kept returning non-finite values and " : "") +
                         "the step size fell below round-off (t + h = t); last warning: " + capture.warning);
}

SolverError sundials_error(const std::string& call, int flag, std::string (*name_of)(int), double t,
                           const ErrorCapture& capture) {
  return SolverError(call, name_of(flag), t, capture.message);
}

int rhs_callback(double t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks*>(user_data);
  if (cb->error) return -1;  // an exception is parked: stay failed until the solver returns
  try {
    const SundialsModel& m = *cb->model;
    double* dx = N_VGetArrayPointer(ydot);
    m.rhs(m.model, t, N_VGetArrayPointer(y), dx);
    for (int i = 0; i < m.n; ++i)
      if (!std::isfinite(dx[i])) {
        ++cb->recoverable_failures;
        return 1;
      }
    return 0;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

int events_callback(double t, N_Vector y, double* gout, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks*>(user_data);
  try {
    const SundialsModel& m = *cb->model;
    m.events(m.model, t, N_VGetArrayPointer(y), gout);
    return 0;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

int evolve(SundialsBackend& backend, Callbacks& cb, double tout, bool one_step, double* t) {
  while (true) {
    const long left = backend.max_steps - backend.steps();
    if (left <= 0) return backend.too_much_work;
    backend.set_step_budget(std::min(left, kStepChunk));
    const long warnings_before = cb.capture.round_off_warnings;
    const int flag = backend.solve(tout, one_step, t);
    if (flag != backend.too_much_work || cb.error || left <= kStepChunk) return flag;
    if (cb.capture.round_off_warnings - warnings_before >= 10)
      throw stalled_error(backend.call, backend.prefix, *t, cb.recoverable_failures, cb.capture);
  }
}

Termination sundials_loop(SundialsBackend& backend, const OutputSchedule& output, double t0, double t_end,
                          N_Vector y, const SundialsObserver& observer, Callbacks& cb, SolveStats& stats, double& t) {
  const double* x = N_VGetArrayPointer(y);
  const auto sample = [&](double ts) { return observer.sample(observer.observer, ts, x); };
  t = t0;
  if (!sample(t0)) return Termination::observer_stop;
  long k = 1, steps_taken = 0;
  std::vector<int> found(static_cast<std::size_t>(cb.model->n_events));
  while (t < t_end) {
    const bool one_step = output.kind == OutputSchedule::Kind::every_step;
    double tout = t_end;
    if (output.kind == OutputSchedule::Kind::uniform) {
      tout = t0 + static_cast<double>(k) * output.dt;
      if (tout > t_end) tout = t_end;
    }
    const int flag = evolve(backend, cb, tout, one_step, &t);
    if (cb.error) std::rethrow_exception(cb.error);
    if (flag < 0) throw sundials_error(backend.call, flag, backend.flag_name, t, cb.capture);
    if (flag == backend.root_return) {
      if (int f = backend.root_info(found.data()); f < 0)
        throw sundials_error(backend.call + " (root info)", f, backend.flag_name, t, cb.capture);
      for (int i = 0; i < cb.model->n_events; ++i) {
        const int dir = found[static_cast<std::size_t>(i)];
        if (dir == 0) continue;
        ++stats.events;
        if (!observer.event(observer.observer, t, x, i, dir)) return Termination::event_stop;
      }
      continue;
    }
    const bool at_end = t >= t_end;
    if (output.kind == OutputSchedule::Kind::uniform) {
      // report the exact grid time t0 + k dt, not an accumulated one
      if (!sample(at_end ? t_end : tout)) return Termination::observer_stop;
      ++k;
    } else if (one_step) {
      ++steps_taken;
      if (at_end || steps_taken % output.every == 0)
        if (!sample(t)) return Termination::observer_stop;
    } else if (at_end) {
      if (!sample(t)) return Termination::observer_stop;
    }
  }
  return Termination::reached_end;
}

}  // namespace gyro::detail
