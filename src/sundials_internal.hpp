#pragma once
// What src/cvode.cpp and src/arkode.cpp share: RAII ownership of SUNDIALS objects, the C callbacks that
// call a SundialsModel, error reporting, and the output / event loop. Private to the compiled library.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <exception>
#include <memory>
#include <string>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

/// The last message SUNDIALS' error handler reported, so SolverError can quote it, and the count of
/// "t + h = t" warnings (the step size fell below round-off: the solver no longer advances).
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

/// A serial N_Vector holding a copy of x[0..n).
NVectorPtr make_vector(int n, const double* x, SUNContext ctx);

/// A failed call as a SolverError; `name_of` maps the flag to its SUNDIALS name.
SolverError sundials_error(const std::string& call, int flag, std::string (*name_of)(int), double t,
                           const ErrorCapture& capture);

/// A solver whose step size fell below round-off while it kept running (SUNDIALS 6.4.1 only warns
/// "t + h = t ... will continue anyway" and would crawl on until max_steps). `prefix` is "CV_" or "ARK_".
SolverError stalled_error(const std::string& call, const std::string& prefix, double t, long recoverable_failures,
                          const ErrorCapture& capture);

/// The SUNDIALS user data: the model, and where an exception thrown by it is parked until the solver returns.
struct Callbacks {
  const SundialsModel* model = nullptr;
  std::exception_ptr error;
  ErrorCapture capture;
  long recoverable_failures = 0;  ///< RHS calls that returned a non-finite derivative
};

/// A SUNDIALS solver called with a step budget: at most this many steps per call, so that the driver can
/// check between calls for a parked exception or a stalled solver.
inline constexpr long kStepChunk = 2000;

/// RHS callback: 0 ok, +1 (recoverable: the solver retries with a smaller step) for a non-finite
/// derivative, -1 (fatal) when the model threw; no exception crosses into C.
int rhs_callback(double t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
int events_callback(double t, N_Vector y, double* gout, void* user_data) noexcept;

/// A backend of the output loop: the few calls in which CVODE and ARKODE differ, and their flag constants.
struct SundialsBackend {
  virtual ~SundialsBackend() = default;
  virtual long steps() = 0;                          ///< steps taken so far
  virtual void set_step_budget(long n) = 0;          ///< most steps the next solve() may take
  virtual int solve(double tout, bool one_step, double* t) = 0;  ///< CVode / ERKStepEvolve
  virtual int root_info(int* found) = 0;
  long max_steps = 0;                                ///< over the whole run
  int too_much_work = 0, root_return = 0;
  std::string call;                                  ///< "CVode" or "ERKStepEvolve"
  std::string prefix;                                ///< "CV_" or "ARK_"
  std::string (*flag_name)(int) = nullptr;
};

/// Advances towards tout (one internal step when one_step) in chunks of kStepChunk steps: between chunks, a
/// parked exception is rethrown by the loop and a solver whose step fell below round-off (it only warns, then
/// crawls on) is stopped with a SolverError.
int evolve(SundialsBackend& backend, Callbacks& cb, double tout, bool one_step, double* t);

/// The output / event loop shared by CVODE and ARKODE: calls the observer as `output` says, reports
/// events, and returns why it stopped; t is the time reached and y the state there.
Termination sundials_loop(SundialsBackend& backend, const OutputSchedule& output, double t0, double t_end,
                          N_Vector y, const SundialsObserver& observer, Callbacks& cb, SolveStats& stats, double& t);

}  // namespace gyro::detail
