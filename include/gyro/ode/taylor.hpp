#pragma once
/// @file
/// Taylor's method (Jorba & Zou 2005; Biscani & Izzo 2021) as a driver of the common interface, for models
/// whose Taylor kernel was generated at build time (taylor_kernel.hpp, taylor_codegen.hpp):
///  - each step expands the solution to order p, x(t + s) = Σ_{k<=p} x_k s^k, with the kernel's recurrences;
///  - order and step from the tolerance (Jorba–Zou): ε = rtol when rtol ‖x‖∞ > atol (relative regime), else
///    atol; p = ⌈−ln ε / 2 + 1⌉; ρ_k = (m / ‖x_k‖∞)^{1/k} with m = ‖x‖∞ (relative) or 1 (absolute), and
///    h = min(ρ_{p−1}, ρ_p) / e² · e^{−0.7/(p−1)} (Jorba–Zou's safety factor e^{−2} and heyoka's e^{−0.7/(p−1)});
///    there is no error test, so no step is rejected;
///  - dense output is the step's Taylor polynomial itself;
///  - events: the event functions are part of the recorded DAG, so each step also has their Taylor polynomials;
///    their roots are isolated by Descartes' rule of signs and bisection, then refined to round-off;
///  - compensated (Kahan) summation of t and x, as in DOP853.
/// Templated on Scalar: `double` and `long double` models (one generated kernel serves both).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/saved_state.hpp"
#include "gyro/ode/detail/taylor_series.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/taylor_kernel.hpp"
#include "gyro/ode/taylor_tape.hpp"

namespace gyro {

/// Options of the Taylor driver. Defaults in brackets.
struct TaylorOptions : IntegratorOptions {
  int order = 0;               ///< the order p; 0 = Jorba–Zou's from the tolerance [0]
  double fixed_step = 0;       ///< > 0: constant steps of this size (order studies; needs `order`) [0]
  double event_tolerance = 0;  ///< absolute time tolerance of event location; 0 = round-off (4 ulp of t) [0]
  bool compensated = true;     ///< Kahan summation of t and x [true]

  /// The largest order the kernels hold.
  static constexpr int kMaxOrder = detail::taylor::kMaxOrder;

  /// @throws InvalidParameter naming the field.
  void validate(int n) const {
    validate_common(n, fixed_step == 0);
    if (order != 0 && (order < 2 || order > kMaxOrder))
      throw InvalidParameter("order", "0 (from the tolerance) or 2.." + std::to_string(kMaxOrder),
                             std::to_string(order));
    detail::require_non_negative("fixed_step", fixed_step);
    if (fixed_step > 0 && order == 0)
      throw InvalidParameter("order", "an order 2.." + std::to_string(kMaxOrder) + " with fixed_step", "0");
    detail::require_non_negative("event_tolerance", event_tolerance);
  }
  /// Jorba–Zou's order for a tolerance ε: ⌈−ln ε / 2 + 1⌉, within 2..kMaxOrder.
  static int order_for(double eps) {
    const int p = static_cast<int>(std::ceil(-std::log(eps) / 2 + 1));
    return std::clamp(p, 2, kMaxOrder);
  }
};

/// The Taylor driver as a resumable integrator (the interface of Dop853Integrator: reset, set_stop_time,
/// step, advance_to, dense, events, set_state, save/restore), so the common scheduler drives it.
template <OdeModel M>
  requires HasTaylorKernel<M>
class TaylorIntegrator {
 public:
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  static constexpr int N = M::kStateSize;
  using EventType = Event<Scalar, N>;
  using Kernel = TaylorKernel<M>;

  /// Records the model's right-hand side with its own parameter values and checks it against the kernel.
  /// @throws InvalidParameter for bad options; std::logic_error when the kernel was generated from another rhs.
  explicit TaylorIntegrator(M model, const TaylorOptions& opt = {})
      : TaylorIntegrator(std::make_shared<const M>(std::move(model)), opt) {}
  /// Shares `model` (which must not be null) with the caller.
  TaylorIntegrator(std::shared_ptr<const M> model, const TaylorOptions& opt)
      : model_(detail::require_model(std::move(model))), opt_(opt) {
    opt_.validate(N);
    static_assert(Kernel::kStateSize == N, "the Taylor kernel is another model's");
    const taylor::Tape<Scalar> tape = taylor::record<Scalar>(*model_);
    if (tape.signature() != Kernel::kSignature)
      throw std::logic_error("TaylorIntegrator: the generated Taylor kernel does not match the model's rhs "
                             "(regenerate it: the build's taylor kernel target)");
    int k = 0;
    for (std::size_t n = 0; n < tape.nodes.size(); ++n)
      if (tape.nodes[n].op == taylor::Op::constant) c_[static_cast<std::size_t>(k++)] = tape.values[n];
    for (auto& r : w_) std::fill(std::begin(r), std::end(r), Scalar(0));
    const double rtol = opt_.tolerances.rtol, atol = opt_.tolerances.atol;
    order_rel_ = opt_.order > 0 ? opt_.order : TaylorOptions::order_for(rtol);
    order_abs_ = opt_.order > 0 ? opt_.order : TaylorOptions::order_for(atol > 0 ? atol : rtol);
  }

  /// Starts a run at (t0, x0); the stop time becomes +inf, the statistics zero.
  /// @throws InvalidParameter for a non-finite t0 or x0.
  void reset(Scalar t0, const State& x0) {
    detail::validate_span(t0, x0, t0);
    stats_ = {};
    events_.clear();
    t0_ = t_ = t_prev_ = t0;
    tc_ = 0;
    x_ = x0;
    xc_.setZero();
    h_prev_ = 0;
    fixed_index_ = 0;
    stop_ = std::numeric_limits<Scalar>::infinity();
    last_event_.fill(-std::numeric_limits<Scalar>::infinity());
  }
  /// No step goes past `t` (>= time()).
  void set_stop_time(Scalar t) {
    detail::require_stop_time(t, t_);
    stop_ = t;
  }
  Scalar stop_time() const { return stop_; }
  /// Replaces the state at time() (a restart): the last step becomes empty.
  void set_state(const State& x) {
    x_ = x;
    xc_.setZero();
    t_prev_ = t_;
    h_prev_ = 0;
  }

  /// One step, never past the stop time. Returns false, doing nothing, at the stop time.
  /// @throws SolverError when the step size underflows or is unbounded, or max_steps is exceeded.
  bool step() {
    if (t_ >= stop_) return false;
    events_.clear();
    if (++stats_.steps > opt_.max_steps)
      throw SolverError("integrate_taylor", "too many steps (max_steps = " + std::to_string(opt_.max_steps) + ")",
                        static_cast<double>(t_));
    const Scalar xnorm = x_.cwiseAbs().maxCoeff();
    const bool relative = Scalar(opt_.tolerances.rtol) * xnorm > Scalar(opt_.tolerances.atol);
    const int p = relative ? order_rel_ : order_abs_;
    for (int i = 0; i < N; ++i) w_[i][0] = x_[i];
    w_[N][0] = t_;
    w_[N][1] = 1;
    Kernel::series(c_.data(), w_, inv_.data(), p);
    ++stats_.rhs_evals;  // one Taylor expansion per step
    Scalar h;
    bool last = false;
    if (opt_.fixed_step > 0) {
      h = Scalar(opt_.fixed_step);
      if (t_ + h >= stop_) h = stop_ - t_, last = true;
    } else {
      h = step_size(p, relative ? xnorm : Scalar(1));
      if (opt_.max_step > 0) h = std::min(h, Scalar(opt_.max_step));
      if (!(h < std::numeric_limits<Scalar>::infinity()) && !(stop_ < std::numeric_limits<Scalar>::infinity()))
        throw SolverError("integrate_taylor", "unbounded step", static_cast<double>(t_),
                          "the solution is a polynomial of degree < p: set max_step or a stop time");
      if (t_ + Scalar(1.01) * h >= stop_) h = stop_ - t_, last = true;
      if (!(Scalar(0.1) * h > std::abs(t_) * std::numeric_limits<Scalar>::epsilon()))
        throw SolverError("integrate_taylor", "step size too small", static_cast<double>(t_),
                          "h = " + detail::format_value(h) + " (a singularity near t?)");
    }
    // x(t + h) = x + Σ_{k>=1} x_k h^k, the increment by Horner, added with compensation; the components'
    // recurrences interleaved (each is a chain of dependent multiply-adds: side by side they overlap)
    State dx;
    for (int i = 0; i < N; ++i) dx[i] = w_[i][p];
    for (int k = p - 1; k >= 1; --k)
      for (int i = 0; i < N; ++i) dx[i] = dx[i] * h + w_[i][k];
    dx *= h;
    if (!dx.allFinite())
      throw SolverError("integrate_taylor", "non-finite state", static_cast<double>(t_),
                        "the Taylor coefficients are not finite (h = " + detail::format_value(h) + ")");
    State xnew;
    Scalar tnew;
    if (opt_.compensated) {
      const State y = dx - xc_;
      xnew = x_ + y;
      xc_ = (xnew - x_) - y;
      const Scalar ty = h - tc_;
      tnew = t_ + ty;
      tc_ = (tnew - t_) - ty;
    } else {
      xnew = x_ + dx;
      tnew = t_ + h;
    }
    if (opt_.fixed_step > 0 && !last) tnew = t0_ + Scalar(++fixed_index_) * h;
    if (last) tnew = stop_;
    t_prev_ = t_;
    h_prev_ = h;
    p_prev_ = p;
    x_ = xnew;
    t_ = tnew;
    if constexpr (kEvents) locate_events(p);
    return true;
  }

  /// Steps until t lies inside the last step and returns x(t) from the step's Taylor polynomial.
  State advance_to(Scalar t) {
    detail::require_advance_target(t, t_prev_, stop_);
    while (t_ < t) step();
    return dense(t);
  }

  Scalar time() const { return t_; }
  const State& state() const { return x_; }
  Scalar previous_time() const { return t_prev_; }
  /// The state at t in [previous_time(), time()]: the last step's Taylor polynomial.
  State dense(Scalar t) const {
    if (t == t_) return x_;
    detail::require_in_last_step(t, t_prev_, t_);
    return polynomial(t - t_prev_);
  }
  /// The Taylor coefficients x_k (k = 0..order()) of component i in the last step.
  Scalar coefficient(int i, int k) const { return w_[i][k]; }
  /// The order-k coefficient (k = 0..order()) of event function i in the last step.
  Scalar event_coefficient(int i, int k) const { return Kernel::event_coefficient(c_.data(), w_, i, k); }
  /// The order of the last step.
  int order() const { return p_prev_; }
  const std::vector<EventType>& events() const { return events_; }
  const SolveStats& stats() const { return stats_; }
  const M& model() const { return *model_; }
  const TaylorOptions& options() const { return opt_; }

  /// The complete state of the run as bytes (Dop853Integrator's format, gyro/ode/detail/saved_state.hpp: the
  /// fields as they are in memory, the last step's Taylor coefficients included, so its dense output and events
  /// survive); restore() continues bit for bit. The model and options are not
  /// saved: restore into an integrator built from the same ones.
  std::vector<unsigned char> save() const {
    detail::SavedStateWriter w;  // the format: gyro/ode/detail/saved_state.hpp
    w.header<Scalar>(kSaveMagic, N);
    w.put(static_cast<std::uint32_t>(Kernel::kRows)), w.put(static_cast<std::uint32_t>(kStride));
    const_cast<TaylorIntegrator&>(*this).for_each_field([&](auto& v) { w.put(v); });  // only read
    w.events(events_);
    return w.take();
  }
  /// @throws InvalidParameter for bytes that save() of this integrator type did not write (nothing changes then).
  void restore(const std::vector<unsigned char>& bytes) {
    detail::SavedStateReader r(bytes);
    r.header<Scalar>(kSaveMagic, N, "the state of a TaylorIntegrator of this model");
    std::uint32_t rows = 0, stride = 0;
    r.get(rows), r.get(stride);
    if (rows != Kernel::kRows || stride != kStride)
      throw InvalidParameter("saved state", "the state of a TaylorIntegrator of this model", "other bytes");
    TaylorIntegrator copy(*this);  // bytes of another length change nothing
    copy.for_each_field([&](auto& v) { r.get(v); });
    r.events(copy.events_);
    r.finish();
    *this = std::move(copy);
  }

 private:
  static constexpr char kSaveMagic[8] = {'g', 'y', 'r', 'o', 'T', 'A', 'Y', 'L'};
  static constexpr bool kEvents = Kernel::kEventCount > 0;

  /// Everything a step changes (the constants c_ and the orders follow from the model and the options).
  template <class F>
  void for_each_field(F&& f) {
    for (Scalar* v : {&t0_, &t_, &tc_, &t_prev_, &h_prev_, &stop_}) f(*v);
    f(fixed_index_), f(p_prev_);
    for (State* v : {&x_, &xc_}) f(*v);
    f(last_event_), f(w_), f(stats_);
  }
  static constexpr int kStride = detail::taylor::kStride;

  /// Jorba–Zou's step from the last two coefficients' norms (see the file comment), in logarithms: two logs
  /// and one exp instead of two pows.
  Scalar step_size(int p, Scalar m) const {
    using std::exp;
    using std::log;
    Scalar n1 = 0, n2 = 0;
    for (int i = 0; i < N; ++i) {
      n1 = std::max(n1, std::abs(w_[i][p - 1]));
      n2 = std::max(n2, std::abs(w_[i][p]));
    }
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    const Scalar l1 = n1 > 0 ? log(m / n1) * inv_[static_cast<std::size_t>(p - 1)] : inf;
    const Scalar l2 = n2 > 0 ? log(m / n2) * inv_[static_cast<std::size_t>(p)] : inf;
    return exp(std::min(l1, l2) - Scalar(2) - Scalar(0.7) * inv_[static_cast<std::size_t>(p - 1)]);
  }

  State polynomial(Scalar s) const {
    State x;
    for (int i = 0; i < N; ++i) x[i] = detail::taylor::horner(&w_[i][0], p_prev_, s);
    return x;
  }

  /// The roots of the event functions' Taylor polynomials in (0, h] of the last step, in time order.
  void locate_events(int p) {
    Kernel::nodes_at(c_.data(), w_, inv_.data(), p);  // the event functions' coefficients of order p
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar h = h_prev_;
    const Scalar tol = opt_.event_tolerance > 0 ? Scalar(opt_.event_tolerance)
                                                : Scalar(4) * eps * std::max(std::abs(t_), std::abs(h));
    detail::taylor::event_crossings(
        Kernel::kEventCount, p, h, tol, t_prev_, last_event_.data(),
        [&](int i, int k) { return Kernel::event_coefficient(c_.data(), w_, i, k); },
        [&](int i) { return model_->event_direction(i); }, found_);
    for (const auto& f : found_) {
      const bool at_end = f.s >= h;
      const Scalar te = at_end ? t_ : t_prev_ + f.s;
      events_.push_back(EventType{te, at_end ? x_ : polynomial(f.s), f.i, f.dir});
      last_event_[static_cast<std::size_t>(f.i)] = te;
    }
    stats_.events += static_cast<long>(found_.size());
  }

  std::shared_ptr<const M> model_;
  TaylorOptions opt_;
  SolveStats stats_;
  std::array<Scalar, static_cast<std::size_t>(Kernel::kConstants > 0 ? Kernel::kConstants : 1)> c_{};
  std::array<Scalar, kStride + 1> inv_ = detail::taylor::reciprocals<Scalar>();  // not const: restore() assigns
  alignas(64) Scalar w_[Kernel::kRows][kStride];
  int order_rel_ = 0, order_abs_ = 0, p_prev_ = 0;
  Scalar t0_ = 0, t_ = 0, tc_ = 0, t_prev_ = 0, h_prev_ = 0, stop_ = 0;
  long fixed_index_ = 0;
  State x_ = State::Zero(), xc_ = State::Zero();
  std::array<Scalar, static_cast<std::size_t>(kEvents ? Kernel::kEventCount : 1)> last_event_{};
  std::vector<EventType> events_;
  std::vector<detail::taylor::Crossing<Scalar>> found_;  // locate_events' (kept: no allocation per step)
};

/// A TaylorIntegrator that runs a caller's poll before each step: the Taylor driver's counterpart of PolledModel
/// (gyro/ode/polled_model.hpp), whose rhs poll it cannot use (the kernel is generated from the model: no rhs is
/// called). The poll may throw to stop the run; otherwise bit for bit TaylorIntegrator's steps.
template <OdeModel M, class Poll>
  requires HasTaylorKernel<M>
class PolledTaylorIntegrator : public TaylorIntegrator<M> {
 public:
  PolledTaylorIntegrator(std::shared_ptr<const M> model, const TaylorOptions& opt, Poll poll)
      : TaylorIntegrator<M>(std::move(model), opt), poll_(std::move(poll)) {}
  bool step() {
    poll_();
    return TaylorIntegrator<M>::step();
  }

 private:
  Poll poll_;
};

/// integrate_taylor's loop over PolledTaylorIntegrator: `poll()` before every step (a library loop's inner
/// integrations made interruptible, as integrate_dop853 on a PolledModel; integrate_taylor polls nothing).
template <OdeModel M, class Observer, class Poll>
  requires HasTaylorKernel<M>
SolveResult<typename M::Scalar, M::kStateSize> integrate_taylor_polled(const M& model, typename M::Scalar t0,
                                                                       const typename M::State& x0,
                                                                       typename M::Scalar t_end, Observer&& observer,
                                                                       const TaylorOptions& opt, Poll poll) {
  opt.validate(M::kStateSize);
  detail::validate_span(t0, x0, t_end);
  detail::Stopwatch clock;
  PolledTaylorIntegrator<M, Poll> in(std::shared_ptr<const M>(std::shared_ptr<const M>(), &model), opt,
                                     std::move(poll));
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  return detail::run_schedule(in, t0, x0, t_end, observer, opt.output, false, clock);
}

/// Integrates `model` from (t0, x0) to t_end with the Taylor driver, calling `observer` as `options.output`
/// says (the common scheduler over TaylorIntegrator).
/// @throws InvalidParameter for bad options or initial values; SolverError as TaylorIntegrator::step.
template <OdeModel M, class Observer = NoObserver>
  requires HasTaylorKernel<M>
SolveResult<typename M::Scalar, M::kStateSize> integrate_taylor(const M& model, typename M::Scalar t0,
                                                                const typename M::State& x0, typename M::Scalar t_end,
                                                                Observer&& observer = {},
                                                                const TaylorOptions& opt = {}) {
  return integrate_taylor_polled(model, t0, x0, t_end, observer, opt, [] {});  // nothing to poll
}

/// The Taylor driver as the common `integrate(model, t0, x0, t_end, observer, options)`.
template <OdeModel M, class Observer = NoObserver>
  requires HasTaylorKernel<M>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const TaylorOptions& opt) {
  return integrate_taylor(model, t0, x0, t_end, std::forward<Observer>(observer), opt);
}

}  // namespace gyro
