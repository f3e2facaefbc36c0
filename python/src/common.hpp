#pragma once
// What the library's bindings share: columns as Python dicts, the GIL released around a run with Ctrl-C
// polled every ~0.1 s of wall time, and a model wrapper that polls from inside the right-hand side (so a run whose
// outputs are far apart still answers within a fraction of a second).

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <chrono>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/polled_model.hpp"

namespace gyro::py {

namespace nb = nanobind;

/// Thrown from inside a run (GIL held while it is created) when PyErr_CheckSignals reported a pending
/// KeyboardInterrupt (or any exception a signal handler raised); the Python error stays set.
struct Interrupted {};

/// Polls for Ctrl-C while the GIL is released: at most every `period` of wall time it reacquires the GIL and
/// runs the Python signal handlers (PyErr_CheckSignals); a raised exception becomes Interrupted.
class SignalPoll {
 public:
  explicit SignalPoll(std::chrono::milliseconds period = std::chrono::milliseconds(100))
      : period_(period), next_(std::chrono::steady_clock::now() + period) {}
  /// Cheap: reads the clock every 64th call only.
  void tick() {
    if ((++count_ & 63u) == 0) poll();
  }
  /// Reads the clock; past the period, checks the signals.
  void poll() {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    next_ = now + period_;
    nb::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  }

 private:
  std::chrono::milliseconds period_;
  std::chrono::steady_clock::time_point next_;
  unsigned count_ = 0;
};

/// A model that ticks a SignalPoll in every right-hand side and is otherwise `M` (PolledModel: every capability
/// forwarded, the same arithmetic, bit for bit).
struct TickPoll {
  SignalPoll* poll;
  void operator()() const { poll->tick(); }
};
template <OdeModel M>
class Polled : public PolledModel<M, TickPoll> {
 public:
  Polled(const M& model, SignalPoll& poll) : PolledModel<M, TickPoll>(model, TickPoll{&poll}) {}
};

/// DOP853 options that make a library driver's inner integrations poll for Ctrl-C (the averaging driver's
/// micro-integrations): `integrate` with them (found by argument-dependent lookup from the library's generic
/// `integrate(model, ..., options)` calls) runs integrate_dop853 unchanged on Polled(model). Bit for bit the same.
struct PolledDop853Options : Dop853Options {
  SignalPoll* poll = nullptr;
};

template <OdeModel M, class Observer>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const PolledDop853Options& opt) {
  return integrate_dop853(Polled<M>(model, *opt.poll), t0, x0, t_end, std::forward<Observer>(observer),
                          static_cast<const Dop853Options&>(opt));
}

/// Taylor options that do the same: `integrate` with them runs integrate_taylor_polled, a tick before every step.
struct PolledTaylorOptions : TaylorOptions {
  SignalPoll* poll = nullptr;
};

template <OdeModel M, class Observer>
  requires HasTaylorKernel<M>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const PolledTaylorOptions& opt) {
  return integrate_taylor_polled(model, t0, x0, t_end, std::forward<Observer>(observer),
                                 static_cast<const TaylorOptions&>(opt), TickPoll{opt.poll});
}

/// Runs `f` with the GIL released; Ctrl-C inside it (Interrupted) is raised as the pending Python exception.
template <class F>
decltype(auto) run_released(F&& f) {
  try {
    nb::gil_scoped_release release;
    return f();
  } catch (const Interrupted&) {
    throw nb::python_error();  // the GIL is held again here; the error set by PyErr_CheckSignals
  }
}

/// A 1-D float64 numpy array that owns `values` (no copy).
inline nb::ndarray<nb::numpy, double, nb::ndim<1>> array_of(std::vector<double>&& values) {
  auto* v = new std::vector<double>(std::move(values));
  nb::capsule owner(v, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  return nb::ndarray<nb::numpy, double, nb::ndim<1>>(v->data(), {v->size()}, owner);
}

/// The CSV's columns, filled row by row during a run (no Python objects: the GIL is released then).
class Columns {
 public:
  explicit Columns(std::vector<std::string> names) : names_(std::move(names)), data_(names_.size()) {}
  void row(std::initializer_list<double> v) {
    std::size_t i = 0;
    for (double x : v) data_[i++].push_back(x);
  }
  void row(const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) data_[i].push_back(v[i]);
  }
  long rows() const { return data_.empty() ? 0 : long(data_[0].size()); }
  /// name -> 1-D float64 numpy array (owning its data), in the CSV's column order.
  nb::dict to_dict() {
    nb::dict d;
    for (std::size_t i = 0; i < names_.size(); ++i) d[names_[i].c_str()] = array_of(std::move(data_[i]));
    return d;
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> data_;
};

/// The options' checks of the CLI's, for the classes' own runs (HorizonCompass.run, floquet, the averaging driver).
using cli::require_finite_state;
using cli::require_tolerance;

void bind_commands(nb::module_& m);
void bind_cardan(nb::module_& m);
void bind_horizon(nb::module_& m);
void bind_gyrocompass(nb::module_& m);
void bind_fluid_top(nb::module_& m);
void bind_analysis(nb::module_& m);

}  // namespace gyro::py
