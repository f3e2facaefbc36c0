// The compiled part of gyro's SUNDIALS drivers: context ownership and error reporting.

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

#include <cstdlib>
#include <string_view>

#include "gyro/ode/detail/sundials.hpp"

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

}  // namespace gyro::detail
