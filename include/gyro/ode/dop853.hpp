#pragma once
/// @file
/// gyro's native driver for small dense systems: DOP853, the explicit Runge–Kutta 8(5,3) pair of
/// Dormand & Prince with Hairer's step-size control and 7th-order dense output, on fixed-size Eigen
/// vectors with the model's right-hand side inlined.
///
/// Two things make it suitable for runs of millions of oscillation cycles:
///  - compensated (Kahan) summation of the time and of the state increments, so round-off does not
///    accumulate as a phase error when the step size stays nearly constant;
///  - it is templated on Scalar: `long double` models integrate in long double (the reference path
///    for accuracy tests).
/// Events use the dense output and the same interface as the CVODE driver (HasEvents).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/dop853_tableau.hpp"
#include "gyro/ode/detail/saved_state.hpp"
#include "gyro/ode/model.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/ode/solve.hpp"

// Inlining the model's right-hand side into the stages is a throughput optimisation; under the
// sanitizers it only multiplies compile time (an ASan build of the flattened stages takes minutes per
// translation unit), so it is left out there.
#if defined(__SANITIZE_ADDRESS__)
#define GYRO_DOP853_FLATTEN
#else
#define GYRO_DOP853_FLATTEN [[gnu::flatten]]
#endif

namespace gyro {

/// Options of DOP853 (initial_step 0: Hairer's automatic estimate). Defaults in brackets.
struct Dop853Options : IntegratorOptions {
  double fixed_step = 0;           ///< > 0: constant steps, no error control (order studies) [0]
  double event_tolerance = 0;      ///< absolute time tolerance of event location; 0 = 64 ulp of t [0]
  bool compensated = true;         ///< Kahan summation of t and x [true]
  /// Events: g is checked for sign changes on this many equal parts of each step (1..16), so that
  /// crossings closer together than a step are found [4]
  int event_subdivisions = 4;
  static constexpr int kMaxEventSubdivisions = 16;

  void validate(int n) const {
    validate_common(n, fixed_step == 0);
    detail::require_non_negative("fixed_step", fixed_step);
    detail::require_non_negative("event_tolerance", event_tolerance);
    if (event_subdivisions < 1 || event_subdivisions > kMaxEventSubdivisions)
      throw InvalidParameter("event_subdivisions", "1..16", std::to_string(event_subdivisions));
  }
};

namespace detail {

/// One DOP853 integration: the stepper state and the dense-output polynomial of the last step.
template <OdeModel M>
class Dop853Stepper {
 public:
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  static constexpr int N = M::kStateSize;

  Dop853Stepper(const M& model, const Dop853Options& opt, SolveStats& stats) { bind(model, opt, stats); }
  /// Points the kernel at its model, options and counters (after its owner was copied).
  void bind(const M& model, const Dop853Options& opt, SolveStats& stats) {
    model_ = &model;
    stats_ = &stats;
    rtol_ = Scalar(opt.tolerances.rtol);
    for (int i = 0; i < N; ++i) atol_[i] = Scalar(opt.tolerances.atol_of(i));
  }

  /// The model writes its derivative component by component; through a local, which the compiler keeps
  /// in registers, the stage vector is stored whole, so the next stage's packed loads of it are forwarded
  /// from the store instead of stalling on it (Cardan gyro: up to 6 ns of a 30 ns RHS).
  void rhs(Scalar t, const State& x, State& dx) {
    State local;
    model_->rhs(t, x, local);
    dx = local;
    ++stats_->rhs_evals;
  }

  /// The 12 stages of one step from (t, x) with f(t, x) = k1; fills the increment dx_.
  /// Returns q = 1/e², e being Hairer's scaled error (q >= 1: accept); a non-finite stage gives 0 (reject
  /// and shrink); without an error estimate, +inf.
  /// `flatten` inlines the model's RHS into the 12 stages whatever the caller's size: without it GCC 12
  /// may keep the RHS out of line in a large translation unit (nutation benchmark: 47 ns per RHS, not 29).
  /// Each stage is x + sum (h a_ij) k_j with the newest k last, so a stage waits on the previous RHS for
  /// one multiply-add.
  /// Only small models are flattened (kFlattenMaxStateSize): for the 16- and 96-state matrix and series
  /// ODEs the RHS is a matrix product that GCC inlines anyway, and flattening them multiplies compile time.
  /// A model whose right-hand side is itself an integration (the averaging driver's macro flow) sets
  /// `static constexpr bool kExpensiveRhs = true`: flattening it would inline whole drivers.
  static constexpr int kFlattenMaxStateSize = 8;
  Scalar attempt(Scalar t, const State& x, Scalar h, bool estimate_error) {
    if constexpr (N > kFlattenMaxStateSize || requires { requires M::kExpensiveRhs; })
      return attempt_stages(t, x, h, estimate_error);
    else
      return attempt_flat(t, x, h, estimate_error);
  }
  GYRO_DOP853_FLATTEN Scalar attempt_flat(Scalar t, const State& x, Scalar h, bool estimate_error) {
    return attempt_stages(t, x, h, estimate_error);
  }
  Scalar attempt_stages(Scalar t, const State& x, Scalar h, bool estimate_error) {
    namespace c = dop853;
    using S = Scalar;
    y1_ = x + (h * S(c::a21)) * k1_;
    rhs(t + S(c::c2) * h, y1_, k2_);
    y1_ = x + (h * S(c::a31)) * k1_ + (h * S(c::a32)) * k2_;
    rhs(t + S(c::c3) * h, y1_, k3_);
    y1_ = x + (h * S(c::a41)) * k1_ + (h * S(c::a43)) * k3_;
    rhs(t + S(c::c4) * h, y1_, k4_);
    y1_ = x + (h * S(c::a51)) * k1_ + (h * S(c::a53)) * k3_ + (h * S(c::a54)) * k4_;
    rhs(t + S(c::c5) * h, y1_, k5_);
    y1_ = x + (h * S(c::a61)) * k1_ + (h * S(c::a64)) * k4_ + (h * S(c::a65)) * k5_;
    rhs(t + S(c::c6) * h, y1_, k6_);
    y1_ = x + (h * S(c::a71)) * k1_ + (h * S(c::a74)) * k4_ + (h * S(c::a75)) * k5_ + (h * S(c::a76)) * k6_;
    rhs(t + S(c::c7) * h, y1_, k7_);
    y1_ = x + (h * S(c::a81)) * k1_ + (h * S(c::a84)) * k4_ + (h * S(c::a85)) * k5_ + (h * S(c::a86)) * k6_ +
          (h * S(c::a87)) * k7_;
    rhs(t + S(c::c8) * h, y1_, k8_);
    y1_ = x + (h * S(c::a91)) * k1_ + (h * S(c::a94)) * k4_ + (h * S(c::a95)) * k5_ + (h * S(c::a96)) * k6_ +
          (h * S(c::a97)) * k7_ + (h * S(c::a98)) * k8_;
    rhs(t + S(c::c9) * h, y1_, k9_);
    y1_ = x + (h * S(c::a101)) * k1_ + (h * S(c::a104)) * k4_ + (h * S(c::a105)) * k5_ + (h * S(c::a106)) * k6_ +
          (h * S(c::a107)) * k7_ + (h * S(c::a108)) * k8_ + (h * S(c::a109)) * k9_;
    rhs(t + S(c::c10) * h, y1_, k10_);
    y1_ = x + (h * S(c::a111)) * k1_ + (h * S(c::a114)) * k4_ + (h * S(c::a115)) * k5_ + (h * S(c::a116)) * k6_ +
          (h * S(c::a117)) * k7_ + (h * S(c::a118)) * k8_ + (h * S(c::a119)) * k9_ + (h * S(c::a1110)) * k10_;
    rhs(t + S(c::c11) * h, y1_, k11_);
    y1_ = x + (h * S(c::a121)) * k1_ + (h * S(c::a124)) * k4_ + (h * S(c::a125)) * k5_ + (h * S(c::a126)) * k6_ +
          (h * S(c::a127)) * k7_ + (h * S(c::a128)) * k8_ + (h * S(c::a129)) * k9_ + (h * S(c::a1210)) * k10_ +
          (h * S(c::a1211)) * k11_;
    rhs(t + h, y1_, k12_);
    bsum_ = S(c::b1) * k1_ + S(c::b6) * k6_ + S(c::b7) * k7_ + S(c::b8) * k8_ + S(c::b9) * k9_ + S(c::b10) * k10_ +
            S(c::b11) * k11_ + S(c::b12) * k12_;
    dx_ = h * bsum_;  // the increment; xnew = x + dx (compensated by the caller)
    if (!dx_.allFinite()) return S(0);
    if (!estimate_error) return std::numeric_limits<Scalar>::infinity();

    // Hairer's combined 5th/3rd-order error estimate, on whole (fixed-size) vectors.
    const State inv_sk = (atol_ + rtol_ * x.cwiseAbs().cwiseMax((x + dx_).cwiseAbs())).cwiseInverse();
    const State e5 = S(c::er1) * k1_ + S(c::er6) * k6_ + S(c::er7) * k7_ + S(c::er8) * k8_ + S(c::er9) * k9_ +
                     S(c::er10) * k10_ + S(c::er11) * k11_ + S(c::er12) * k12_;
    const State e3 = bsum_ - S(c::bhh1) * k1_ - S(c::bhh2) * k9_ - S(c::bhh3) * k12_;
    const S err = e5.cwiseProduct(inv_sk).squaredNorm();
    const S err2 = e3.cwiseProduct(inv_sk).squaredNorm();
    S deno = err + S(0.01) * err2;
    if (deno <= 0) deno = 1;
    // Hairer's error is e = |h| err / sqrt(N deno); q = 1 / e^2 costs one division instead of three
    // divisions and a square root on the path from the last stage to the next step size.
    const S q = (S(N) * deno) / ((h * h) * (err * err));
    return std::isnan(q) ? S(0) : q;
  }

  /// Builds the 7th-order dense output of the accepted step (x_old -> x_new over [t, t + h]);
  /// needs f(t + h, x_new) in knew_. Three extra stages.
  void prepare_dense(Scalar t, const State& x, const State& xnew, Scalar h) {
    namespace c = dop853;
    using S = Scalar;
    const State ydiff = xnew - x;
    const State bspl = h * k1_ - ydiff;
    r1_ = x;
    r2_ = ydiff;
    r3_ = bspl;
    r4_ = ydiff - h * knew_ - bspl;
    r5_ = S(c::d41) * k1_ + S(c::d46) * k6_ + S(c::d47) * k7_ + S(c::d48) * k8_ + S(c::d49) * k9_ + S(c::d410) * k10_ +
          S(c::d411) * k11_ + S(c::d412) * k12_;
    r6_ = S(c::d51) * k1_ + S(c::d56) * k6_ + S(c::d57) * k7_ + S(c::d58) * k8_ + S(c::d59) * k9_ + S(c::d510) * k10_ +
          S(c::d511) * k11_ + S(c::d512) * k12_;
    r7_ = S(c::d61) * k1_ + S(c::d66) * k6_ + S(c::d67) * k7_ + S(c::d68) * k8_ + S(c::d69) * k9_ + S(c::d610) * k10_ +
          S(c::d611) * k11_ + S(c::d612) * k12_;
    r8_ = S(c::d71) * k1_ + S(c::d76) * k6_ + S(c::d77) * k7_ + S(c::d78) * k8_ + S(c::d79) * k9_ + S(c::d710) * k10_ +
          S(c::d711) * k11_ + S(c::d712) * k12_;
    State k14, k15, k16;
    y1_ = x + h * (S(c::a141) * k1_ + S(c::a147) * k7_ + S(c::a148) * k8_ + S(c::a149) * k9_ + S(c::a1410) * k10_ +
                   S(c::a1411) * k11_ + S(c::a1412) * k12_ + S(c::a1413) * knew_);
    rhs(t + S(c::c14) * h, y1_, k14);
    y1_ = x + h * (S(c::a151) * k1_ + S(c::a156) * k6_ + S(c::a157) * k7_ + S(c::a158) * k8_ + S(c::a1511) * k11_ +
                   S(c::a1512) * k12_ + S(c::a1513) * knew_ + S(c::a1514) * k14);
    rhs(t + S(c::c15) * h, y1_, k15);
    y1_ = x + h * (S(c::a161) * k1_ + S(c::a166) * k6_ + S(c::a167) * k7_ + S(c::a168) * k8_ + S(c::a169) * k9_ +
                   S(c::a1613) * knew_ + S(c::a1614) * k14 + S(c::a1615) * k15);
    rhs(t + S(c::c16) * h, y1_, k16);
    r5_ = h * (r5_ + S(c::d413) * knew_ + S(c::d414) * k14 + S(c::d415) * k15 + S(c::d416) * k16);
    r6_ = h * (r6_ + S(c::d513) * knew_ + S(c::d514) * k14 + S(c::d515) * k15 + S(c::d516) * k16);
    r7_ = h * (r7_ + S(c::d613) * knew_ + S(c::d614) * k14 + S(c::d615) * k15 + S(c::d616) * k16);
    r8_ = h * (r8_ + S(c::d713) * knew_ + S(c::d714) * k14 + S(c::d715) * k15 + S(c::d716) * k16);
  }

  /// The dense output at s = (t - t_old)/h in [0, 1].
  State dense(Scalar s) const {
    const Scalar s1 = Scalar(1) - s;
    const State conpar = r5_ + s * (r6_ + s1 * (r7_ + s * r8_));
    return r1_ + s * (r2_ + s1 * (r3_ + s * (r4_ + s1 * conpar)));
  }

  /// Hairer's estimate of a first step (HNW I, II.4).
  Scalar initial_step(Scalar t, const State& x, Scalar hmax, Scalar span) {
    using S = Scalar;
    State sk;
    for (int i = 0; i < N; ++i) sk[i] = atol_[i] + rtol_ * std::abs(x[i]);
    const S dnf = (k1_.array() / sk.array()).square().sum();
    const S dny = (x.array() / sk.array()).square().sum();
    S h = (dnf <= S(1e-10) || dny <= S(1e-10)) ? S(1e-6) : std::sqrt(dny / dnf) * S(0.01);
    h = std::min({h, hmax, span});
    y1_ = x + h * k1_;
    rhs(t + h, y1_, k2_);
    const S der2 = std::sqrt(((k2_ - k1_).array() / sk.array()).square().sum()) / h;
    const S der12 = std::max(der2, std::sqrt(dnf));
    const S h1 = der12 <= S(1e-15) ? std::max(S(1e-6), h * S(1e-3)) : std::pow(S(0.01) / der12, S(1) / S(8));
    return std::min({S(100) * h, h1, hmax, span});
  }

  State k1_, k2_, k3_, k4_, k5_, k6_, k7_, k8_, k9_, k10_, k11_, k12_, knew_, y1_, bsum_, dx_;
  State r1_, r2_, r3_, r4_, r5_, r6_, r7_, r8_;

 private:
  const M* model_ = nullptr;
  SolveStats* stats_ = nullptr;
  Scalar rtol_ = 0;
  State atol_;
};

/// Hairer's step-size factor 0.9 e^(-1/8) from q = 1/e^2: four square roots, several times cheaper than std::pow.
template <class Scalar>
Scalar step_factor(Scalar q) {
  return Scalar(0.9) * std::sqrt(std::sqrt(std::sqrt(std::sqrt(q))));
}

}  // namespace detail

/// DOP853 as a resumable integrator that owns its state across calls: a simulator steps it on its own clock.
///
///   Dop853Integrator<M> in(model, opt);   // the model is copied (or shared: pass a shared_ptr<const M>)
///   in.reset(t0, x0);
///   in.set_stop_time(t_end);              // no step goes past it (an input change, the end of the run)
///   const auto x = in.advance_to(t);      // steps until t lies in the last step; x(t) from the dense output
///   in.step();                            // or one accepted step at a time: time(), state(), events()
///   in.set_state(x_new);                  // restart after an input jump at time(): the step size is kept
///   const auto bytes = in.save();  ...  in.restore(bytes);   // continues bit for bit
///
/// Calling advance_to many times gives the same steps, and so the same numbers, as calling it once: the output
/// times only read the dense output. Only a stop time cuts a step.
template <OdeModel M>
class Dop853Integrator {
 public:
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  static constexpr int N = M::kStateSize;
  using EventType = Event<Scalar, N>;

  /// @throws InvalidParameter for bad options.
  explicit Dop853Integrator(M model, const Dop853Options& opt = {})
      : Dop853Integrator(std::make_shared<const M>(std::move(model)), opt) {}
  /// Shares `model` (which must not be null) with the caller.
  Dop853Integrator(std::shared_ptr<const M> model, const Dop853Options& opt)
      : model_(detail::require_model(std::move(model))), opt_(opt), kernel_(*model_, opt_, stats_) {
    opt_.validate(N);
  }
  Dop853Integrator(const Dop853Integrator& o) : Dop853Integrator(o.model_, o.opt_) { *this = o; }
  Dop853Integrator& operator=(const Dop853Integrator& o) {
    model_ = o.model_;
    opt_ = o.opt_;
    stats_ = o.stats_;
    kernel_ = o.kernel_;
    kernel_.bind(*model_, opt_, stats_);
    m_ = o.m_;
    events_ = o.events_;
    return *this;
  }

  /// Starts a run at (t0, x0); the stop time becomes +inf, the statistics zero.
  /// @throws InvalidParameter for a non-finite t0 or x0.
  void reset(Scalar t0, const State& x0) {
    detail::validate_span(t0, x0, t0);
    stats_ = {};
    events_.clear();
    m_ = {};
    m_.t0 = m_.t = t0;
    m_.x = x0;
    m_.xc.setZero();
    m_.stop = std::numeric_limits<Scalar>::infinity();
    begin_at(t0, x0);
  }

  /// No step goes past `t` (>= time()); advance_to(t) then lands on it exactly.
  void set_stop_time(Scalar t) {
    detail::require_stop_time(t, m_.t);
    m_.stop = t;
  }
  Scalar stop_time() const { return m_.stop; }

  /// Replaces the state at time() (an input jump): the derivative is re-evaluated, the step size kept.
  void set_state(const State& x) {
    detail::validate_span(m_.t, x, m_.t);
    m_.x = x;
    m_.xc.setZero();
    m_.tc = 0;
    begin_at(m_.t, x);
    m_.started = m_.h > 0;  // keep the controller's step size if there is one
  }

  /// Models with inputs: replaces the inputs at time() and restarts there as set_state does (the inputs are
  /// a jump of the right-hand side). The integrator then holds its own copy of the model, so a model shared
  /// with the caller is never changed under the caller's feet.
  template <HasInputs U = M>
  void set_inputs(const typename U::Inputs& u) {
    auto model = std::make_shared<M>(*model_);
    model->set_inputs(u);
    model_ = std::move(model);
    kernel_.bind(*model_, opt_, stats_);
    set_state(m_.x);
  }

  /// One accepted step, never past the stop time. Returns false, doing nothing, at the stop time.
  /// @throws SolverError when the step size underflows, max_steps is exceeded, or a fixed step meets NaN.
  bool step() {
    if (m_.t >= m_.stop) return false;
    events_.clear();
    advance_one();
    return true;
  }

  /// Steps until t lies inside the last step (t <= the stop time) and returns x(t) from the dense output,
  /// or the state itself when t is the end of the last step.
  State advance_to(Scalar t) {
    detail::require_advance_target(t, m_.t_prev, m_.stop);
    while (m_.t < t) step();
    return dense(t);
  }

  /// The end of the last accepted step, and the state there.
  Scalar time() const { return m_.t; }
  const State& state() const { return m_.x; }
  /// The start of the last accepted step (time() before any step).
  Scalar previous_time() const { return m_.t_prev; }
  /// The state at t in [previous_time(), time()] from the 7th-order dense output of the last step.
  State dense(Scalar t) const {
    if (t == m_.t) return m_.x;
    detail::require_in_last_step(t, m_.t_prev, m_.t);
    ensure_dense();
    return kernel_.dense((t - m_.t_prev) / m_.h_prev);
  }
  /// The events located in the last step, in time order (none if the model has no events).
  const std::vector<EventType>& events() const { return events_; }
  /// The step size the controller proposes next.
  Scalar step_size() const { return m_.h; }
  const SolveStats& stats() const { return stats_; }
  const M& model() const { return *model_; }
  const Dop853Options& options() const { return opt_; }

  /// The complete state of the run as bytes, the model's inputs included (not its parameters); restore()
  /// continues bit for bit.
  std::vector<unsigned char> save() const {
    detail::SavedStateWriter w;  // the format: gyro/ode/detail/saved_state.hpp
    w.header<Scalar>(kSaveMagic, N);
    // the fields are only read here
    const_cast<Dop853Integrator&>(*this).for_each_field([&](auto& v) { w.put(v); });
    w.events(events_);
    if constexpr (HasInputs<M>) w.put(model_->inputs());
    return w.take();
  }
  /// @throws InvalidParameter for bytes that save() of this integrator type did not write.
  void restore(const std::vector<unsigned char>& bytes) {
    detail::SavedStateReader r(bytes);
    r.header<Scalar>(kSaveMagic, N, "the state of a Dop853Integrator of this model");
    Dop853Integrator copy(*this);
    copy.for_each_field([&](auto& v) { r.get(v); });
    r.events(copy.events_);
    if constexpr (HasInputs<M>) {
      typename M::Inputs u;
      r.get(u);
      auto model = std::make_shared<M>(*model_);
      model->set_inputs(u);
      copy.model_ = std::move(model);
      copy.kernel_.bind(*copy.model_, copy.opt_, copy.stats_);
    }
    r.finish();
    *this = copy;
  }

 private:
  static constexpr char kSaveMagic[8] = {'g', 'y', 'r', 'o', 'D', '8', '5', '3'};
  static constexpr bool kEvents = HasEvents<M>;
  using EventVec = Eigen::Matrix<Scalar, kEvents ? event_count<M>() : 1, 1>;

  /// Everything a step changes besides the kernel's stage vectors.
  struct Memory {
    Scalar t0 = 0, t = 0, tc = 0, stop = 0;  // start, time and its Kahan compensation, stop time
    Scalar t_prev = 0, h_prev = 0;           // the last step: its start and size (dense output)
    Scalar h = 0;                            // the next step size
    State x = State::Zero(), xc = State::Zero(), x_prev = State::Zero(), k1_prev = State::Zero();
    EventVec g_old = EventVec::Zero();
    long attempts = 0, fixed_index = 0;
    bool started = false, rejected = false;
    mutable bool dense_ready = false;
  };

  template <class F>
  void for_each_field(F&& f) {
    Memory& m = m_;
    for (Scalar* v : {&m.t0, &m.t, &m.tc, &m.stop, &m.t_prev, &m.h_prev, &m.h}) f(*v);
    for (State* v : {&m.x, &m.xc, &m.x_prev, &m.k1_prev}) f(*v);
    f(m.g_old);
    f(m.attempts), f(m.fixed_index), f(m.started), f(m.rejected), f(m.dense_ready);
    auto& k = kernel_;
    for (State* v : {&k.k1_, &k.k2_, &k.k3_, &k.k4_, &k.k5_, &k.k6_, &k.k7_, &k.k8_, &k.k9_, &k.k10_, &k.k11_, &k.k12_,
                     &k.knew_, &k.y1_, &k.bsum_, &k.dx_, &k.r1_, &k.r2_, &k.r3_, &k.r4_, &k.r5_, &k.r6_, &k.r7_,
                     &k.r8_})
      f(*v);
    f(stats_);
  }

  void begin_at(Scalar t, const State& x) {
    kernel_.rhs(t, x, kernel_.k1_);
    if constexpr (kEvents) model_->events(t, x, m_.g_old);
    m_.t_prev = t;
    m_.h_prev = 0;
    m_.x_prev = x;
    m_.dense_ready = false;
    m_.rejected = false;
  }

  bool adaptive() const { return opt_.fixed_step == 0; }
  Scalar hmax() const { return opt_.max_step > 0 ? Scalar(opt_.max_step) : m_.stop - m_.t0; }

  void ensure_dense() const {
    if (m_.dense_ready) return;
    // the dense output needs f at the step's start, which the next step's k1 has replaced
    auto& k = const_cast<detail::Dop853Stepper<M>&>(kernel_);
    const State k1 = k.k1_;
    k.k1_ = m_.k1_prev;
    k.prepare_dense(m_.t_prev, m_.x_prev, m_.x, m_.h_prev);
    k.k1_ = k1;
    m_.dense_ready = true;
  }

  void advance_one() {
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    Memory& m = m_;
    auto& st = kernel_;
    if (!m.started) {
      const Scalar span = m.stop - m.t;
      m.h = adaptive() ? (opt_.initial_step > 0 ? std::min(Scalar(opt_.initial_step), hmax())
                                                : st.initial_step(m.t, m.x, hmax(), span))
                       : Scalar(opt_.fixed_step);
      m.started = true;
    }
    Scalar h = m.h;
    while (true) {
      if (++m.attempts > opt_.max_steps)
        throw SolverError("integrate_dop853", "too many steps (max_steps = " + std::to_string(opt_.max_steps) + ")",
                          static_cast<double>(m.t));
      if (Scalar(0.1) * std::abs(h) <= std::abs(m.t) * eps)
        throw SolverError("integrate_dop853", "step size too small", static_cast<double>(m.t),
                          "h = " + detail::format_value(h) + " (the problem may be stiff or singular)");
      bool last = false;
      const Scalar h_wanted = h;
      if ((m.t + Scalar(1.01) * h - m.stop) >= 0 || (!adaptive() && m.t + h >= m.stop)) {
        h = m.stop - m.t;
        last = true;
      }
      const Scalar q = st.attempt(m.t, m.x, h, adaptive());  // 1 / error^2
      if (!adaptive() && !(q > 0))
        throw SolverError("integrate_dop853", "non-finite state", static_cast<double>(m.t),
                          "the right-hand side returned NaN or Inf with a fixed step");
      if (!(q >= 1)) {  // reject
        h *= std::max(Scalar(0.333), detail::step_factor(q));
        m.rejected = true;
        ++stats_.error_test_failures;
        continue;
      }
      // accept: x += dx, t += h, both compensated
      State xnew;
      Scalar tnew;
      if (opt_.compensated) {
        const State y = st.dx_ - m.xc;
        xnew = m.x + y;
        m.xc = (xnew - m.x) - y;
        const Scalar ty = h - m.tc;
        tnew = m.t + ty;
        m.tc = (tnew - m.t) - ty;
      } else {
        xnew = m.x + st.dx_;
        tnew = m.t + h;
      }
      if (!adaptive()) tnew = last ? m.stop : m.t0 + Scalar(++m.fixed_index) * h;
      if (last) tnew = m.stop;
      ++stats_.steps;
      st.rhs(tnew, xnew, st.knew_);
      m.t_prev = m.t;
      m.h_prev = h;
      m.x_prev = m.x;
      m.k1_prev = st.k1_;
      m.x = xnew;
      m.t = tnew;
      st.k1_ = st.knew_;
      m.dense_ready = false;
      if constexpr (kEvents) locate_events();
      if (adaptive()) {
        Scalar hnew = std::min(h * std::clamp(detail::step_factor(q), Scalar(0.333), Scalar(6)), hmax());
        if (m.rejected) hnew = std::min(hnew, h);
        m.rejected = false;
        // a step cut short by the stop time says nothing about the next: resume with the size it wanted
        m.h = last ? h_wanted : hnew;
      } else {
        m.h = h;
      }
      return;
    }
  }

  /// The crossings of the last step, located on the dense output (g is sampled at the ends and at
  /// event_subdivisions - 1 interior points, so that several crossings within one step are seen).
  void locate_events() {
    const Memory& m = m_;
    const Scalar t = m.t_prev, h = m.h_prev, tnew = m.t;
    EventVec g_new;
    model_->events(tnew, m.x, g_new);
    struct Found {
      Scalar s;
      int i;
      int dir;
    };
    constexpr int kMaxFound = event_count<M>() * Dop853Options::kMaxEventSubdivisions;
    std::array<Found, (kMaxFound > 1 ? kMaxFound : 2)> found{};  // >= 2: keeps GCC 12 -Warray-bounds quiet
    int nfound = 0;
    const int K = opt_.event_subdivisions;
    std::array<EventVec, Dop853Options::kMaxEventSubdivisions + 1> gs;
    gs[0] = m.g_old;
    gs[static_cast<std::size_t>(K)] = g_new;
    if (K > 1) {
      ensure_dense();
      for (int j = 1; j < K; ++j) {
        const Scalar sj = Scalar(j) / Scalar(K);
        model_->events(t + sj * h, kernel_.dense(sj), gs[static_cast<std::size_t>(j)]);
      }
    }
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar tol_t =
        opt_.event_tolerance > 0 ? Scalar(opt_.event_tolerance) : Scalar(64) * eps * std::max(std::abs(tnew), Scalar(1));
    const Scalar tol_s = tol_t / std::abs(h);
    for (int i = 0; i < event_count<M>(); ++i) {
      for (int j = 0; j < K; ++j) {
        const Scalar a = gs[static_cast<std::size_t>(j)][i], b = gs[static_cast<std::size_t>(j + 1)][i];
        if (a == 0 || !((a < 0 && b >= 0) || (a > 0 && b <= 0))) continue;
        const int dir = a < 0 ? +1 : -1;
        const int want = model_->event_direction(i);
        if (want != 0 && want != dir) continue;
        ensure_dense();
        // Illinois (modified regula falsi) on s in [j/K, (j+1)/K]
        Scalar s_lo = Scalar(j) / Scalar(K), s_hi = Scalar(j + 1) / Scalar(K), g_lo = a, g_hi = b;
        int side = 0;
        for (int it = 0; it < 200 && (s_hi - s_lo) > tol_s && g_hi != 0; ++it) {
          Scalar s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
          if (!(s > s_lo && s < s_hi)) s = Scalar(0.5) * (s_lo + s_hi);
          EventVec gv;
          model_->events(t + s * h, kernel_.dense(s), gv);
          const Scalar gsv = gv[i];
          if (gsv == 0) {
            s_hi = s;
            g_hi = 0;
            break;
          }
          if ((gsv < 0) == (g_lo < 0)) {
            s_lo = s;
            g_lo = gsv;
            if (side == -1) g_hi *= Scalar(0.5);
            side = -1;
          } else {
            s_hi = s;
            g_hi = gsv;
            if (side == +1) g_lo *= Scalar(0.5);
            side = +1;
          }
        }
        found[static_cast<std::size_t>(nfound++)] = Found{s_hi, i, dir};  // first point at/past the crossing
      }
    }
    for (int a = 1; a < nfound; ++a)  // insertion sort by time
      for (int b = a; b > 0 && found[static_cast<std::size_t>(b)].s < found[static_cast<std::size_t>(b - 1)].s; --b)
        std::swap(found[static_cast<std::size_t>(b)], found[static_cast<std::size_t>(b - 1)]);
    for (int k = 0; k < nfound; ++k) {
      const Found& f = found[static_cast<std::size_t>(k)];
      const Scalar te = f.s >= 1 ? tnew : t + f.s * h;
      events_.push_back(EventType{te, f.s >= 1 ? m.x : kernel_.dense(f.s), f.i, f.dir});
    }
    stats_.events += nfound;
    m_.g_old = g_new;
  }

  std::shared_ptr<const M> model_;
  Dop853Options opt_;
  SolveStats stats_;
  detail::Dop853Stepper<M> kernel_;
  Memory m_;
  std::vector<EventType> events_;
};

/// Integrates `model` from (t0, x0) to t_end with DOP853, calling `observer` as `options.output` says: a loop
/// over Dop853Integrator (the model is used in place, not copied).
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError when the step size underflows or max_steps is exceeded.
template <OdeModel M, class Observer = NoObserver>
SolveResult<typename M::Scalar, M::kStateSize> integrate_dop853(const M& model, typename M::Scalar t0,
                                                                const typename M::State& x0, typename M::Scalar t_end,
                                                                Observer&& observer = {},
                                                                const Dop853Options& opt = {}) {
  opt.validate(M::kStateSize);
  detail::validate_span(t0, x0, t_end);
  detail::Stopwatch clock;
  // non-owning: the model outlives this call
  Dop853Integrator<M> in(std::shared_ptr<const M>(std::shared_ptr<const M>(), &model), opt);
  in.reset(t0, x0);
  in.set_stop_time(t_end);
  return detail::run_schedule(in, t0, x0, t_end, observer, opt.output, false, clock);
}

/// DOP853 as the common `integrate(model, t0, x0, t_end, observer, options)`: code that is generic over the
/// driver (the analyses) calls `integrate` and the options type picks the driver at compile time.
template <OdeModel M, class Observer = NoObserver>
SolveResult<typename M::Scalar, M::kStateSize> integrate(const M& model, typename M::Scalar t0,
                                                         const typename M::State& x0, typename M::Scalar t_end,
                                                         Observer&& observer, const Dop853Options& opt) {
  return integrate_dop853(model, t0, x0, t_end, std::forward<Observer>(observer), opt);
}

}  // namespace gyro
