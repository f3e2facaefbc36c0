#pragma once
/// @file
/// Integration across breakpoints: for a model whose right-hand side is smooth only between given times (a
/// ship's manoeuvre starting, a speed change ending), no step may straddle one, or the error control pays for
/// the kink with a cascade of rejected steps and the dense output interpolates across it. Each breakpoint is a
/// stop time of one resumable integrator: it steps exactly onto it and restarts there (set_state: the same
/// state, the step size kept), so a restart costs one derivative and no fresh step-size estimate. Output times
/// only read the dense output; they never cut a step.
///
///  - integrate_piecewise: a run to t_end with uniform outputs (DOP853), run_schedule with breakpoints;
///  - advance_across: advance_to for a simulator that steps any resumable integrator on its own clock.

#include <algorithm>
#include <limits>
#include <memory>
#include <span>

#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Integrates `model` from (t0, x0) to t_end with DOP853 (`opt`'s tolerances and step limits, for the whole
/// run; its output schedule is set here), never stepping across a time in `breakpoints` (ascending; those
/// outside (t0, t_end) are ignored), and calls observer(t, x) at t0, at t0 + k·dt (k = 1, 2, ..., the times
/// computed from k, not accumulated; from the dense output, or the state where a step ends on them) and at
/// t_end. The observer may return false to stop. Returns the number of observer calls. With `checkpoints`, the run
/// is checkpointed between steps or resumed from a checkpoint (ScheduleCheckpoints, gyro/ode/schedule.hpp).
/// @throws InvalidParameter for a bad span, dt_out, breakpoints or options; SolverError when a step fails.
template <OdeModel M, class Observer>
long integrate_piecewise(const M& model, typename M::Scalar t0, const typename M::State& x0, typename M::Scalar t_end,
                         double dt, Observer&& observer, Dop853Options opt,
                         std::span<const double> breakpoints = {}, const ScheduleCheckpoints* checkpoints = nullptr) {
  using S = typename M::Scalar;
  detail::validate_span(t0, x0, t_end);
  detail::require_positive("dt_out", dt);
  detail::require_breakpoints(breakpoints);
  opt.output = OutputSchedule::uniform(dt);
  opt.validate(M::kStateSize);
  const detail::Stopwatch clock;
  // non-owning: the model outlives this call
  Dop853Integrator<M> in(std::shared_ptr<const M>(std::shared_ptr<const M>(), &model), opt);
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  long outputs = 0;
  auto counted = [&](S t, const typename M::State& x) {
    ++outputs;
    return detail::notify_sample(observer, t, x);
  };
  detail::run_schedule(in, t0, x0, t_end, counted, opt.output, false, clock, breakpoints, checkpoints);
  return outputs;
}

/// advance_to(t) for a resumable integrator (Dop853Integrator, CvodeIntegrator, ArkodeIntegrator) whose model's
/// right-hand side is not smooth at `breakpoints` (ascending): no step crosses one. Each breakpoint in
/// (time(), t) is made the stop time, stepped onto exactly and restarted on (set_state); the last steps, up to
/// t, stop at the next breakpoint after t at the latest. Returns x(t) from the dense output of a step that lies
/// between two breakpoints (the state itself when a step ends at t).
///
/// The caller's stop time is kept: it bounds every step as before and is put back on return, so a later
/// advance_to or advance_across beyond the next breakpoint works (an infinite one, i.e. none, comes back as the
/// largest finite time, which bounds nothing: set_stop_time takes finite times only). A plain step() or
/// advance_to() after it may cross a breakpoint again; a simulator that steps across breakpoints calls this.
/// A breakpoint the last step ended on is restarted on lazily, when the next call steps beyond it, so targets
/// inside that step still read its dense output. Hence calling it for t1 < t2 < ... < tn takes the same steps,
/// and returns the same numbers bit for bit, as calling it once for tn and reading the others on the way (each
/// call sets the same stop times: the next breakpoint after the current time, bounded by the caller's).
/// @throws InvalidParameter for unsorted breakpoints or a t outside [previous_time(), stop time] (nothing is
///         changed then); SolverError from the steps.
template <class Integrator>
auto advance_across(Integrator& in, typename Integrator::Scalar t, std::span<const double> breakpoints) ->
    typename Integrator::State {
  using S = typename Integrator::Scalar;
  detail::require_breakpoints(breakpoints);
  const S stop = in.stop_time();
  detail::require_advance_target(t, in.previous_time(), stop);
  const S bound = std::min(stop, std::numeric_limits<S>::max());  // the caller's stop time, finite
  while (t > in.time()) {
    if (detail::on_breakpoint_unrestarted(in, breakpoints)) in.set_state(in.state());
    const S b = detail::next_breakpoint(breakpoints, in.time());
    if (b < t) {  // a breakpoint before t (and so before the stop time): step exactly onto it
      in.set_stop_time(b);
      while (in.step()) {
      }
      continue;
    }
    in.set_stop_time(std::min(b, bound));  // the last steps: not beyond the next breakpoint
    const auto x = in.advance_to(t);
    in.set_stop_time(bound);
    return x;
  }
  return in.dense(t);
}

}  // namespace gyro
