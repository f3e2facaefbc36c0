#pragma once
/// @file
/// The one output scheduler of gyro's run-to-end drivers: integrate_dop853, integrate_cvode and integrate_arkode
/// are this loop over their resumable integrators. Any type with
///   step() -> bool (one accepted step, false at the stop time), time(), state(), dense(t) inside the last step,
///   events() (those located in the last step, in time order), stats(), set_stop_time(t)
/// can be driven by it. Uniform outputs are t0 + k·dt, never accumulated; events come in time order with the
/// uniform outputs before them; every_step output reports every `every`-th accepted step; the end time is always
/// reported.

#include "gyro/ode/solve.hpp"

namespace gyro::detail {

/// Runs `in` (reset at (t0, x0)) to t_end, calling the observer as `out` says. With `exact_outputs` every uniform
/// output time becomes a stop time, so outputs are stepped to rather than interpolated (ARKODE's low-order
/// interpolant).
template <class Integrator, class Observer, class Scalar, class State>
SolveResult<Scalar, Integrator::N> run_schedule(Integrator& in, Scalar t0, const State& x0, Scalar t_end,
                                                Observer& observer, const OutputSchedule& out, bool exact_outputs,
                                                const Stopwatch& clock) {
  SolveResult<Scalar, Integrator::N> result{t0, x0, {}, Termination::reached_end};
  const auto finish = [&](Scalar t, const State& x, Termination why) {
    result.t = t;
    result.x = x;
    result.termination = why;
    result.stats = in.stats();
    result.stats.wall_seconds = clock.seconds();
    return result;
  };
  if (!notify_sample(observer, t0, x0)) return finish(t0, x0, Termination::observer_stop);
  if (t_end == t0) return finish(t0, x0, Termination::reached_end);
  const bool uniform = out.kind == OutputSchedule::Kind::uniform;
  long uniform_k = 1;  // the next uniform output: t0 + k dt
  const auto next_output = [&] { return t0 + Scalar(uniform_k) * Scalar(out.dt); };
  if (uniform && exact_outputs && next_output() < t_end) in.set_stop_time(next_output());
  Scalar t_stop = t0;
  State x_stop = x0;
  // the uniform outputs before `until` (and not past t_end) within the last step; false when the observer stops
  const auto uniform_before = [&](Scalar until) {
    for (;; ++uniform_k) {
      const Scalar to = next_output();
      if (to >= until || to > t_end) return true;
      const State xo = in.dense(to);
      if (!notify_sample(observer, to, xo)) {
        t_stop = to;
        x_stop = xo;
        return false;
      }
    }
  };
  long steps = 0;
  while (true) {
    if (!in.step()) {
      if (in.time() >= t_end) break;
      in.set_stop_time(uniform && exact_outputs && next_output() < t_end ? next_output() : t_end);
      continue;
    }
    ++steps;
    const bool last = in.time() >= t_end;
    for (const auto& e : in.events()) {
      if (uniform && !uniform_before(e.t)) return finish(t_stop, x_stop, Termination::observer_stop);
      if (!notify_event(observer, e)) return finish(e.t, e.x, Termination::event_stop);
    }
    bool sample = last;
    if (uniform) {
      if (!uniform_before(in.time())) return finish(t_stop, x_stop, Termination::observer_stop);
      if (exact_outputs && !last && in.time() == next_output()) {  // landed on an output time: report it
        if (!notify_sample(observer, in.time(), in.state()))
          return finish(in.time(), in.state(), Termination::observer_stop);
        ++uniform_k;
      }
    } else if (out.kind == OutputSchedule::Kind::every_step) {
      sample = sample || steps % out.every == 0;
    }
    if (sample && !notify_sample(observer, in.time(), in.state()))
      return finish(in.time(), in.state(), Termination::observer_stop);
    if (last) break;
  }
  return finish(in.time(), in.state(), Termination::reached_end);
}

}  // namespace gyro::detail
