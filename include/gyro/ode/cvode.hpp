#pragma once
/// @file
/// The CVODE driver: variable-order Adams (non-stiff, the default for oscillatory runs) or BDF (stiff),
/// with Newton iteration on a dense linear system (the model's analytic Jacobian when it has one) or
/// fixed-point iteration; root finding for the model's events; projection onto the model's invariant
/// manifold where the model supplies `project` (BDF only, a CVODE restriction).
///
/// SUNDIALS is built in double precision: this driver takes models with Scalar = double. The long
/// double reference path is integrate_dop853.

#include <cmath>
#include <string>

#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Options of integrate_cvode. Defaults in brackets.
struct CvodeOptions : IntegratorOptions {
  enum class Method { adams, bdf };
  enum class Iteration { newton, fixed_point };
  Method method = Method::adams;            ///< [adams]
  Iteration iteration = Iteration::newton;  ///< [newton, dense linear solver]
  int max_order = 0;                        ///< 0 = method maximum (Adams 12, BDF 5) [0]
  bool project = true;                      ///< use the model's `project` if it has one (BDF) [true]
  /// CVodeSetEtaFixedStepBounds: CVODE keeps h unchanged while the proposed ratio eta = h_new/h lies
  /// strictly inside (eta_min, eta_max) (SUNDIALS' default (0, 1.5)). Over many oscillation cycles a held
  /// step with t += h turns biased round-off into phase error; `long_run()` narrows the band so h keeps
  /// moving. SUNDIALS 6.4.1 silently replaces an eta_min outside [0, 1) or an eta_max <= 1 by its
  /// default (so (1, 1) is a no-op there): validate() rejects such values instead.
  double hold_step_eta_min = -1;  ///< in [0, 1), or < 0 for SUNDIALS' default 0 [-1]
  double hold_step_eta_max = -1;  ///< > 1, or < 0 for SUNDIALS' default 1.5 [-1]

  /// Adams with the long-run remedy on: h is held only while |eta - 1| < 1e-3.
  ///
  /// Measured on a harmonic oscillator (omega = 1, x0 = (1, 0), atol = rtol/100) with SUNDIALS 6.4.1,
  /// end error after 1e4 periods, rtol 1e-10 / 1e-11 / 1e-12 / 1e-13:
  ///   default bounds (0, 1.5):     1.3e-6 / 1.0e-6 / 2.0e-6 / 1.2e-6 (a floor, whatever the tolerance)
  ///   long_run (0.999, 1.001):     2.5e-6 / 3.2e-7 / 4.6e-8 / 1.1e-8 (falls with the tolerance)
  /// (tests/ode/cvode_test.cpp checks this at 2e3 periods, and at 1e4 in its [.slow] case.)
  /// At loose tolerances the default is as good or better: holding h keeps the steps smaller.
  static CvodeOptions long_run(double rtol, double atol) {
    CvodeOptions o;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    o.hold_step_eta_min = 0.999;
    o.hold_step_eta_max = 1.001;
    return o;
  }

  void validate(int n) const {
    validate_common(n);
    const int top = method == Method::adams ? 12 : 5;
    if (max_order < 0 || max_order > top)
      throw InvalidParameter("max_order", "0..." + std::to_string(top), std::to_string(max_order));
    if (hold_step_eta_min >= 0 && !(hold_step_eta_min < 1))
      throw InvalidParameter("hold_step_eta_min", "a value in [0, 1) (or < 0 for the default)",
                             detail::format_value(hold_step_eta_min));
    if (hold_step_eta_max >= 0 && !(hold_step_eta_max > 1))
      throw InvalidParameter("hold_step_eta_max", "a value > 1 (or < 0 for the default)",
                             detail::format_value(hold_step_eta_max));
    if (std::isnan(hold_step_eta_min) || std::isnan(hold_step_eta_max))
      throw InvalidParameter("hold_step_eta", "finite bounds", "nan");
  }
};

namespace detail {
/// CVODE's memory for one integrator (src/cvode.cpp); `model` must outlive it. Options validated by the caller.
std::unique_ptr<SundialsSession> make_session(const SundialsModel& model, const CvodeOptions& opt);
}  // namespace detail

/// CVODE as a resumable integrator (the interface of Dop853Integrator: reset, set_stop_time, step, advance_to,
/// dense, set_state, events, stats); the CVODE memory is created once and kept across calls, set_state
/// re-initialises it (CVodeReInit: order 1 and a new first step).
template <OdeModel M>
using CvodeIntegrator = detail::SundialsIntegrator<M, CvodeOptions>;

/// Integrates `model` from (t0, x0) to t_end with CVODE, calling `observer` as `options.output` says.
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError for any failed SUNDIALS call, naming the call, the flag and the time reached.
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate_cvode(const M& model, double t0, const typename M::State& x0, double t_end,
                                                   Observer&& observer = {}, const CvodeOptions& opt = {}) {
  return detail::integrate_sundials(model, t0, x0, t_end, observer, opt, false);
}

/// CVODE as the common `integrate(model, t0, x0, t_end, observer, options)` (driver-generic code picks it
/// by the options type).
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate(const M& model, double t0, const typename M::State& x0, double t_end,
                                             Observer&& observer, const CvodeOptions& opt) {
  return integrate_cvode(model, t0, x0, t_end, std::forward<Observer>(observer), opt);
}

}  // namespace gyro
