#pragma once
/// @file
/// DOP853 across breakpoints: for a model whose inputs are smooth only between given times (a ship's
/// manoeuvre starting, a speed change ending), no step may straddle one, or the error control pays for the
/// kink with a cascade of rejected steps and the dense output interpolates across it. The run is split at
/// every breakpoint and at every output time t0 + k·dt; each piece starts with the step size the previous
/// one settled on (its mean step), so a restart costs no fresh step-size estimate.

#include <algorithm>
#include <span>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Integrates `model` from (t0, x0) to t_end with DOP853 (`opt`'s tolerances, step limits; its output and
/// initial step are set here), never stepping across a time in `breakpoints` (sorted ascending), and calls
/// observer(t, x) at t0, t0 + k·dt and t_end. The observer may return false to stop.
/// Returns the number of observer calls.
/// @throws InvalidParameter for a bad span, dt or options; SolverError when a piece fails.
template <OdeModel M, class Observer>
long integrate_piecewise(const M& model, typename M::Scalar t0, const typename M::State& x0, typename M::Scalar t_end,
                         double dt, Observer&& observer, Dop853Options opt,
                         std::span<const double> breakpoints = {}) {
  using S = typename M::Scalar;
  detail::validate_span(t0, x0, t_end);
  detail::require_positive("dt_out", dt);
  opt.output = OutputSchedule::end_only();
  opt.validate(M::kStateSize);
  if (!std::is_sorted(breakpoints.begin(), breakpoints.end()))
    throw InvalidParameter("breakpoints", "times in ascending order", "an unsorted list");

  typename M::State x = x0;
  long outputs = 1;
  if (!detail::notify_sample(observer, t0, x) || t_end == t0) return outputs;
  const double a0 = static_cast<double>(t0), a_end = static_cast<double>(t_end);
  double h_guess = 0;
  std::size_t ib = 0;
  for (long k = 1;; ++k) {
    const double tk = std::min(a0 + static_cast<double>(k) * dt, a_end);
    double a = a0 + static_cast<double>(k - 1) * dt;
    while (a < tk) {
      while (ib < breakpoints.size() && breakpoints[ib] <= a) ++ib;
      const double b = (ib < breakpoints.size() && breakpoints[ib] < tk) ? breakpoints[ib] : tk;
      opt.initial_step = h_guess > 0 ? std::min(h_guess, b - a) : 0;
      const auto res = integrate_dop853(model, S(a), x, S(b), NoObserver{}, opt);
      if (res.stats.steps > 1) h_guess = (b - a) / static_cast<double>(res.stats.steps - 1);
      x = res.x;
      a = b;
    }
    ++outputs;
    if (!detail::notify_sample(observer, S(tk), x)) break;
    if (tk >= a_end) break;
  }
  return outputs;
}

}  // namespace gyro
