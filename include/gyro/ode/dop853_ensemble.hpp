#pragma once
/// @file
/// DOP853's ensemble form: trajectories of one model (each with its own parameters and start) advanced together,
/// one per SIMD lane, as the Taylor ensemble (taylor_ensemble.hpp) does: the same lanes (`Lanes<L>`), the same
/// schedule (a lane takes the next trajectory when its own ends, ensemble.hpp), the same right-hand side on
/// lanes: the model's generated Taylor kernel at order 0, f = x_1, compiled for AVX2 or AVX-512 where the build
/// has the model's lane kernel (gyro::taylor_lanes), else the loop kernel. Each lane has its own step control,
/// that of Dop853Integrator (Hairer's initial step, error estimate and step factor; rejected lanes retry with a
/// smaller step while their neighbours advance), so a lane's result does not depend on its neighbours. No events,
/// no dense output: a run to t_end per trajectory.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/dop853_tableau.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/ensemble.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/taylor_ensemble.hpp"

namespace gyro {

namespace detail {

template <int L, int S, class M>
std::vector<SolveResult<double, M::kStateSize>> dop853_ensemble(std::span<const M> models,
                                                                std::span<const typename M::State> x0, double t0,
                                                                double t_end, const Dop853Options& opt) {
  using Kernel = TaylorKernel<M>;
  using T = Lanes<L>;
  constexpr int N = M::kStateSize;
  using X = std::array<T, N>;
  constexpr bool kCompiled = S == taylor::kLaneStride;
  const double eps = std::numeric_limits<double>::epsilon(), rtol = opt.tolerances.rtol;
  std::array<double, N> atol;
  for (int i = 0; i < N; ++i) atol[static_cast<std::size_t>(i)] = opt.tolerances.atol_of(i);
  const double hmax = opt.max_step > 0 ? opt.max_step : t_end - t0;
  std::vector<SolveResult<double, N>> out(models.size());
  if (models.empty()) return out;
  const Stopwatch clock;
  const auto rows = std::make_unique<T[][S]>(static_cast<std::size_t>(Kernel::kRows));
  T(*const w)[S] = rows.get();
  std::array<T, static_cast<std::size_t>(Kernel::kConstants > 0 ? Kernel::kConstants : 1)> c{};
  const auto inv = taylor::reciprocals<T>();
  // f(t, x) of every lane: the DAG's order-0 coefficients
  const auto rhs = [&](const T& t, const X& x, X& f) {
    for (int i = 0; i < N; ++i) w[i][0] = x[static_cast<std::size_t>(i)];
    w[N][0] = t;
    w[N][1] = T(1.0);
    if constexpr (kCompiled)
      TaylorLaneKernel<M>::series(c.data(), w, 1);
    else
      Kernel::series(c.data(), w, inv.data(), 1);
    for (int i = 0; i < N; ++i) f[static_cast<std::size_t>(i)] = w[i][1];
  };
  // the lanes: state and compensations as vectors, the controller's memory lane by lane
  X x, xc, k[13], y, dx, bsum;  // k[1..12]: the stages, k[0] unused
  T t, tc, h;
  std::array<double, L> started, h_wanted;
  std::array<long, L> steps, attempts, rhs_evals, failures;
  std::array<bool, L> rejected, last;
  std::vector<int> starting;  // lanes that took a trajectory: k1 and the initial step to do
  const auto load = [&](int l, std::size_t j) {
    load_lane_constants<Kernel>(models[j], c, l);
    for (int i = 0; i < N; ++i) x[i][l] = x0[j][i], xc[i][l] = 0;
    t[l] = t0, tc[l] = 0, h[l] = 0, steps[l] = attempts[l] = rhs_evals[l] = failures[l] = 0;
    rejected[l] = false, started[l] = clock.seconds();
    starting.push_back(l);
  };
  LaneSchedule<L> lanes(models.size());
  for (int l = 0; l < L; ++l) load(l, lanes.active(l) ? lanes.trajectory(l) : 0);  // idle lanes: a finite problem
  const auto finish = [&](int l) {
    auto& r = out[lanes.trajectory(l)];
    r.t = t_end;
    for (int i = 0; i < N; ++i) r.x[i] = x[i][l];
    r.stats.steps = steps[l], r.stats.rhs_evals = rhs_evals[l], r.stats.error_test_failures = failures[l];
    r.stats.wall_seconds = clock.seconds() - started[l];
    if (lanes.next(l)) load(l, lanes.trajectory(l));
  };
  const auto lane_name = [&](int l) { return "trajectory " + std::to_string(lanes.trajectory(l)); };
  // Dop853Stepper::initial_step for the lanes in `starting` (after k1 = f(t0, x0))
  const auto begin = [&]() {
    if (starting.empty()) return;
    X k1;
    rhs(t, x, k1);
    T h0;
    std::array<double, L> dnf{};
    for (int l : starting) {
      for (int i = 0; i < N; ++i) k[1][i][l] = k1[i][l];
      ++rhs_evals[l];
      double f2 = 0, y2 = 0;
      for (int i = 0; i < N; ++i) {
        const double sk = atol[i] + rtol * std::abs(x[i][l]);
        f2 += (k1[i][l] / sk) * (k1[i][l] / sk);
        y2 += (x[i][l] / sk) * (x[i][l] / sk);
      }
      const double span = t_end - t[l];
      double hl = (f2 <= 1e-10 || y2 <= 1e-10) ? 1e-6 : std::sqrt(y2 / f2) * 0.01;
      h0[l] = std::min({hl, hmax, span});
      dnf[l] = f2;
    }
    for (int i = 0; i < N; ++i) y[i] = x[i] + h0 * k[1][i];
    X k2;
    rhs(t + h0, y, k2);
    for (int l : starting) {
      if (opt.initial_step == 0) ++rhs_evals[l];
      double d2 = 0;
      for (int i = 0; i < N; ++i) {
        const double sk = atol[i] + rtol * std::abs(x[i][l]);
        d2 += ((k2[i][l] - k[1][i][l]) / sk) * ((k2[i][l] - k[1][i][l]) / sk);
      }
      const double der2 = std::sqrt(d2) / h0[l];
      const double der12 = std::max(der2, std::sqrt(dnf[l]));
      const double h1 = der12 <= 1e-15 ? std::max(1e-6, h0[l] * 1e-3) : std::pow(0.01 / der12, 1.0 / 8);
      h[l] = opt.initial_step > 0 ? std::min(opt.initial_step, hmax)
                                  : std::min({100 * h0[l], h1, hmax, t_end - t[l]});
    }
    starting.clear();
  };
  // y = x + Σ (h a_j) k_j, the terms in DOP853's order
  const auto stage = [&](X& out_y, std::initializer_list<std::pair<long double, int>> terms) {
    for (int i = 0; i < N; ++i) {
      T s = x[i];
      for (const auto& [a, j] : terms) s = s + (h * T(double(a))) * k[j][i];
      out_y[i] = s;
    }
  };
  const auto combination = [&](X& out_y, std::initializer_list<std::pair<long double, int>> terms) {
    for (int i = 0; i < N; ++i) {
      auto it = terms.begin();
      T s = T(double(it->first)) * k[it->second][i];
      for (++it; it != terms.end(); ++it) s = s + T(double(it->first)) * k[it->second][i];
      out_y[i] = s;
    }
  };
  if (!(t_end > t0))
    for (int l = 0; l < L; ++l)
      while (lanes.active(l)) finish(l);
  begin();
  while (lanes.any_active()) {
    for (int l = 0; l < L; ++l) {
      last[l] = false;
      if (!lanes.active(l)) continue;
      if (++attempts[l] > opt.max_steps)
        throw SolverError("integrate_dop853_ensemble",
                          "too many steps (max_steps = " + std::to_string(opt.max_steps) + ")", t[l], lane_name(l));
      if (0.1 * std::abs(h[l]) <= std::abs(t[l]) * eps)
        throw SolverError("integrate_dop853_ensemble", "step size too small", t[l],
                          "h = " + format_value(h[l]) + " (" + lane_name(l) + ")");
      h_wanted[l] = h[l];
      if ((t[l] + 1.01 * h[l] - t_end) >= 0) h[l] = t_end - t[l], last[l] = true;
      rhs_evals[l] += 11;
    }
    // the stages of Dop853Stepper::attempt_stages on every lane, each with its own h
    namespace d = dop853;
    X& k1 = k[1];
    stage(y, {{d::a21, 1}});
    rhs(t + T(double(d::c2)) * h, y, k[2]);
    stage(y, {{d::a31, 1}, {d::a32, 2}});
    rhs(t + T(double(d::c3)) * h, y, k[3]);
    stage(y, {{d::a41, 1}, {d::a43, 3}});
    rhs(t + T(double(d::c4)) * h, y, k[4]);
    stage(y, {{d::a51, 1}, {d::a53, 3}, {d::a54, 4}});
    rhs(t + T(double(d::c5)) * h, y, k[5]);
    stage(y, {{d::a61, 1}, {d::a64, 4}, {d::a65, 5}});
    rhs(t + T(double(d::c6)) * h, y, k[6]);
    stage(y, {{d::a71, 1}, {d::a74, 4}, {d::a75, 5}, {d::a76, 6}});
    rhs(t + T(double(d::c7)) * h, y, k[7]);
    stage(y, {{d::a81, 1}, {d::a84, 4}, {d::a85, 5}, {d::a86, 6}, {d::a87, 7}});
    rhs(t + T(double(d::c8)) * h, y, k[8]);
    stage(y, {{d::a91, 1}, {d::a94, 4}, {d::a95, 5}, {d::a96, 6}, {d::a97, 7}, {d::a98, 8}});
    rhs(t + T(double(d::c9)) * h, y, k[9]);
    stage(y, {{d::a101, 1}, {d::a104, 4}, {d::a105, 5}, {d::a106, 6}, {d::a107, 7}, {d::a108, 8}, {d::a109, 9}});
    rhs(t + T(double(d::c10)) * h, y, k[10]);
    stage(y, {{d::a111, 1}, {d::a114, 4}, {d::a115, 5}, {d::a116, 6}, {d::a117, 7}, {d::a118, 8}, {d::a119, 9},
              {d::a1110, 10}});
    rhs(t + T(double(d::c11)) * h, y, k[11]);
    stage(y, {{d::a121, 1}, {d::a124, 4}, {d::a125, 5}, {d::a126, 6}, {d::a127, 7}, {d::a128, 8}, {d::a129, 9},
              {d::a1210, 10}, {d::a1211, 11}});
    rhs(t + h, y, k[12]);
    combination(bsum, {{d::b1, 1}, {d::b6, 6}, {d::b7, 7}, {d::b8, 8}, {d::b9, 9}, {d::b10, 10}, {d::b11, 11},
                       {d::b12, 12}});
    for (int i = 0; i < N; ++i) dx[i] = h * bsum[i];
    X e5;
    combination(e5, {{d::er1, 1}, {d::er6, 6}, {d::er7, 7}, {d::er8, 8}, {d::er9, 9}, {d::er10, 10}, {d::er11, 11},
                     {d::er12, 12}});
    // each lane: Hairer's error (q = 1/e²), then accept or reject as Dop853Integrator::advance_one
    std::array<bool, L> accepted{};
    for (int l = 0; l < L; ++l) {
      if (!lanes.active(l)) continue;
      bool finite = true;
      double err = 0, err2 = 0;
      for (int i = 0; i < N; ++i) {
        finite = finite && std::isfinite(dx[i][l]);
        const double inv_sk = 1 / (atol[i] + rtol * std::max(std::abs(x[i][l]), std::abs(x[i][l] + dx[i][l])));
        const double e3 = bsum[i][l] - double(d::bhh1) * k1[i][l] - double(d::bhh2) * k[9][i][l] -
                          double(d::bhh3) * k[12][i][l];
        err += (e5[i][l] * inv_sk) * (e5[i][l] * inv_sk);
        err2 += (e3 * inv_sk) * (e3 * inv_sk);
      }
      double deno = err + 0.01 * err2;
      if (deno <= 0) deno = 1;
      double q = finite ? (N * deno) / ((h[l] * h[l]) * (err * err)) : 0;
      if (std::isnan(q)) q = 0;
      if (!(q >= 1)) {  // reject: the same lane retries with a smaller step
        h[l] *= std::max(0.333, step_factor(q));
        rejected[l] = true;
        ++failures[l];
        continue;
      }
      accepted[l] = true;
      for (int i = 0; i < N; ++i) {
        if (opt.compensated) {
          const double yi = dx[i][l] - xc[i][l];
          const double xnew = x[i][l] + yi;
          xc[i][l] = (xnew - x[i][l]) - yi;
          x[i][l] = xnew;
        } else {
          x[i][l] += dx[i][l];
        }
      }
      const double hl = h[l];
      if (opt.compensated) {
        const double ty = hl - tc[l];
        const double tnew = t[l] + ty;
        tc[l] = (tnew - t[l]) - ty;
        t[l] = tnew;
      } else {
        t[l] += hl;
      }
      if (last[l]) t[l] = t_end;
      ++steps[l];
      ++rhs_evals[l];  // f at the new point, the next step's k1
      double hnew = std::min(hl * std::clamp(step_factor(q), 0.333, 6.0), hmax);
      if (rejected[l]) hnew = std::min(hnew, hl);
      rejected[l] = false;
      h[l] = last[l] ? h_wanted[l] : hnew;
    }
    // first same as last: f at the accepted lanes' new points
    X knew;
    rhs(t, x, knew);
    for (int l = 0; l < L; ++l)
      if (accepted[l])
        for (int i = 0; i < N; ++i) k1[i][l] = knew[i][l];
    for (int l = 0; l < L; ++l)
      if (accepted[l] && last[l]) finish(l);
    begin();
  }
  return out;
}

}  // namespace detail

/// Integrates trajectory j (model models[j] from (t0, x0[j])) to t_end for every j with DOP853, L at a time in
/// SIMD lanes (L = 0: the widest this processor runs, ensemble_lanes<M>(); or 4 or 8), each lane with the step
/// control of integrate_dop853 (options as Dop853Options: tolerances, max_steps per trajectory, max_step,
/// initial_step, compensated; no output schedule, events or fixed step). The right-hand side on lanes is the
/// model's generated Taylor kernel at order 0 (HasTaylorKernel). Returns the end of each trajectory.
/// @throws InvalidParameter for bad options, sizes or initial values; SolverError as Dop853Integrator::step.
template <int L = 0, OdeModel M>
  requires HasTaylorKernel<M> && std::same_as<typename M::Scalar, double> && (L == 0 || L == 4 || L == 8)
std::vector<SolveResult<double, M::kStateSize>> integrate_dop853_ensemble(std::span<const M> models,
                                                                          std::span<const typename M::State> x0,
                                                                          double t0, double t_end,
                                                                          const Dop853Options& opt = {}) {
  opt.validate(M::kStateSize);
  if (opt.fixed_step != 0)
    throw InvalidParameter("fixed_step", "0 with the ensemble driver", detail::format_value(opt.fixed_step));
  detail::validate_ensemble(models, x0, t0, t_end);
  constexpr int kL = L;
  const int lanes = kL == 0 ? ensemble_lanes<M>() : kL;
  const auto run = [&]<int W>() {
#if !defined(GYRO_LANES_SANITIZED)
    if constexpr (HasTaylorLaneKernel<M>)
      if (TaylorLaneKernel<M>::width() >= W)
        return detail::dop853_ensemble<W, detail::taylor::kLaneStride>(models, x0, t0, t_end, opt);
#endif
    return detail::dop853_ensemble<W, detail::taylor::kStride>(models, x0, t0, t_end, opt);
  };
  return lanes == 8 ? run.template operator()<8>() : run.template operator()<4>();
}

}  // namespace gyro
