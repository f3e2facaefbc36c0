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
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/dop853_tableau.hpp"
#include "gyro/ode/model.hpp"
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

/// Options of integrate_dop853. Defaults in brackets.
struct Dop853Options {
  Tolerances tolerances;           ///< [rtol 1e-8, atol 1e-10]
  OutputSchedule output;           ///< [end_only]
  long max_steps = 1'000'000'000;  ///< accepted + rejected steps before SolverError [1e9]
  double initial_step = 0;         ///< first step; 0 = Hairer's automatic estimate [0]
  double max_step = 0;             ///< largest step; 0 = unbounded [0]
  double fixed_step = 0;           ///< > 0: constant steps, no error control (order studies) [0]
  double event_tolerance = 0;      ///< absolute time tolerance of event location; 0 = 64 ulp of t [0]
  bool compensated = true;         ///< Kahan summation of t and x [true]
  /// Events: g is checked for sign changes on this many equal parts of each step (1..16), so that
  /// crossings closer together than a step are found [4]
  int event_subdivisions = 4;
  static constexpr int kMaxEventSubdivisions = 16;

  void validate(int n) const {
    if (fixed_step == 0) tolerances.validate(n);
    output.validate();
    if (max_steps < 1) throw InvalidParameter("max_steps", "an integer >= 1", std::to_string(max_steps));
    detail::require_non_negative("initial_step", initial_step);
    detail::require_non_negative("max_step", max_step);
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

  Dop853Stepper(const M& model, const Dop853Options& opt, SolveStats& stats)
      : model_(model), opt_(opt), stats_(stats), rtol_(Scalar(opt.tolerances.rtol)) {
    for (int i = 0; i < N; ++i) atol_[i] = Scalar(opt.tolerances.atol_of(i));
  }

  /// The model writes its derivative component by component; through a local, which the compiler keeps
  /// in registers, the stage vector is stored whole, so the next stage's packed loads of it are forwarded
  /// from the store instead of stalling on it (Cardan gyro: up to 6 ns of a 30 ns RHS).
  void rhs(Scalar t, const State& x, State& dx) {
    State local;
    model_.rhs(t, x, local);
    dx = local;
    ++stats_.rhs_evals;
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
    for (int i = 0; i < N; ++i) sk[i] = S(opt_.tolerances.atol_of(i)) + S(opt_.tolerances.rtol) * std::abs(x[i]);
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
  const M& model_;
  const Dop853Options& opt_;
  SolveStats& stats_;
  Scalar rtol_;
  State atol_;
};

/// Hairer's step-size factor 0.9 e^(-1/8) from q = 1/e^2: four square roots, several times cheaper than std::pow.
template <class Scalar>
Scalar step_factor(Scalar q) {
  return Scalar(0.9) * std::sqrt(std::sqrt(std::sqrt(std::sqrt(q))));
}

}  // namespace detail

/// Integrates `model` from (t0, x0) to t_end with DOP853, calling `observer` as `options.output` says.
/// @throws InvalidParameter for bad options or initial values.
/// @throws SolverError when the step size underflows or max_steps is exceeded.
template <OdeModel M, class Observer = NoObserver>
SolveResult<typename M::Scalar, M::kStateSize> integrate_dop853(const M& model, typename M::Scalar t0,
                                                                const typename M::State& x0, typename M::Scalar t_end,
                                                                Observer&& observer = {},
                                                                const Dop853Options& opt = {}) {
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  constexpr int N = M::kStateSize;
  opt.validate(N);
  detail::validate_span(t0, x0, t_end);

  detail::Stopwatch clock;
  SolveResult<Scalar, N> result{t0, x0, {}, Termination::reached_end};
  SolveStats& stats = result.stats;
  detail::Dop853Stepper<M> st(model, opt, stats);
  const bool adaptive = opt.fixed_step == 0;
  const auto finish = [&](Scalar t, const State& x, Termination why) {
    result.t = t;
    result.x = x;
    result.termination = why;
    stats.wall_seconds = clock.seconds();
    return result;
  };

  if (!detail::notify_sample(observer, t0, x0)) return finish(t0, x0, Termination::observer_stop);
  if (t_end == t0) return finish(t0, x0, Termination::reached_end);

  Scalar t = t0, tc = 0;  // time and its Kahan compensation
  State x = x0, xc = State::Zero();
  st.rhs(t, x, st.k1_);

  constexpr bool kEvents = HasEvents<M>;
  using EventVec = Eigen::Matrix<Scalar, kEvents ? event_count<M>() : 1, 1>;
  EventVec g_old, g_new;
  if constexpr (kEvents) model.events(t, x, g_old);

  const Scalar span = t_end - t0;
  const Scalar hmax = opt.max_step > 0 ? Scalar(opt.max_step) : span;
  Scalar h = adaptive
                 ? (opt.initial_step > 0 ? std::min(Scalar(opt.initial_step), hmax) : st.initial_step(t, x, hmax, span))
                 : Scalar(opt.fixed_step);
  long fixed_index = 0;  // fixed-step mode: t = t0 + n h, exactly
  long uniform_k = 1;    // next uniform output index
  bool rejected = false, last = false;
  long attempts = 0;
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();

  while (true) {
    if (++attempts > opt.max_steps)
      throw SolverError("integrate_dop853", "too many steps (max_steps = " + std::to_string(opt.max_steps) + ")",
                        static_cast<double>(t));
    if (Scalar(0.1) * std::abs(h) <= std::abs(t) * eps)
      throw SolverError("integrate_dop853", "step size too small", static_cast<double>(t),
                        "h = " + detail::format_value(h) + " (the problem may be stiff or singular)");
    if ((t + Scalar(1.01) * h - t_end) >= 0 || (!adaptive && t + h >= t_end)) {
      h = t_end - t;
      last = true;
    }
    const Scalar q = st.attempt(t, x, h, adaptive);  // 1 / error^2
    if (!adaptive && !(q > 0))
      throw SolverError("integrate_dop853", "non-finite state", static_cast<double>(t),
                        "the right-hand side returned NaN or Inf with a fixed step");
    if (!(q >= 1)) {  // reject
      h *= std::max(Scalar(0.333), detail::step_factor(q));
      rejected = true;
      last = false;
      ++stats.error_test_failures;
      continue;
    }
    // accept: x += dx, t += h, both compensated
    State xnew;
    Scalar tnew;
    if (opt.compensated) {
      const State y = st.dx_ - xc;
      xnew = x + y;
      xc = (xnew - x) - y;
      const Scalar ty = h - tc;
      tnew = t + ty;
      tc = (tnew - t) - ty;
    } else {
      xnew = x + st.dx_;
      tnew = t + h;
    }
    if (!adaptive) tnew = last ? t_end : t0 + Scalar(++fixed_index) * h;
    if (last) tnew = t_end;
    ++stats.steps;
    st.rhs(tnew, xnew, st.knew_);

    bool dense_ready = false;
    const auto ensure_dense = [&] {
      if (!dense_ready) st.prepare_dense(t, x, xnew, h);
      dense_ready = true;
    };

    // events in (t, tnew]: locate each crossing on the dense output, report in time order
    Scalar t_stop = tnew;
    bool stop_at_event = false;
    State x_stop = xnew;
    if constexpr (kEvents) {
      model.events(tnew, xnew, g_new);
      // g is sampled at the step ends and at event_subdivisions - 1 interior points of the dense
      // output, so that several crossings within one step (a step can span a whole oscillation) are seen.
      struct Found {
        Scalar s;
        int i;
        int dir;
      };
      constexpr int kMaxFound = M::kEventCount * Dop853Options::kMaxEventSubdivisions;
      std::array<Found, (kMaxFound > 1 ? kMaxFound : 2)> found{};  // >= 2: keeps GCC 12 -Warray-bounds quiet
      int nfound = 0;
      const int K = opt.event_subdivisions;
      std::array<EventVec, Dop853Options::kMaxEventSubdivisions + 1> gs;
      gs[0] = g_old;
      gs[static_cast<std::size_t>(K)] = g_new;
      if (K > 1) {
        ensure_dense();
        for (int j = 1; j < K; ++j) {
          const Scalar sj = Scalar(j) / Scalar(K);
          model.events(t + sj * h, st.dense(sj), gs[static_cast<std::size_t>(j)]);
        }
      }
      const Scalar tol_t = opt.event_tolerance > 0 ? Scalar(opt.event_tolerance)
                                                   : Scalar(64) * eps * std::max(std::abs(tnew), Scalar(1));
      const Scalar tol_s = tol_t / std::abs(h);
      for (int i = 0; i < M::kEventCount; ++i) {
        for (int j = 0; j < K; ++j) {
          const Scalar a = gs[static_cast<std::size_t>(j)][i], b = gs[static_cast<std::size_t>(j + 1)][i];
          if (a == 0 || !((a < 0 && b >= 0) || (a > 0 && b <= 0))) continue;
          const int dir = a < 0 ? +1 : -1;
          const int want = model.event_direction(i);
          if (want != 0 && want != dir) continue;
          ensure_dense();
          // Illinois (modified regula falsi) on s in [j/K, (j+1)/K]
          Scalar s_lo = Scalar(j) / Scalar(K), s_hi = Scalar(j + 1) / Scalar(K), g_lo = a, g_hi = b;
          int side = 0;
          for (int it = 0; it < 200 && (s_hi - s_lo) > tol_s && g_hi != 0; ++it) {
            Scalar s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
            if (!(s > s_lo && s < s_hi)) s = Scalar(0.5) * (s_lo + s_hi);
            EventVec gv;
            model.events(t + s * h, st.dense(s), gv);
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
        const Scalar te = (found[k].s >= 1) ? tnew : t + found[k].s * h;
        const State xe = (found[k].s >= 1) ? xnew : st.dense(found[k].s);
        ++stats.events;
        // uniform outputs before the event come first
        if (opt.output.kind == OutputSchedule::Kind::uniform) {
          ensure_dense();
          for (;; ++uniform_k) {
            const Scalar to = t0 + Scalar(uniform_k) * Scalar(opt.output.dt);
            if (to >= te || to > t_end) break;
            if (!detail::notify_sample(observer, to, st.dense((to - t) / h)))
              return finish(to, st.dense((to - t) / h), Termination::observer_stop);
          }
        }
        if (!detail::notify_event(observer, Event<Scalar, N>{te, xe, found[k].i, found[k].dir})) {
          stop_at_event = true;
          t_stop = te;
          x_stop = xe;
          break;
        }
      }
      g_old = g_new;
    }
    if (stop_at_event) return finish(t_stop, x_stop, Termination::event_stop);

    // output
    if (opt.output.kind == OutputSchedule::Kind::uniform) {
      for (;; ++uniform_k) {
        const Scalar to = t0 + Scalar(uniform_k) * Scalar(opt.output.dt);
        if (to >= tnew || to > t_end) break;
        ensure_dense();
        const State xo = st.dense((to - t) / h);
        if (!detail::notify_sample(observer, to, xo)) return finish(to, xo, Termination::observer_stop);
      }
      if (last) {
        if (!detail::notify_sample(observer, tnew, xnew)) return finish(tnew, xnew, Termination::observer_stop);
      }
    } else if (opt.output.kind == OutputSchedule::Kind::every_step) {
      if (last || stats.steps % opt.output.every == 0)
        if (!detail::notify_sample(observer, tnew, xnew)) return finish(tnew, xnew, Termination::observer_stop);
    } else if (last) {
      if (!detail::notify_sample(observer, tnew, xnew)) return finish(tnew, xnew, Termination::observer_stop);
    }

    x = xnew;
    t = tnew;
    st.k1_ = st.knew_;
    if (last) break;
    if (adaptive) {
      Scalar hnew = std::min(h * std::clamp(detail::step_factor(q), Scalar(0.333), Scalar(6)), hmax);
      if (rejected) hnew = std::min(hnew, h);
      rejected = false;
      h = hnew;
    }
  }
  return finish(t, x, Termination::reached_end);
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
