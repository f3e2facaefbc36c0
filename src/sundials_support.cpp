// The compiled part of gyro's SUNDIALS drivers that CVODE and ARKODE share: context ownership, error
// reporting, the C callbacks and the output / event loop.

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

SessionBase::SessionBase(const SundialsModel& model, long max_steps, std::string call, std::string prefix,
                         std::string (*flag_name)(int), int too_much_work, int root_return)
    : max_steps_(max_steps),
      call_(std::move(call)),
      prefix_(std::move(prefix)),
      flag_name_(flag_name),
      too_much_work_(too_much_work),
      root_return_(root_return) {
  cb_.model = &model;
  std::vector<double> zero(static_cast<std::size_t>(model.n), 0.0);
  y_ = make_vector(model.n, zero.data(), ctx_);
  work_ = make_vector(model.n, zero.data(), ctx_);
  found_.resize(static_cast<std::size_t>(model.n_events));
}

void SessionBase::check(int flag, const char* call) const {
  if (cb_.error) std::rethrow_exception(cb_.error);
  if (flag < 0) throw sundials_error(call, flag, flag_name_, t_, cb_.capture);
}

namespace {
/// Adds the solver's counters of `from` to `to` (not events or wall time, which the session keeps itself).
void add_counters(SolveStats& to, const SolveStats& from) {
  to.steps += from.steps;
  to.rhs_evals += from.rhs_evals;
  to.error_test_failures += from.error_test_failures;
  to.nonlinear_iterations += from.nonlinear_iterations;
  to.nonlinear_failures += from.nonlinear_failures;
  to.jacobian_evals += from.jacobian_evals;
}
}  // namespace

void SessionBase::reset(double t0, const double* x0) {
  std::copy(x0, x0 + cb_.model->n, N_VGetArrayPointer(y_.get()));
  t_ = t_prev_ = t0;
  cb_.error = nullptr;
  if (creations_ == 0) {
    create(t0);
    ++creations_;
  } else {
    check(reinit(t0), (call_ + " re-initialisation").c_str());
    // 6.4.1 has no ClearStopTime: an earlier stop time must not stay behind the new start
    if (has_stop_) check(apply_stop_time(std::numeric_limits<double>::infinity()), (call_ + " stop time").c_str());
  }
  has_stop_ = false;
  chunk_steps_ = 0;
  chunk_warnings_ = cb_.capture.round_off_warnings;
  carried_ = {};
  located_ = 0;
}

void SessionBase::restart(const double* x) {
  if (jump_resets_counters()) add_counters(carried_, raw_stats());
  std::copy(x, x + cb_.model->n, N_VGetArrayPointer(y_.get()));
  check(jump(), (call_ + " restart").c_str());
  t_prev_ = t_;
  chunk_steps_ = 0;
  chunk_warnings_ = cb_.capture.round_off_warnings;
  if (has_stop_) set_stop_time(stop_);  // re-initialisation clears SUNDIALS' stop time
}

SolveStats SessionBase::stats() const {
  SolveStats s = raw_stats();
  add_counters(s, carried_);
  s.events = located_;
  return s;
}

void SessionBase::set_stop_time(double t) {
  check(apply_stop_time(t), (call_ + " stop time").c_str());
  stop_ = t;
  has_stop_ = true;
}

void SessionBase::step(std::vector<SundialsEvent>& events) {
  long n = 0;
  check(steps_taken(&n), (call_ + " step count").c_str());
  if (n + carried_.steps >= max_steps_) throw sundials_error(call_, too_much_work_, flag_name_, t_, cb_.capture);
  const double t_start = t_;
  while (true) {
    double t = t_;
    const int flag = solve_one_step(&t);
    if (cb_.error) std::rethrow_exception(cb_.error);
    if (flag < 0) throw sundials_error(call_, flag, flag_name_, t, cb_.capture);
    if (flag == root_return_) {  // a root inside the step: report it and finish the step
      check(root_info(found_.data()), (call_ + " (root info)").c_str());
      const double* x = N_VGetArrayPointer(y_.get());
      for (std::size_t i = 0; i < found_.size(); ++i)
        if (found_[i] != 0) {
          events.push_back({t, std::vector<double>(x, x + cb_.model->n), static_cast<int>(i), found_[i]});
          ++located_;
        }
      continue;
    }
    t_ = t;
    break;
  }
  double h = 0;
  check(last_step(&h), (call_ + " last step").c_str());
  t_prev_ = std::max(t_start, t_ - h);
  // the step size fell below round-off while the solver kept going (SUNDIALS 6.4.1 only warns)
  if (++chunk_steps_ >= kStepChunk) {
    chunk_steps_ = 0;
    chunk_warnings_ = cb_.capture.round_off_warnings;
  } else if (cb_.capture.round_off_warnings - chunk_warnings_ >= 10) {
    throw stalled_error(call_, prefix_, t_, cb_.recoverable_failures, cb_.capture);
  }
}

void SessionBase::dense(double t, double* out) const {
  check(interpolate(t, work_.get()), (call_ + " dense output").c_str());
  const double* w = N_VGetArrayPointer(work_.get());
  std::copy(w, w + cb_.model->n, out);
}

}  // namespace gyro::detail
