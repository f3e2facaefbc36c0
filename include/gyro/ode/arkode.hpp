#pragma once
/// @file
/// The ARKODE ERKStep driver with SUNDIALS' high-order explicit tables.
///
/// Two defects of SUNDIALS 6.4.1 are handled here:
///  - ERKStep treats a table with c[s-1] = 1 as first-same-as-last even when its last row of A is not b
///    (fixed upstream in 6.7.0): Verner 8(5)6 then runs at order 3 and Fehlberg 13(7)8 at order 7.
///    Installing a (no-op) step post-processing function disables the faulty reuse: the driver does so
///    (`fsal_workaround`, on by default) for the tables that need it, i.e. not for Dormand–Prince 7(4)5,
///    which is truly first-same-as-last and keeps its saved stage. tests/ode/arkode_test.cpp measures
///    the orders with the workaround on and off.
///  - ERKStep holds h fixed while the proposed ratio stays in [1, 1.5] and sums t += h; over many
///    oscillation cycles the biased round-off becomes a phase error. `long_run()` sets
///    ERKStepSetFixedStepBounds(1, 1) so h keeps adapting.
/// SUNDIALS is built in double precision: models with Scalar = double only.

#include <cmath>
#include <string>

#include "gyro/ode/detail/sundials.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

/// Options of integrate_arkode. Defaults in brackets.
struct ArkodeOptions : IntegratorOptions {
  enum class Table {
    fehlberg_13_7_8,       ///< ARKODE_FEHLBERG_13_7_8, order 8
    verner_8_5_6,          ///< ARKODE_VERNER_8_5_6, order 6
    dormand_prince_7_4_5,  ///< ARKODE_DORMAND_PRINCE_7_4_5, order 5
  };
  Table table = Table::fehlberg_13_7_8;  ///< [fehlberg_13_7_8]
  double fixed_step = 0;                 ///< > 0: constant steps, no error control [0]
  /// Uniform output: step exactly to each output time instead of interpolating. ERKStep's interpolant
  /// has degree <= 5, far below the tables' orders: interpolated outputs at rtol 1e-10 are ~5e-7 off
  /// (measured on the unit oscillator), stepped ones as accurate as the steps. [true]
  bool exact_output = true;
  bool fsal_workaround = true;  ///< no-op post-processing fn where the table needs it (file comment) [true]
  /// ERKStepSetFixedStepBounds: h is held while eta = h_new/h lies in [lb, ub] (SUNDIALS' default
  /// [1, 1.5]); 6.4.1 silently ignores bounds with lb > 1 or ub < 1, so validate() rejects them.
  double hold_step_lb = -1;  ///< <= 1, or < 0 for SUNDIALS' default 1 [-1]
  double hold_step_ub = -1;  ///< >= 1, or < 0 for SUNDIALS' default 1.5 [-1]

  /// The given table with the long-run remedy on: h is held only when eta is exactly 1.
  ///
  /// Measured on a harmonic oscillator (omega = 1, x0 = (1, 0), atol = rtol/100), Fehlberg 13(7)8 with
  /// SUNDIALS 6.4.1, end error after 1e4 periods, rtol 1e-10 / 1e-11 / 1e-12 / 1e-13:
  ///   default bounds [1, 1.5]:  2.6e-7 / 2.2e-7 / 4.0e-7 / 3.5e-7 (a floor)
  ///   long_run [1, 1]:          1.1e-6 / 1.1e-7 / 1.2e-8 / 5.8e-10 (falls with the tolerance)
  /// (tests/ode/arkode_test.cpp checks this at 2e3 periods, and at 1e4 in its [.slow] case.)
  static ArkodeOptions long_run(Table table, double rtol, double atol) {
    ArkodeOptions o;
    o.table = table;
    o.tolerances.rtol = rtol;
    o.tolerances.atol = atol;
    o.hold_step_lb = 1.0;
    o.hold_step_ub = 1.0;
    return o;
  }
  /// The classical order of the table.
  static int order(Table t) {
    switch (t) {
      case Table::fehlberg_13_7_8:
        return 8;
      case Table::verner_8_5_6:
        return 6;
      case Table::dormand_prince_7_4_5:
        return 5;
    }
    return 0;
  }

  void validate(int n) const {
    validate_common(n, fixed_step == 0);
    detail::require_non_negative("fixed_step", fixed_step);
    if (std::isnan(hold_step_lb) || std::isnan(hold_step_ub))
      throw InvalidParameter("hold_step", "finite bounds", "nan");
    if (hold_step_lb > 1)
      throw InvalidParameter("hold_step_lb", "a value <= 1 (or < 0 for the default)",
                             detail::format_value(hold_step_lb));
    if (hold_step_ub >= 0 && hold_step_ub < 1)
      throw InvalidParameter("hold_step_ub", "a value >= 1 (or < 0 for the default)",
                             detail::format_value(hold_step_ub));
  }
};

namespace detail {
/// ERKStep's memory for one integrator (src/arkode.cpp); `model` must outlive it. Options validated by the caller.
std::unique_ptr<SundialsSession> make_session(const SundialsModel& model, const ArkodeOptions& opt);
}  // namespace detail

/// ARKODE ERKStep as a resumable integrator (the interface of Dop853Integrator); the memory is created once,
/// set_state resets the state keeping the step size (ERKStepReset).
template <OdeModel M>
using ArkodeIntegrator = detail::SundialsIntegrator<M, ArkodeOptions>;

/// Integrates `model` from (t0, x0) to t_end with ARKODE ERKStep.
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError for any failed SUNDIALS call, naming the call, the flag and the time reached.
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate_arkode(const M& model, double t0, const typename M::State& x0,
                                                    double t_end, Observer&& observer = {},
                                                    const ArkodeOptions& opt = {}) {
  return detail::integrate_sundials(model, t0, x0, t_end, observer, opt, opt.exact_output);
}

/// ARKODE as the common `integrate(model, t0, x0, t_end, observer, options)`.
template <OdeModel M, class Observer = NoObserver>
SolveResult<double, M::kStateSize> integrate(const M& model, double t0, const typename M::State& x0, double t_end,
                                             Observer&& observer, const ArkodeOptions& opt) {
  return integrate_arkode(model, t0, x0, t_end, std::forward<Observer>(observer), opt);
}

}  // namespace gyro
