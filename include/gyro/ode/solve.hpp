#pragma once
/// @file
/// What every driver shares: the output schedule, observers, events, tolerances and the result type.
///
/// A driver is a free function in Boost.Odeint's shape,
///   `integrate_xxx(model, t0, x0, t_end, observer, XxxOptions{...}) -> SolveResult<Scalar, N>`,
/// that calls `observer(t, x)` at the times the OutputSchedule asks for (and, if the observer has
/// one, `observer.on_event(event)` at each located event). Returning `false` from either stops the run.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/model.hpp"

namespace gyro {

/// When the observer is called. Uniform times are computed as t0 + k·dt, never accumulated.
struct OutputSchedule {
  enum class Kind { end_only, uniform, every_step };
  Kind kind = Kind::end_only;
  double dt = 0;   ///< uniform: spacing of output times [model time unit]
  long every = 1;  ///< every_step: call the observer on every `every`-th accepted step

  /// Only t0 and the final time.
  static OutputSchedule end_only() { return {}; }
  /// t0, t0 + dt, t0 + 2dt, ..., and the final time.
  static OutputSchedule uniform(double dt) { return {Kind::uniform, dt, 1}; }
  /// t0, then every `every`-th internal step, and the final time (decimated step output).
  static OutputSchedule every_step(long every = 1) { return {Kind::every_step, 0, every}; }

  void validate() const {
    if (kind == Kind::uniform) detail::require_positive("output dt", dt);
    if (kind == Kind::every_step && every < 1)
      throw InvalidParameter("output every", "an integer >= 1", std::to_string(every));
  }
};

/// Relative and absolute tolerances: scalar, or per component when `atol_vector` is not empty.
struct Tolerances {
  double rtol = 1e-8;               ///< relative tolerance (> 0)
  double atol = 1e-10;              ///< absolute tolerance (>= 0), used when atol_vector is empty
  std::vector<double> atol_vector;  ///< per-component absolute tolerances (size N), optional

  void validate(int n) const {
    detail::require_positive("rtol", rtol);
    if (rtol < 10 * std::numeric_limits<long double>::epsilon())
      throw InvalidParameter("rtol", "a value >= 1e-18 (below long double round-off)", detail::format_value(rtol));
    detail::require_non_negative("atol", atol);
    if (!atol_vector.empty()) {
      if (static_cast<int>(atol_vector.size()) != n)
        throw InvalidParameter("atol_vector", "size " + std::to_string(n),
                               "size " + std::to_string(atol_vector.size()));
      for (double a : atol_vector) detail::require_non_negative("atol_vector", a);
    }
  }
  double atol_of(int i) const { return atol_vector.empty() ? atol : atol_vector[static_cast<std::size_t>(i)]; }
};

/// The options every integrator has (Dop853Options, CvodeOptions and ArkodeOptions derive from it).
/// Defaults in brackets.
struct IntegratorOptions {
  Tolerances tolerances;           ///< [rtol 1e-8, atol 1e-10]
  OutputSchedule output;           ///< the run-to-end drivers' outputs [end_only]
  long max_steps = 1'000'000'000;  ///< steps over the run before SolverError (DOP853: rejected ones too) [1e9]
  double initial_step = 0;         ///< the first step; 0 = the integrator's own estimate [0]
  double max_step = 0;             ///< the largest step; 0 = unbounded [0]

  /// Checks these fields, the tolerances only for an adaptive method. @throws InvalidParameter naming the field.
  void validate_common(int n, bool adaptive = true) const {
    if (adaptive) tolerances.validate(n);
    output.validate();
    if (max_steps < 1) throw InvalidParameter("max_steps", "an integer >= 1", std::to_string(max_steps));
    detail::require_non_negative("initial_step", initial_step);
    detail::require_non_negative("max_step", max_step);
  }
};

/// A located event: g_index crossed zero in `direction` (+1 rising, -1 falling) at (t, x).
template <class Scalar, int N>
struct Event {
  Scalar t;
  Eigen::Matrix<Scalar, N, 1> x;
  int index;
  int direction;
};

/// Counters every driver fills in.
struct SolveStats {
  long steps = 0;                 ///< accepted steps
  long rhs_evals = 0;             ///< right-hand side evaluations (including any for Jacobians)
  long error_test_failures = 0;   ///< rejected steps
  long nonlinear_iterations = 0;  ///< CVODE only
  long nonlinear_failures = 0;    ///< CVODE only
  long jacobian_evals = 0;        ///< CVODE Newton only
  long events = 0;                ///< events located
  double wall_seconds = 0;        ///< time spent inside the driver
};

enum class Termination {
  reached_end,    ///< t_end was reached
  observer_stop,  ///< the observer returned false
  event_stop      ///< observer.on_event returned false
};

template <class Scalar, int N>
struct SolveResult {
  Scalar t;                       ///< time reached
  Eigen::Matrix<Scalar, N, 1> x;  ///< state at t
  SolveStats stats;
  Termination termination = Termination::reached_end;
};

/// An observer that ignores everything.
struct NoObserver {
  template <class Scalar, class State>
  void operator()(Scalar, const State&) const noexcept {}
};

/// Combines a sampling callable `(t, x)` and an event callable `(const Event&)` into one observer.
template <class Sample, class OnEvent>
struct CombinedObserver {
  Sample sample;
  OnEvent event;
  template <class Scalar, class State>
  auto operator()(Scalar t, const State& x) {
    return sample(t, x);
  }
  template <class E>
  auto on_event(const E& e) {
    return event(e);
  }
};
template <class Sample, class OnEvent>
CombinedObserver<std::decay_t<Sample>, std::decay_t<OnEvent>> observe(Sample&& s, OnEvent&& e) {
  return {std::forward<Sample>(s), std::forward<OnEvent>(e)};
}

/// Adds event functions to a model: `g(t, x, gvec)` with `directions[i]` in {-1, 0, +1}. The model and g are
/// held by value, so a temporary argument cannot leave them dangling.
template <OdeModel M, int NumEvents, class G>
class WithEvents {
 public:
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  static constexpr int kStateSize = M::kStateSize;
  static constexpr int kEventCount = NumEvents;

  WithEvents(M model, G g, std::array<int, NumEvents> directions)
      : model_(std::move(model)), g_(std::move(g)), directions_(directions) {}
  void rhs(Scalar t, const State& x, State& dxdt) const { model_.rhs(t, x, dxdt); }
  void events(Scalar t, const State& x, Eigen::Matrix<Scalar, NumEvents, 1>& g) const { g_(t, x, g); }
  int event_direction(int i) const { return directions_[static_cast<std::size_t>(i)]; }
  const M& model() const { return model_; }

 private:
  M model_;
  G g_;
  std::array<int, NumEvents> directions_;
};
template <int NumEvents, OdeModel M, class G>
WithEvents<M, NumEvents, G> with_events(const M& model, G g, std::array<int, NumEvents> directions) {
  return WithEvents<M, NumEvents, G>(model, std::move(g), directions);
}

namespace detail {

/// Calls observer(t, x); a void observer means "continue".
template <class Obs, class Scalar, class State>
bool notify_sample(Obs& obs, Scalar t, const State& x) {
  if constexpr (std::is_void_v<decltype(obs(t, x))>) {
    obs(t, x);
    return true;
  } else {
    return static_cast<bool>(obs(t, x));
  }
}

/// Calls observer.on_event(e) if the observer has one; otherwise events only get counted.
template <class Obs, class E>
bool notify_event(Obs& obs, const E& e) {
  if constexpr (requires { obs.on_event(e); }) {
    if constexpr (std::is_void_v<decltype(obs.on_event(e))>) {
      obs.on_event(e);
      return true;
    } else {
      return static_cast<bool>(obs.on_event(e));
    }
  } else {
    return true;
  }
}

/// Checks the arguments every driver receives.
template <class Scalar, class State>
void validate_span(Scalar t0, const State& x0, Scalar t_end) {
  require_finite("t0", t0);
  require_finite("t_end", t_end);
  if (!(t_end >= t0)) throw InvalidParameter("t_end", "t_end >= t0 = " + format_value(t0), format_value(t_end));
  for (int i = 0; i < x0.size(); ++i)
    if (!std::isfinite(static_cast<long double>(x0[i])))
      throw InvalidParameter("x0[" + std::to_string(i) + "]", "a finite value", format_value(x0[i]));
}

/// Wall-clock timer for SolveStats::wall_seconds.
class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// The checks every resumable integrator (Dop853Integrator, CvodeIntegrator, ArkodeIntegrator) makes of its calls.
template <class Pointer>
Pointer require_model(Pointer p) {
  if (!p) throw InvalidParameter("model", "a model", "a null pointer");
  return p;
}
/// A stop time must be finite and not behind the current time.
template <class Scalar>
void require_stop_time(Scalar t, Scalar now) {
  require_finite("stop time", t);
  if (!(t >= now))
    throw InvalidParameter("stop time", "a time >= the current time " + format_value(now), format_value(t));
}
/// advance_to(t): t from the start of the last step up to the stop time.
template <class Scalar>
void require_advance_target(Scalar t, Scalar step_start, Scalar stop) {
  require_finite("t", t);
  if (!(t >= step_start && t <= stop))
    throw InvalidParameter("t", "a time in [" + format_value(step_start) + ", stop time " + format_value(stop) + "]",
                           format_value(t));
}
/// dense(t): t inside the last step.
template <class Scalar>
void require_in_last_step(Scalar t, Scalar step_start, Scalar step_end) {
  if (!(t >= step_start && t <= step_end))
    throw InvalidParameter("t", "a time in the last step [" + format_value(step_start) + ", " + format_value(step_end) +
                                    "]",
                           format_value(t));
}

}  // namespace detail
}  // namespace gyro
