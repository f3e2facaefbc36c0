#pragma once
/// @file
/// The Taylor driver's ensemble form: trajectories of one model (a sweep's or a Monte Carlo's points, each with
/// its own parameter values and initial state) advanced together, one per lane of a SIMD vector (taylor_lanes.hpp):
/// the generated kernel runs once per step on `Lanes<L>`, so every operation serves L trajectories. Each lane
/// keeps its own order (from its own tolerance regime), step size (Jorba–Zou, as TaylorIntegrator), compensated
/// time and state, and takes the next trajectory when its own ends (ensemble.hpp): the coefficients of order k
/// do not depend on the order a neighbour needs, so a lane's result does not depend on its neighbours. No events,
/// no dense output: a run to t_end per trajectory.
///
/// The kernel: the model's lane kernel compiled for AVX-512 (8 lanes) or AVX2 + FMA (4 lanes) when the build has
/// one (gyro::taylor_lanes, HasTaylorLaneKernel) and the processor runs it, else the header's loop over the orders
/// on baseline vectors (slower, the same results within rounding).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/taylor_series.hpp"
#include "gyro/ode/ensemble.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/ode/taylor_kernel.hpp"
#include "gyro/ode/taylor_lanes.hpp"
#include "gyro/ode/taylor_tape.hpp"

namespace gyro {

/// The widest lanes the ensemble drivers run model M on here: the compiled lane kernel's (8 with AVX-512, 4 with
/// AVX2), else 4 (the loop kernel on baseline vectors).
template <class M>
int ensemble_lanes() {
  if constexpr (HasTaylorLaneKernel<M>)
    return TaylorLaneKernel<M>::width() >= 8 ? 8 : 4;
  else
    return 4;
}

namespace detail {

/// Lane l's constants of the generated kernel from model's own recorded tape (its parameter values).
/// @throws std::logic_error when the kernel was generated from another rhs.
template <class Kernel, class M, class C>
void load_lane_constants(const M& model, C& c, int l) {
  const gyro::taylor::Tape<double> tape = gyro::taylor::record<double>(model);
  if (tape.signature() != Kernel::kSignature)
    throw std::logic_error("the ensemble drivers: the generated Taylor kernel does not match the model's rhs");
  int k = 0;
  for (std::size_t n = 0; n < tape.nodes.size(); ++n)
    if (tape.nodes[n].op == gyro::taylor::Op::constant) c[static_cast<std::size_t>(k++)][l] = tape.values[n];
}

/// No event callback: the ensemble runs each trajectory to t_end.
struct NoEnsembleEvents {};

template <int L, int S, class M, class OnEvent = NoEnsembleEvents>
std::vector<SolveResult<double, M::kStateSize>> taylor_ensemble(std::span<const M> models,
                                                                std::span<const typename M::State> x0, double t0,
                                                                double t_end, const TaylorOptions& opt,
                                                                OnEvent&& on_event = {}) {
  using Kernel = TaylorKernel<M>;
  constexpr bool kEvents = Kernel::kEventCount > 0 && !std::is_same_v<std::decay_t<OnEvent>, NoEnsembleEvents>;
  static_assert(!kEvents || S == detail::taylor::kStride, "events run on the loop kernel's rows (nodes_at)");
  using T = Lanes<L>;
  constexpr int N = M::kStateSize;
  // S = kLaneStride: the compiled lane kernel (orders <= kMaxLaneOrder); S = kStride: the header's loop kernel
  constexpr bool kCompiled = S == detail::taylor::kLaneStride;
  const double rtol = opt.tolerances.rtol, atol = opt.tolerances.atol;
  const int p_rel = TaylorOptions::order_for(rtol), p_abs = TaylorOptions::order_for(atol > 0 ? atol : rtol);
  const auto inv = detail::taylor::reciprocals<T>();
  std::vector<SolveResult<double, N>> out(models.size());
  if (models.empty()) return out;
  const detail::Stopwatch clock;
  const auto rows = std::make_unique<T[][S]>(static_cast<std::size_t>(Kernel::kRows));  // zeros
  T(*const w)[S] = rows.get();
  std::array<T, static_cast<std::size_t>(Kernel::kConstants > 0 ? Kernel::kConstants : 1)> c{};
  // the lanes' states as vectors (x_i, its Kahan compensation, t and its compensation): the step is vector
  // operations (detail::taylor::lane_step), each lane's arithmetic that of TaylorIntegrator::step
  LaneStep<L, N> s;
  s.t_end = t_end, s.max_step = opt.max_step;
  std::array<double, L> started;
  std::array<long, L> steps;
  // per lane and event function: the time of the last crossing reported (the next step sees it again at s = 0)
  std::array<std::array<double, static_cast<std::size_t>(kEvents ? Kernel::kEventCount : 1)>, L> last_event;
  std::vector<detail::taylor::Crossing<double>> found;  // a lane's crossings in its step
  // lane l takes trajectory j: its constants from its own model's recorded tape, its start
  const auto load = [&](int l, std::size_t j) {
    load_lane_constants<Kernel>(models[j], c, l);
    for (int i = 0; i < N; ++i) s.x[i][l] = x0[j][i], s.xc[i][l] = 0;
    s.t[l] = t0, s.tc[l] = 0, steps[l] = 0, started[l] = clock.seconds();
    last_event[static_cast<std::size_t>(l)].fill(-std::numeric_limits<double>::infinity());
  };
  LaneSchedule<L> lanes(models.size());
  for (int l = 0; l < L; ++l) load(l, lanes.active(l) ? lanes.trajectory(l) : 0);  // idle lanes: a finite problem
  // ends lane l's trajectory at t_end, or at (te, xe) where its event callback stopped it
  const auto finish = [&](int l, const double* te = nullptr, const typename M::State* xe = nullptr) {
    auto& r = out[lanes.trajectory(l)];
    r.t = te ? *te : t_end;
    for (int i = 0; i < N; ++i) r.x[i] = xe ? (*xe)[i] : s.x[i][l];
    if (te) r.termination = Termination::observer_stop;
    r.stats.steps = r.stats.rhs_evals = steps[l];
    r.stats.wall_seconds = clock.seconds() - started[l];
    if (lanes.next(l)) load(l, lanes.trajectory(l));
  };
  if (!(t_end > t0))
    for (int l = 0; l < L; ++l)
      while (lanes.active(l)) finish(l);
  while (lanes.any_active()) {
    // each lane's order from its own regime (Jorba–Zou); the kernel runs to the largest
    s.p_max = 2;
    for (int l = 0; l < L; ++l) {
      double xnorm = 0;
      for (int i = 0; i < N; ++i) xnorm = std::max(xnorm, std::abs(s.x[i][l]));
      const bool relative = rtol * xnorm > atol;
      s.order[l] = relative ? p_rel : p_abs;
      s.m[l] = relative ? xnorm : 1.0;
      s.active[l] = lanes.active(l) ? 1 : 0;
      if (lanes.active(l)) s.p_max = std::max(s.p_max, relative ? p_rel : p_abs);
    }
    s.uniform = true;
    for (int l = 0; l < L; ++l) {
      s.order[l] = std::min(s.order[l], double(s.p_max));  // idle lanes
      s.uniform = s.uniform && s.order[l] == s.p_max;
    }
    for (int i = 0; i < N; ++i) w[i][0] = s.x[i];
    w[N][0] = s.t;
    w[N][1] = T(1.0);
    const T t_before = s.t;
    if constexpr (kCompiled) {
      TaylorLaneKernel<M>::series(c.data(), w, s.p_max);
      TaylorLaneKernel<M>::step(s, w);
    } else {
      Kernel::series(c.data(), w, inv.data(), s.p_max);
      detail::taylor::lane_step<T>(s, const_cast<const T(*)[S]>(w));
    }
    // the event functions' order-p_max coefficients (their rows up to p_max − 1 are the series')
    if constexpr (kEvents) Kernel::nodes_at(c.data(), w, inv.data(), s.p_max);
    for (int l = 0; l < L; ++l) {
      if (!lanes.active(l)) continue;
      const auto which = [&] { return " (trajectory " + std::to_string(lanes.trajectory(l)) + ")"; };
      if (++steps[l] > opt.max_steps)
        throw SolverError("integrate_taylor_ensemble",
                          "too many steps (max_steps = " + std::to_string(opt.max_steps) + ")", t_before[l], which());
      if (!(0.1 * s.h[l] > std::abs(t_before[l]) * std::numeric_limits<double>::epsilon()))
        throw SolverError("integrate_taylor_ensemble", "step size too small", t_before[l],
                          "h = " + detail::format_value(s.h[l]) + which());
      for (int i = 0; i < N; ++i)
        if (!std::isfinite(s.dx[i][l]))
          throw SolverError("integrate_taylor_ensemble", "non-finite state", t_before[l],
                            "the Taylor coefficients" + which());
      if constexpr (kEvents) {
        // TaylorIntegrator::locate_events on lane l: the roots of its event polynomials in (0, h], in time order
        const int p = static_cast<int>(s.order[l]);
        const double h = s.h[l], tb = t_before[l], ta = s.t[l];
        const double tol = opt.event_tolerance > 0
                               ? opt.event_tolerance
                               : 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(ta), std::abs(h));
        const M& model = models[lanes.trajectory(l)];
        detail::taylor::event_crossings(
            Kernel::kEventCount, p, h, tol, tb, last_event[static_cast<std::size_t>(l)].data(),
            [&](int i, int k) { return Kernel::event_coefficient(c.data(), const_cast<const T(*)[S]>(w), i, k)[l]; },
            [&](int i) { return model.event_direction(i); }, found);
        bool stopped = false;
        for (const auto& f : found) {
          const bool at_end = f.s >= h;
          Event<double, N> e{at_end ? ta : tb + f.s, {}, f.i, f.dir};
          for (int i = 0; i < N; ++i) {
            if (at_end) {
              e.x[i] = s.x[i][l];
              continue;
            }
            double v = w[i][p][l];
            for (int k = p - 1; k >= 0; --k) v = v * f.s + w[i][k][l];  // the lane's step polynomial
            e.x[i] = v;
          }
          last_event[static_cast<std::size_t>(l)][static_cast<std::size_t>(f.i)] = e.t;
          ++out[lanes.trajectory(l)].stats.events;
          if (!on_event(lanes.trajectory(l), static_cast<const Event<double, N>&>(e))) {
            const typename M::State xe = e.x;
            finish(l, &e.t, &xe);
            stopped = true;
            break;
          }
        }
        if (stopped) continue;
      }
      if (s.last[l] != 0) finish(l);
    }
  }
  return out;
}

/// integrate_taylor_ensemble's checks of its arguments. @throws InvalidParameter naming the value.
template <class M>
void validate_taylor_ensemble(std::span<const M> models, std::span<const typename M::State> x0, double t0,
                              double t_end, const TaylorOptions& opt) {
  opt.validate(M::kStateSize);
  if (opt.order != 0 || opt.fixed_step != 0)
    throw InvalidParameter("order", "0 with the ensemble driver (its order comes from the tolerance)",
                           std::to_string(opt.order));
  validate_ensemble(models, x0, t0, t_end);
}

/// The ensemble on L lanes: the compiled lane kernel when this processor runs it and the orders fit, else the
/// loop kernel.
template <int L, class M, class OnEvent = NoEnsembleEvents>
std::vector<SolveResult<double, M::kStateSize>> taylor_ensemble(std::span<const M> models,
                                                                std::span<const typename M::State> x0, double t0,
                                                                double t_end, const TaylorOptions& opt,
                                                                OnEvent&& on_event = {}) {
  if constexpr (!std::is_same_v<std::decay_t<OnEvent>, NoEnsembleEvents>)  // events: the loop kernel's rows
    return taylor_ensemble<L, detail::taylor::kStride>(models, x0, t0, t_end, opt, on_event);
#if !defined(GYRO_LANES_SANITIZED)
  if constexpr (HasTaylorLaneKernel<M>) {
    const double eps = std::min(opt.tolerances.rtol, opt.tolerances.atol > 0 ? opt.tolerances.atol : 1.0);
    if (TaylorLaneKernel<M>::width() >= L && TaylorOptions::order_for(eps) <= detail::taylor::kMaxLaneOrder)
      return taylor_ensemble<L, detail::taylor::kLaneStride>(models, x0, t0, t_end, opt);
  }
#endif
  return taylor_ensemble<L, detail::taylor::kStride>(models, x0, t0, t_end, opt, on_event);
}

}  // namespace detail

/// Integrates trajectory j (model models[j] from (t0, x0[j])) to t_end for every j, L at a time in SIMD lanes
/// (L = 0: the widest this processor runs, ensemble_lanes<M>(); or 4 or 8), with the Taylor driver's order and
/// step control per lane (options as TaylorOptions: tolerances, max_steps per trajectory, max_step; no output
/// schedule, order or fixed step). Returns the end of each trajectory (stats: its steps, its wall time from the
/// moment its lane took it).
/// @throws InvalidParameter for bad options, sizes or initial values; SolverError as TaylorIntegrator::step.
template <int L = 0, OdeModel M>
  requires HasTaylorKernel<M> && std::same_as<typename M::Scalar, double> && (L == 0 || L == 4 || L == 8)
std::vector<SolveResult<double, M::kStateSize>> integrate_taylor_ensemble(std::span<const M> models,
                                                                          std::span<const typename M::State> x0,
                                                                          double t0, double t_end,
                                                                          const TaylorOptions& opt = {}) {
  detail::validate_taylor_ensemble(models, x0, t0, t_end, opt);
  if constexpr (L == 0)
    return ensemble_lanes<M>() == 8 ? detail::taylor_ensemble<8>(models, x0, t0, t_end, opt)
                                    : detail::taylor_ensemble<4>(models, x0, t0, t_end, opt);
  else
    return detail::taylor_ensemble<L>(models, x0, t0, t_end, opt);
}

/// The same with events: each lane locates its own trajectory's crossings of the model's event functions as
/// TaylorIntegrator does (the roots of their Taylor polynomials in each step, to round-off) and calls
/// `on_event(j, event)` for trajectory j's, in time order; false ends trajectory j there (its result then is the
/// event's time and state, termination observer_stop). The lanes run the header's loop kernel (L = 0: 4 lanes).
template <int L = 0, OdeModel M, class OnEvent>
  requires HasTaylorKernel<M> && HasEvents<M> && std::same_as<typename M::Scalar, double> &&
           (L == 0 || L == 4 || L == 8) &&
           std::is_invocable_r_v<bool, OnEvent&, std::size_t, const Event<double, M::kStateSize>&>
std::vector<SolveResult<double, M::kStateSize>> integrate_taylor_ensemble(std::span<const M> models,
                                                                          std::span<const typename M::State> x0,
                                                                          double t0, double t_end,
                                                                          const TaylorOptions& opt, OnEvent&& on_event) {
  detail::validate_taylor_ensemble(models, x0, t0, t_end, opt);
  return detail::taylor_ensemble<L == 0 ? 4 : L>(models, x0, t0, t_end, opt, on_event);
}

}  // namespace gyro
