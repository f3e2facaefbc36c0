#pragma once
/// @file
/// The one output scheduler of gyro's run-to-end drivers: integrate_dop853, integrate_cvode and integrate_arkode
/// are this loop over their resumable integrators. Any type with
///   step() -> bool (one accepted step, false at the stop time), time(), state(), dense(t) inside the last step,
///   events() (those located in the last step, in time order), stats(), set_stop_time(t)
/// (with breakpoints also previous_time() and set_state(x)) can be driven by it. Uniform outputs are t0 + k·dt, never accumulated; events come in time order with the
/// uniform outputs before them; every_step output reports every `every`-th accepted step; the end time is always
/// reported. Breakpoints (times where the right-hand side is not smooth) are stop times: the integrator steps
/// exactly onto each and restarts there (set_state), so no step and no dense output spans one.
/// Checkpoints (ScheduleCheckpoints): at each step boundary the loop's complete state can be saved, and a loop
/// given such bytes continues from them bit for bit (integrators with save()/restore(): DOP853, Taylor).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/saved_state.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// What a checkpoint asks at a step boundary of run_schedule.
enum class CheckpointAction { none, save, save_and_stop, stop };

/// Checkpoints of a run_schedule loop (the CLI's --checkpoint/--resume). At every step boundary (every output and
/// event of the step reported) `due(t)` is asked; for save or save_and_stop, `save` gets the loop's complete state
/// (its place in the output schedule, then the integrator's save()); save_and_stop and stop end the run there
/// (Termination::observer_stop at that step's end). A loop given those bytes as `resume`, over an integrator of
/// the same model and options, restores them and continues as the saving loop did: the same steps, outputs and
/// events, bit for bit (no output at t0 then: the saving loop reported it). A checkpoint is a boundary between
/// two steps, not a moment inside one, so where it falls never changes the run.
struct ScheduleCheckpoints {
  std::vector<unsigned char> resume;                             ///< empty: a fresh run
  std::function<CheckpointAction(double t)> due;                 ///< none: no checkpoints
  std::function<void(std::vector<unsigned char> state)> save;    ///< called when due() asks
};

}  // namespace gyro

namespace gyro::detail {

/// Breakpoints must be finite and ascending (equal neighbours are allowed: one restart).
/// @throws InvalidParameter naming "breakpoints".
inline void require_breakpoints(std::span<const double> breakpoints) {
  for (std::size_t i = 0; i < breakpoints.size(); ++i) {
    require_finite("breakpoints", breakpoints[i]);
    if (i > 0 && breakpoints[i] < breakpoints[i - 1])
      throw InvalidParameter("breakpoints", "times in ascending order",
                             format_value(breakpoints[i - 1]) + " before " + format_value(breakpoints[i]));
  }
}

/// The first breakpoint after t, or +inf.
template <class Scalar>
Scalar next_breakpoint(std::span<const double> breakpoints, Scalar t) {
  const auto it = std::upper_bound(breakpoints.begin(), breakpoints.end(), t,
                                   [](Scalar a, double b) { return a < Scalar(b); });
  return it == breakpoints.end() ? std::numeric_limits<Scalar>::infinity() : Scalar(*it);
}

/// True when `in` has stepped onto a breakpoint and not yet restarted there (a restart leaves the last step
/// empty: previous_time() == time()).
template <class Integrator>
bool on_breakpoint_unrestarted(const Integrator& in, std::span<const double> breakpoints) {
  using Scalar = std::decay_t<decltype(in.time())>;
  const Scalar t = in.time();
  return in.previous_time() < t && std::binary_search(breakpoints.begin(), breakpoints.end(), t,
                                                      [](auto a, auto b) { return Scalar(a) < Scalar(b); });
}

/// Runs `in` (reset at (t0, x0)) to t_end, calling the observer as `out` says. With `exact_outputs` every uniform
/// output time becomes a stop time, so outputs are stepped to rather than interpolated (ARKODE's low-order
/// interpolant). Every time in `breakpoints` (ascending; see require_breakpoints) inside (t0, t_end) is a stop time
/// too: the integrator lands on it, an output due there is reported from the state, and it restarts there with
/// set_state (same state, step size kept), so the next step's derivative and dense output are the right-hand
/// side's beyond the breakpoint.
template <class Integrator, class Observer, class Scalar, class State>
SolveResult<Scalar, Integrator::N> run_schedule(Integrator& in, Scalar t0, const State& x0, Scalar t_end,
                                                Observer& observer, const OutputSchedule& out, bool exact_outputs,
                                                const Stopwatch& clock, std::span<const double> breakpoints = {},
                                                const ScheduleCheckpoints* checkpoints = nullptr) {
  SolveResult<Scalar, Integrator::N> result{t0, x0, {}, Termination::reached_end};
  const auto finish = [&](Scalar t, const State& x, Termination why) {
    result.t = t;
    result.x = x;
    result.termination = why;
    result.stats = in.stats();
    result.stats.wall_seconds = clock.seconds();
    return result;
  };
  const bool uniform = out.kind == OutputSchedule::Kind::uniform;
  // the loop's place: the next uniform output t0 + k dt, and the steps taken (every_step output)
  std::int64_t uniform_k = 1, steps = 0;
  static constexpr char kMagic[8] = {'g', 'y', 'r', 'o', 'S', 'C', 'H', 'D'};
  const bool resumed = checkpoints && !checkpoints->resume.empty();
  if (resumed) {
    if constexpr (requires { in.restore(checkpoints->resume); }) {
      const auto& b = checkpoints->resume;
      SavedStateReader r(b);
      char magic[sizeof kMagic] = {};
      if (b.size() >= sizeof magic) r.raw(magic, sizeof magic);
      if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
        throw InvalidParameter("saved state", "bytes from a run_schedule checkpoint", "other bytes");
      r.get(uniform_k);
      r.get(steps);
      in.restore(std::vector<unsigned char>(b.end() - static_cast<std::ptrdiff_t>(r.left()), b.end()));
    } else {
      throw InvalidParameter("checkpoint", "an integrator with save() and restore()", "one without");
    }
  } else {
    if (!notify_sample(observer, t0, x0)) return finish(t0, x0, Termination::observer_stop);
    if (t_end == t0) return finish(t0, x0, Termination::reached_end);
  }
  const auto next_output = [&] { return t0 + Scalar(uniform_k) * Scalar(out.dt); };
  // the next stop before t_end: an exact output time or a breakpoint (t_end itself is the caller's stop time)
  const auto next_stop = [&] {
    Scalar s = std::min(t_end, next_breakpoint(breakpoints, in.time()));
    if (uniform && exact_outputs && next_output() < s) s = next_output();
    return s;
  };
  if (!resumed && next_stop() < t_end) in.set_stop_time(next_stop());  // a restored integrator has its own
  // at a step boundary: a checkpoint if one is due; true when it ends the run
  const auto checkpoint = [&]() -> bool {
    if (!checkpoints || !checkpoints->due) return false;
    const CheckpointAction a = checkpoints->due(static_cast<double>(in.time()));
    if (a == CheckpointAction::none) return false;
    if (a == CheckpointAction::stop) return true;
    if constexpr (requires { in.save(); }) {
      SavedStateWriter w;
      w.raw(kMagic, sizeof kMagic);
      w.put(uniform_k);
      w.put(steps);
      const auto s = in.save();
      w.raw(s.data(), s.size());
      auto bytes = w.take();
      checkpoints->save(std::move(bytes));
    } else {
      throw InvalidParameter("checkpoint", "an integrator with save() and restore()", "one without");
    }
    return a == CheckpointAction::save_and_stop;
  };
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
  while (true) {
    if (!in.step()) {
      if (in.time() >= t_end) break;
      if (on_breakpoint_unrestarted(in, breakpoints)) in.set_state(in.state());
      in.set_stop_time(next_stop());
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
      // landed on an output time (a stop time when exact, or a breakpoint before the restart): report it
      if (!last && in.time() == next_output() && (exact_outputs || on_breakpoint_unrestarted(in, breakpoints))) {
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
    if (checkpoint()) return finish(in.time(), in.state(), Termination::observer_stop);
  }
  return finish(in.time(), in.state(), Termination::reached_end);
}

}  // namespace gyro::detail
