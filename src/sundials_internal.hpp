#pragma once
// What src/cvode.cpp and src/arkode.cpp share: RAII ownership of SUNDIALS objects, the C callbacks that
// call a SundialsModel, error reporting, and the output / event loop. Private to the compiled library.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <exception>
#include <limits>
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

/// The window of the stall check: a solver that warned "t + h = t" 10 times within this many steps has stopped
/// advancing (SUNDIALS 6.4.1 only warns and would crawl on until max_steps).
inline constexpr long kStepChunk = 2000;

/// RHS callback: 0 ok, +1 (recoverable: the solver retries with a smaller step) for a non-finite
/// derivative, -1 (fatal) when the model threw; no exception crosses into C.
int rhs_callback(double t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
int events_callback(double t, N_Vector y, double* gout, void* user_data) noexcept;

/// What the CVODE and ARKODE sessions share: the context, the state vector and per-component tolerances, the
/// callbacks' user data, the step budget and the stall check, the stop time and root bookkeeping. A session
/// supplies only its solver's calls.
class SessionBase : public SundialsSession {
 public:
  SessionBase(const SundialsModel& model, long max_steps, std::string call, std::string prefix,
              std::string (*flag_name)(int), int too_much_work, int root_return);

  /// Creates the solver memory on the first call, re-initialises it on later ones.
  void reset(double t0, const double* x0) final;
  /// Re-initialises at time() with the state x; the counters go on.
  void restart(const double* x) final;
  void set_stop_time(double t) override;
  double stop_time() const override { return has_stop_ ? stop_ : std::numeric_limits<double>::infinity(); }
  void step(std::vector<SundialsEvent>& events) override;
  double time() const override { return t_; }
  double previous_time() const override { return t_prev_; }
  const double* state() const override { return N_VGetArrayPointer(y_.get()); }
  void dense(double t, double* out) const override;
  long memory_creations() const override { return creations_; }
  /// The solver's counters plus those carried over re-initialisations, and the events located.
  SolveStats stats() const override;

 protected:
  /// One CV_ONE_STEP / ARK_ONE_STEP call: its flag, the time returned in *t and the state in y_.
  virtual int solve_one_step(double* t) = 0;
  virtual int root_info(int* found) = 0;
  virtual int steps_taken(long* n) const = 0;
  virtual int last_step(double* h) const = 0;
  virtual int interpolate(double t, N_Vector out) const = 0;
  virtual int apply_stop_time(double t) = 0;
  /// The solver's own counters since its last (re)initialisation.
  virtual SolveStats raw_stats() const = 0;
  /// Creates and configures the solver memory at (t0, y_); re-initialises it at (t0, y_) for a new run; and for
  /// a state jump at (t_, y_), saying whether that resets the solver's counters.
  virtual void create(double t0) = 0;
  virtual int reinit(double t0) = 0;
  virtual int jump() = 0;
  virtual bool jump_resets_counters() const = 0;
  /// Checks a set-up or query call: rethrows a parked exception, turns a negative flag into a SolverError.
  void check(int flag, const char* call) const;

  SunContext ctx_;
  Callbacks cb_;
  NVectorPtr y_, atol_, work_;
  long max_steps_;
  std::string call_, prefix_;
  std::string (*flag_name_)(int);
  int too_much_work_, root_return_;
  double t_ = 0, t_prev_ = 0, stop_ = 0;
  bool has_stop_ = false;
  long creations_ = 0, chunk_steps_ = 0, chunk_warnings_ = 0, located_ = 0;
  SolveStats carried_;
  std::vector<int> found_;
};

}  // namespace gyro::detail
