#pragma once
// The run-control layer: interruption (SIGINT, SIGTERM, SIGHUP, or a captured run's own stop: the Python
// package's Ctrl-C, cli/run_context.hpp) polled by every long loop, and the progress bar of long runs.
//
// A loop that can return stops at its next poll of interrupted() (a solver's observer returns false). Where
// the loop belongs to the library and offers no stop of its own (the averaged driver's micro-integrations,
// the Floquet integrations of a grid), InterruptibleDop853Options is given as its driver options: the same
// DOP853 run, which throws Interrupted at its next output or event once the flag is set. The command catches
// Interrupted, writes the rows it has, a summary whose status is "interrupted", and exits 130.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include "cli/run_context.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/polled_model.hpp"
#include "gyro/ode/taylor.hpp"

namespace gyro::cli {

/// Installs handlers that turn SIGINT/SIGTERM/SIGHUP into a flag the run loops poll, and ignores SIGXFSZ (a
/// file-size limit then fails the write, which is reported, instead of killing the run) (called by main).
void install_signal_handlers();
namespace detail {
/// The flag the handlers of install_signal_handlers set (in the header, so that code polling it — the record
/// reader, the library loops' polls — links without the CLI's objects).
inline volatile std::sig_atomic_t signal_flag = 0;
}  // namespace detail
/// True once SIGINT, SIGTERM or SIGHUP arrived (the handlers of install_signal_handlers).
inline bool signal_received() { return detail::signal_flag != 0; }
/// True once a signal arrived, or the run of `context` was asked to stop (cli/run_context.hpp): stop the run at
/// the next poll, keep what was written. Worker threads of a run poll with its context, taken on its thread.
inline bool interrupted(const RunContext* context) {
  return signal_received() || (context && context->stop_requested());
}
/// interrupted() for the run on this thread.
inline bool interrupted() { return interrupted(current_run_context()); }
/// Lowers the signal flag again: for a process that runs one subcommand after another (the CLI's fuzz target,
/// tests/fuzz/cli_args_fuzz.cpp); `gyro` itself never does.
inline void clear_interrupted() { detail::signal_flag = 0; }

/// Bounds on what one run may ask for (README "Exit status"): threads, and grid points held in memory.
inline constexpr unsigned kMaxThreads = 256;
inline constexpr long kMaxGridPoints = 10'000'000;
/// A thread count in [lowest, kMaxThreads] (0, where lowest is 0: all cores).
/// @throws InvalidParameter naming the option as typed.
inline void require_thread_count(const std::string& option, unsigned n, unsigned lowest) {
  if (n < lowest || n > kMaxThreads)
    throw InvalidParameter(option, "an integer in " + std::to_string(lowest) + ".." + std::to_string(kMaxThreads) +
                                       (lowest == 0 ? " (0: all cores)" : ""),
                           std::to_string(n));
}

/// Thrown by a poll inside a loop that cannot return early; the command catches it (exit 130).
class Interrupted : public std::exception {
 public:
  const char* what() const noexcept override { return "interrupted"; }
};
/// Throws Interrupted once the flag is set (grid loops, between macro steps).
inline void throw_if_interrupted() {
  if (interrupted()) throw Interrupted();
}

/// The interrupt flag as a PolledModel's poll (gyro/ode/polled_model.hpp), for the run whose context it took
/// where it was made (on the run's thread; a worker thread then polls the same run).
struct InterruptPoll {
  const RunContext* context = current_run_context();
  bool armed = true;  ///< false: never throws (a checkpointed run stops between steps, where it checkpoints)
  void operator()() const {
    if (armed && interrupted(context)) throw Interrupted();
  }
};
/// A model whose right-hand side (and Jacobian) polls the interrupt flag and throws Interrupted: a run of it,
/// with any driver, stops within a step even when its steps stall between outputs. Bit for bit the model's
/// arithmetic (PolledModel forwards every capability).
template <OdeModel M>
class InterruptibleModel : public PolledModel<M, InterruptPoll> {
 public:
  explicit InterruptibleModel(const M& model, InterruptPoll poll = {}) : PolledModel<M, InterruptPoll>(model, poll) {}
};

/// DOP853 options that make a library loop interruptible: `integrate` with them (found by argument-dependent
/// lookup from the library's generic `integrate(model, t0, x0, t_end, observer, options)` calls) runs
/// integrate_dop853 unchanged, bit for bit, on InterruptibleModel(model): it throws Interrupted at its start,
/// at each right-hand side, output and event once the flag is set.
struct InterruptibleDop853Options : Dop853Options {
  InterruptibleDop853Options() = default;
  explicit InterruptibleDop853Options(const Dop853Options& o) : Dop853Options(o) {}
  InterruptPoll poll;  ///< the run that made the options (a library loop may integrate on its worker threads)
};

/// Stops a run whose state stopped being finite (DOP853 accepts NaN steps: its error test is false for NaN),
/// as a solver failure naming the time (exit 3).
template <class State>
void require_finite_state(double t, const State& x) {
  if (!x.allFinite())
    throw gyro::SolverError("the run", "a non-finite state", t,
                            "the state is not finite at this output (tolerances too loose, or the parameters "
                            "beyond the model's range)");
}

namespace detail {
template <class Observer>
struct InterruptingObserver {
  Observer& inner;
  InterruptPoll poll;
  template <class Scalar, class State>
  bool operator()(Scalar t, const State& x) {
    poll();
    return gyro::detail::notify_sample(inner, t, x);
  }
  template <class E>
  bool on_event(const E& e) {
    poll();
    return gyro::detail::notify_event(inner, e);
  }
};
}  // namespace detail

template <OdeModel M, class Observer = NoObserver>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const InterruptibleDop853Options& opt) {
  opt.poll();
  detail::InterruptingObserver<std::remove_reference_t<Observer>> w{observer, opt.poll};
  return integrate_dop853(InterruptibleModel<M>(model, opt.poll), t0, x0, t_end, w,
                          static_cast<const Dop853Options&>(opt));
}

/// Taylor options that make a library loop interruptible, as InterruptibleDop853Options: `integrate` with them
/// runs integrate_taylor_polled, the flag polled before every step (the averaged driver's micro-integrations).
struct InterruptibleTaylorOptions : TaylorOptions {
  InterruptibleTaylorOptions() = default;
  explicit InterruptibleTaylorOptions(const TaylorOptions& o) : TaylorOptions(o) {}
  InterruptPoll poll;
};

template <OdeModel M, class Observer = NoObserver>
  requires HasTaylorKernel<M>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const InterruptibleTaylorOptions& opt) {
  opt.poll();
  detail::InterruptingObserver<std::remove_reference_t<Observer>> w{observer, opt.poll};
  return integrate_taylor_polled(model, t0, x0, t_end, w, static_cast<const TaylorOptions&>(opt), opt.poll);
}

/// A progress bar on stderr, drawn only when stderr is a terminal (and the run is not a sweep's point: the sweep
/// draws its own, cli/run_context.hpp), redrawn at most 5 times a second.
class Progress {
 public:
  Progress(double t0, double t_end)
      : t0_(t0), t_end_(t_end), enabled_(::isatty(STDERR_FILENO) == 1 && current_run_context() == nullptr) {}
  void update(double t) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    draw(t);
  }
  void finish() {
    if (!enabled_) return;
    draw(t_end_);
    std::fputc('\n', stderr);
    enabled_ = false;
  }
  ~Progress() {
    if (enabled_) std::fputc('\n', stderr);
  }

 private:
  void draw(double t) const {
    const double f = t_end_ > t0_ ? (t - t0_) / (t_end_ - t0_) : 1.0;
    const int width = 40, filled = static_cast<int>(f * width + 0.5);
    std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t = %.6g", filled, "########################################",
                 width - filled, "", 100 * f, t);
    std::fflush(stderr);
  }
  double t0_, t_end_;
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace gyro::cli
