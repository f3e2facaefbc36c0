#pragma once
// The output / event loop shared by the CVODE and ARKODE drivers. A backend supplies
//   evolve(tout, one_step, &t) -> flag, root_info(int*) -> flag, and its flag constants.

#include <array>
#include <string>
#include <vector>

#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

struct SundialsFlags {
  int success, tstop_return, root_return;
};

template <OdeModel M, class Observer, class Evolve, class RootInfo>
Termination sundials_loop(const M& model, const OutputSchedule& output, double t0, double t_end, N_Vector y,
                          Observer& observer, Evolve&& evolve, RootInfo&& root_info, SundialsFlags flags,
                          Callbacks<M>& cb, const std::string& call, std::string (*flag_name)(int), SolveStats& stats,
                          double& t) {
  constexpr int N = M::kStateSize;
  using State = typename M::State;
  (void)model;
  t = t0;
  if (!notify_sample(observer, t0, State(view<N>(y)))) return Termination::observer_stop;
  long k = 1, steps_taken = 0;
  while (t < t_end) {
    const bool one_step = output.kind == OutputSchedule::Kind::every_step;
    double tout = t_end;
    if (output.kind == OutputSchedule::Kind::uniform) {
      tout = t0 + static_cast<double>(k) * output.dt;
      if (tout > t_end) tout = t_end;
    }
    const int flag = evolve(tout, one_step, &t);
    if (cb.error) std::rethrow_exception(cb.error);
    if (flag < 0) throw sundials_error(call, flag, flag_name, t, cb.capture);
    if (flag == flags.root_return) {
      if constexpr (HasEvents<M>) {
        std::array<int, M::kEventCount> found{};
        if (int f = root_info(found.data()); f < 0)
          throw sundials_error(call + " (root info)", f, flag_name, t, cb.capture);
        for (int i = 0; i < M::kEventCount; ++i) {
          if (found[static_cast<std::size_t>(i)] == 0) continue;
          ++stats.events;
          const Event<double, N> e{t, State(view<N>(y)), i, found[static_cast<std::size_t>(i)]};
          if (!notify_event(observer, e)) return Termination::event_stop;
        }
      }
      continue;
    }
    const bool at_end = t >= t_end;
    if (output.kind == OutputSchedule::Kind::uniform) {
      // report the exact grid time t0 + k dt, not an accumulated one
      const double ts = at_end ? t_end : tout;
      if (!notify_sample(observer, ts, State(view<N>(y)))) return Termination::observer_stop;
      ++k;
    } else if (one_step) {
      ++steps_taken;
      if (at_end || steps_taken % output.every == 0)
        if (!notify_sample(observer, t, State(view<N>(y)))) return Termination::observer_stop;
    } else if (at_end) {
      if (!notify_sample(observer, t, State(view<N>(y)))) return Termination::observer_stop;
    }
  }
  return Termination::reached_end;
}

/// The event directions of a model, in SUNDIALS' convention (+1 rising, -1 falling, 0 both).
template <class M>
std::vector<int> event_directions(const M& model) {
  std::vector<int> d;
  if constexpr (HasEvents<M>)
    for (int i = 0; i < M::kEventCount; ++i) d.push_back(model.event_direction(i));
  return d;
}

}  // namespace gyro::detail
