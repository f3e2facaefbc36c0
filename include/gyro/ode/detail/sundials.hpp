#pragma once
// The C boundary of gyro's SUNDIALS drivers. The drivers' bodies (CVODE and ARKODE set-up, the output and
// event loop, error reporting) are compiled once in src/; a model reaches them as a SundialsModel, a table
// of function pointers over raw double arrays, and an observer as a SundialsObserver. Only these small
// adapters are instantiated per model type, so this header needs no SUNDIALS header.

#include <Eigen/Core>
#include <type_traits>
#include <vector>

#include "gyro/ode/model.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

/// A model as the compiled drivers see it. Each function returns 0 on success and writes its result; a
/// thrown exception is caught on the compiled side and rethrown from the driver once SUNDIALS returns.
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

/// An observer as the compiled drivers see it: `false` from either call stops the run.
struct SundialsObserver {
  void* observer = nullptr;
  bool (*sample)(void* observer, double t, const double* x) = nullptr;
  bool (*event)(void* observer, double t, const double* x, int index, int direction) = nullptr;
};

/// What a compiled driver returns besides the state it leaves in its `x` argument.
struct SundialsRun {
  double t = 0;
  Termination termination = Termination::reached_end;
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

template <int N, class Observer>
SundialsObserver sundials_observer(Observer& observer) {
  using State = Eigen::Matrix<double, N, 1>;
  SundialsObserver s;
  s.observer = const_cast<std::remove_const_t<Observer>*>(&observer);
  s.sample = [](void* o, double t, const double* x) {
    return notify_sample(*static_cast<Observer*>(o), t, State(Eigen::Map<const State>(x)));
  };
  s.event = [](void* o, double t, const double* x, int index, int direction) {
    const Event<double, N> e{t, State(Eigen::Map<const State>(x)), index, direction};
    return notify_event(*static_cast<Observer*>(o), e);
  };
  return s;
}

/// A compiled SUNDIALS driver: `run_cvode` or `run_arkode`.
template <class Options>
using SundialsDriver = SundialsRun (*)(const SundialsModel&, double t0, double* x, double t_end,
                                       const SundialsObserver&, const Options&, SolveStats&);

/// What integrate_cvode and integrate_arkode share: validation, the model and observer through the C
/// boundary, the result.
template <OdeModel M, class Observer, class Options>
SolveResult<double, M::kStateSize> integrate_sundials(SundialsDriver<Options> run, const M& model, double t0,
                                                      const typename M::State& x0, double t_end, Observer& observer,
                                                      const Options& opt) {
  constexpr int N = M::kStateSize;
  opt.validate(N);
  validate_span(t0, x0, t_end);
  SolveResult<double, N> r{t0, x0, {}, Termination::reached_end};
  const SundialsRun out = run(sundials_model(model), t0, r.x.data(), t_end, sundials_observer<N>(observer), opt, r.stats);
  r.t = out.t;
  r.termination = out.termination;
  return r;
}

}  // namespace gyro::detail
