#pragma once
// RAII ownership of SUNDIALS objects, flag checking, and the C-boundary trampolines shared by the
// CVODE and ARKODE drivers. Compiled helpers live in src/sundials_support.cpp.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <Eigen/Core>
#include <cmath>
#include <exception>
#include <memory>
#include <string>

#include "gyro/errors.hpp"
#include "gyro/ode/model.hpp"

namespace gyro::detail {

/// Captures the last message SUNDIALS' error handler reported, so SolverError can quote it, and counts
/// the "t + h = t" warnings (the step size fell below round-off: the solver no longer advances).
struct ErrorCapture {
  std::string message;  ///< the last error
  std::string warning;  ///< the last warning
  long round_off_warnings = 0;
};
/// An error handler for CVodeSetErrHandlerFn / ERKStepSetErrHandlerFn; user_data is an ErrorCapture*.
void capture_sundials_error(int error_code, const char* module, const char* function, char* msg, void* user_data);
std::string cvode_flag_name(int flag);
std::string arkode_flag_name(int flag);

/// SUNContext owned for the lifetime of one integration.
class SunContext {
 public:
  SunContext();
  ~SunContext();
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;

/// Returns a SolverError for a failed call; `name_of` maps the flag to its SUNDIALS name.
SolverError sundials_error(const std::string& call, int flag, std::string (*name_of)(int), double t,
                           const ErrorCapture& capture);

/// A fixed-size Eigen view of a serial N_Vector.
template <int N>
Eigen::Map<Eigen::Matrix<realtype, N, 1>> view(N_Vector v) {
  return Eigen::Map<Eigen::Matrix<realtype, N, 1>>(N_VGetArrayPointer(v));
}

/// What the trampolines need: the model, and where an exception thrown by it is parked.
template <class M>
struct Callbacks {
  const M* model = nullptr;
  std::exception_ptr error;
  ErrorCapture capture;
  long recoverable_failures = 0;  ///< RHS calls that returned a non-finite derivative
};

/// A SUNDIALS solver called with a step budget: at most this many steps per call, so that the driver
/// can check between calls for a parked exception or a stalled solver.
inline constexpr long kStepChunk = 2000;

/// The error for a solver whose step size fell below round-off while it kept running (SUNDIALS 6.4.1
/// only warns "t + h = t ... will continue anyway" and would crawl on until max_steps). `prefix` is
/// "CV_" or "ARK_". A right-hand side that kept returning non-finite values is the usual cause.
SolverError stalled_error(const std::string& call, const std::string& prefix, double t, long recoverable_failures,
                          const ErrorCapture& capture);

/// RHS trampoline: 0 ok, +1 (recoverable: the solver retries with a smaller step) when the model
/// returned a non-finite derivative, -1 (fatal) when it threw; no exception crosses into C.
template <class M>
int rhs_trampoline(realtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks<M>*>(user_data);
  if (cb->error) return -1;  // an exception is parked: stay failed until the solver returns
  try {
    typename M::State x = view<M::kStateSize>(y);
    typename M::State dx;
    cb->model->rhs(t, x, dx);
    view<M::kStateSize>(ydot) = dx;
    if (dx.allFinite()) return 0;
    ++cb->recoverable_failures;
    return 1;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

template <class M>
int jacobian_trampoline(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                        N_Vector) noexcept;

template <class M>
int events_trampoline(realtype t, N_Vector y, realtype* gout, void* user_data) noexcept {
  auto* cb = static_cast<Callbacks<M>*>(user_data);
  try {
    typename M::State x = view<M::kStateSize>(y);
    EventVectorOf<M> g;
    cb->model->events(t, x, g);
    for (int i = 0; i < M::kEventCount; ++i) gout[i] = g[i];
    return 0;
  } catch (...) {
    cb->error = std::current_exception();
    return -1;
  }
}

}  // namespace gyro::detail
