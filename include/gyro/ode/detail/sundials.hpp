#pragma once
// The C boundary of gyro's SUNDIALS drivers. The solvers' set-up, stepping and error reporting are compiled
// once in src/ behind SundialsSession; a model reaches them as a SundialsModel, a table of function pointers
// over raw double arrays. Only this table and SundialsIntegrator (the resumable integrator of the common
// interface) are instantiated per model type, so this header needs no SUNDIALS header.

#include <Eigen/Core>
#include <memory>
#include <type_traits>
#include <vector>

#include "gyro/ode/model.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

/// A model as the compiled drivers see it. Each function writes its result; a thrown exception is caught on the
/// compiled side (no exception crosses into C) and rethrown from the driver once SUNDIALS returns.
struct SundialsModel {
  int n = 0;                   ///< state size
  int n_events = 0;            ///< event functions (0: none)
  const void* model = nullptr; ///< the model object
  void (*rhs)(const void* model, double t, const double* x, double* dxdt) = nullptr;
  void (*jacobian)(const void* model, double t, const double* x, double* J) = nullptr;  ///< column-major, optional
  void (*events)(const void* model, double t, const double* x, double* g) = nullptr;    ///< optional
  void (*project)(const void* model, double t, const double* x, double* corr) = nullptr;  ///< corr = P(x) - x, optional
  std::vector<int> directions;  ///< per event: +1 rising, -1 falling, 0 both
};


/// A located root as the compiled drivers report it.
struct SundialsEvent {
  double t = 0;
  std::vector<double> x;
  int index = 0;
  int direction = 0;  ///< +1 rising, -1 falling
};

/// A SUNDIALS solver's memory for one integrator, created once (make_session in src/) and kept across calls:
/// context, vectors, tolerances, linear solver and root functions. Every SUNDIALS flag is checked; a failure is
/// a SolverError naming the call, its flag and the time.
class SundialsSession {
 public:
  virtual ~SundialsSession() = default;
  /// A new run from (t0, x0) (CVodeReInit / ERKStepReInit): statistics and step history start afresh.
  virtual void reset(double t0, const double* x0) = 0;
  /// The state jumps at time() (an input change): CVODE restarts at order 1, ERKStep keeps its step size.
  virtual void restart(const double* x) = 0;
  virtual void set_stop_time(double t) = 0;
  virtual double stop_time() const = 0;  ///< +inf when none is set
  /// One internal step, never past the stop time; roots located in it are appended to `events`.
  virtual void step(std::vector<SundialsEvent>& events) = 0;
  virtual double time() const = 0;           ///< the end of the last step
  virtual double previous_time() const = 0;  ///< its start
  virtual const double* state() const = 0;   ///< at time()
  virtual void dense(double t, double* out) const = 0;  ///< SUNDIALS' interpolant in the last step
  virtual SolveStats stats() const = 0;
  virtual long memory_creations() const = 0;  ///< how often solver memory was created (once per session)
};

template <class M>
SundialsModel sundials_model(const M& model) {
  using State = typename M::State;
  constexpr int N = M::kStateSize;
  SundialsModel s;
  s.n = N;
  s.model = &model;
  s.rhs = [](const void* m, double t, const double* x, double* dxdt) {
    const State xs = Eigen::Map<const State>(x);
    State dx;
    static_cast<const M*>(m)->rhs(t, xs, dx);
    Eigen::Map<State> out(dxdt);
    out = dx;
  };
  if constexpr (HasJacobian<M>)
    s.jacobian = [](const void* m, double t, const double* x, double* J) {
      const State xs = Eigen::Map<const State>(x);
      MatrixOf<M> jac;
      static_cast<const M*>(m)->jacobian(t, xs, jac);
      Eigen::Map<MatrixOf<M>> out(J);  // both column-major
      out = jac;
    };
  if constexpr (HasEvents<M>) {
    s.n_events = M::kEventCount;
    s.events = [](const void* m, double t, const double* x, double* g) {
      const State xs = Eigen::Map<const State>(x);
      EventVectorOf<M> gv;
      static_cast<const M*>(m)->events(t, xs, gv);
      Eigen::Map<EventVectorOf<M>> out(g);
      out = gv;
    };
    for (int i = 0; i < M::kEventCount; ++i) s.directions.push_back(model.event_direction(i));
  }
  if constexpr (HasProjection<M>)
    s.project = [](const void* m, double t, const double* x, double* corr) {
      const State xs = Eigen::Map<const State>(x);
      State p = xs;
      static_cast<const M*>(m)->project(t, p);
      Eigen::Map<State> out(corr);
      out = p - xs;
    };
  return s;
}



/// CVODE or ARKODE (by the options type) as a resumable integrator of the common interface; the solver memory
/// is created once and kept across calls (CvodeIntegrator, ArkodeIntegrator).
template <OdeModel M, class Options>
class SundialsIntegrator {
 public:
  static_assert(std::is_same_v<typename M::Scalar, double>,
                "the SUNDIALS drivers need a double model (SUNDIALS is built in double); use DOP853 for long double");
  using Scalar = double;
  using State = typename M::State;
  static constexpr int N = M::kStateSize;
  using EventType = Event<double, N>;

  /// @throws InvalidParameter for bad options.
  explicit SundialsIntegrator(M model, const Options& opt = {})
      : SundialsIntegrator(std::make_shared<const M>(std::move(model)), opt) {}
  /// Shares `model` (not null) with the caller.
  SundialsIntegrator(std::shared_ptr<const M> model, const Options& opt)
      : model_(require_model(std::move(model))), opt_(opt) {
    opt_.validate(N);
    table_ = std::make_unique<SundialsModel>(sundials_model(*model_));
    session_ = make_session(*table_, opt_);
  }

  /// Starts a run at (t0, x0); the stop time becomes +inf. @throws InvalidParameter for non-finite values.
  void reset(double t0, const State& x0) {
    validate_span(t0, x0, t0);
    session_->reset(t0, x0.data());
    events_.clear();
    sync();
  }
  /// No step goes past `t` (>= time()).
  void set_stop_time(double t) {
    require_stop_time(t, time());
    session_->set_stop_time(t);
  }
  double stop_time() const { return session_->stop_time(); }
  /// Replaces the state at time() (an input jump).
  void set_state(const State& x) {
    validate_span(time(), x, time());
    session_->restart(x.data());
    events_.clear();
    sync();
  }
  /// One internal step, never past the stop time; false, doing nothing, at the stop time.
  bool step() {
    if (time() >= stop_time()) return false;
    raw_.clear();
    session_->step(raw_);
    events_.clear();
    for (const auto& e : raw_) events_.push_back(EventType{e.t, Eigen::Map<const State>(e.x.data()), e.index, e.direction});
    sync();
    return true;
  }
  /// Steps until t lies in the last step (t <= the stop time); x(t) from SUNDIALS' interpolant.
  State advance_to(double t) {
    require_advance_target(t, previous_time(), stop_time());
    while (time() < t) step();
    return dense(t);
  }
  double time() const { return session_->time(); }
  double previous_time() const { return session_->previous_time(); }
  const State& state() const { return x_; }
  State dense(double t) const {
    if (t == time()) return x_;
    require_in_last_step(t, previous_time(), time());
    State out;
    session_->dense(t, out.data());
    return out;
  }
  const std::vector<EventType>& events() const { return events_; }
  SolveStats stats() const { return session_->stats(); }
  /// How often the solver memory was created: once, whatever the number of calls.
  long memory_creations() const { return session_->memory_creations(); }
  const M& model() const { return *model_; }
  const Options& options() const { return opt_; }

 private:
  void sync() { x_ = Eigen::Map<const State>(session_->state()); }

  std::shared_ptr<const M> model_;
  Options opt_;
  std::unique_ptr<SundialsModel> table_;  // stable address: the session points at it
  std::unique_ptr<SundialsSession> session_;
  State x_;
  std::vector<SundialsEvent> raw_;
  std::vector<EventType> events_;
};

/// integrate_cvode and integrate_arkode: the scheduler over a SundialsIntegrator of a model used in place.
template <OdeModel M, class Observer, class Options>
SolveResult<double, M::kStateSize> integrate_sundials(const M& model, double t0, const typename M::State& x0,
                                                      double t_end, Observer& observer, const Options& opt,
                                                      bool exact_outputs) {
  opt.validate(M::kStateSize);
  validate_span(t0, x0, t_end);
  Stopwatch clock;
  // non-owning: the model outlives this call
  SundialsIntegrator<M, Options> in(std::shared_ptr<const M>(std::shared_ptr<const M>(), &model), opt);
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  return run_schedule(in, t0, x0, t_end, observer, opt.output, exact_outputs, clock);
}

}  // namespace gyro::detail
