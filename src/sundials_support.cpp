// The compiled part of gyro's SUNDIALS drivers: context ownership and error reporting.

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>

#include <cstdlib>

#include "gyro/ode/detail/sundials.hpp"

namespace gyro::detail {

void capture_sundials_error(int error_code, const char* module, const char* function, char* msg,
                            void* user_data) {
  auto* capture = static_cast<ErrorCapture*>(user_data);
  if (capture == nullptr) return;
  capture->message = std::string(module ? module : "?") + "::" + (function ? function : "?") + " (" +
                     std::to_string(error_code) + "): " + (msg ? msg : "");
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

SolverError sundials_error(const std::string& call, int flag, std::string (*name_of)(int), double t,
                           const ErrorCapture& capture) {
  return SolverError(call, name_of(flag), t, capture.message);
}

}  // namespace gyro::detail
