#pragma once
/// @file
/// The Taylor driver's ensemble form: L trajectories of one model (a sweep's or a Monte Carlo's points, each with
/// its own parameter values and initial state) advanced together, one per lane of a SIMD vector: the generated
/// kernel (taylor_kernel.hpp) runs once per step on `Lanes<L>`, so every operation serves L trajectories. Each
/// lane keeps its own order (from its own tolerance regime), step size (Jorba–Zou, as TaylorIntegrator),
/// compensated time and state: the coefficients of order k do not depend on the order a neighbour needs, so a
/// lane's result does not depend on its neighbours. No events, no dense output: a run to t_end per lane.
///
/// Measured (docs/taylor.md): slower per trajectory than the scalar driver (0.55× on the Cardan gyro), whose
/// unrolled kernel already runs each convolution as 4-wide dot products; the lanes use the kernel's run-time
/// order loop (the unrolled one on Lanes costs 15 s more to compile and reached 0.75×). Kept for what it does
/// right (lanes independent, results equal to the scalar driver's within rounding) until a layout that wins.

// GCC notes that a 32-byte vector passed by value would use another ABI with AVX: every use here is inline
#pragma GCC diagnostic ignored "-Wpsabi"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/ode/detail/taylor_series.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/ode/taylor_kernel.hpp"
#include "gyro/ode/taylor_tape.hpp"

namespace gyro {

/// L doubles, one per trajectory, in one GCC vector (L = 4: an AVX2 register, two SSE2 ones in the baseline
/// build): the arithmetic the kernels need, with sin, cos and exp lane by lane for argument-dependent lookup.
namespace detail {
// GCC drops a vector_size that depends on a template parameter: one type per width
using DoubleVector4 = double __attribute__((vector_size(32)));
using DoubleVector8 = double __attribute__((vector_size(64)));
}  // namespace detail

template <int L>
  requires(L == 4 || L == 8)
struct Lanes {
  using V = std::conditional_t<L == 4, detail::DoubleVector4, detail::DoubleVector8>;
  V v;
  Lanes() = default;
  Lanes(double s) : v(V{} + s) {}  // NOLINT: a constant of the kernel is the same in every lane
  explicit Lanes(const V& x) : v(x) {}
  double& operator[](int i) { return reinterpret_cast<double*>(&v)[i]; }
  double operator[](int i) const { return v[i]; }
  friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(const Lanes& a) { return Lanes(-a.v); }
  Lanes& operator+=(const Lanes& b) { return v += b.v, *this; }
  Lanes& operator-=(const Lanes& b) { return v -= b.v, *this; }
  Lanes& operator*=(const Lanes& b) { return v *= b.v, *this; }
  Lanes& operator/=(const Lanes& b) { return v /= b.v, *this; }
  friend Lanes sin(const Lanes& a) { return map(a, [](double x) { return std::sin(x); }); }
  friend Lanes cos(const Lanes& a) { return map(a, [](double x) { return std::cos(x); }); }
  friend Lanes exp(const Lanes& a) { return map(a, [](double x) { return std::exp(x); }); }

 private:
  template <class F>
  static Lanes map(const Lanes& a, F f) {
    Lanes r;
    for (int i = 0; i < L; ++i) r.v[i] = f(a.v[i]);
    return r;
  }
};

/// Integrates trajectory j (model models[j] from (t0, x0[j])) to t_end for every j, L at a time in SIMD lanes,
/// with the Taylor driver's order and step control per lane (options as TaylorOptions: tolerances, max_steps,
/// max_step; no output schedule, order or fixed step). A last group of fewer than L repeats its last trajectory
/// in the spare lanes. Returns the end of each trajectory (stats per trajectory: steps, wall time of its group).
/// @throws InvalidParameter for bad options, sizes or initial values; SolverError as TaylorIntegrator::step.
template <int L = 4, OdeModel M>
  requires HasTaylorKernel<M> && std::same_as<typename M::Scalar, double>
std::vector<SolveResult<double, M::kStateSize>> integrate_taylor_ensemble(std::span<const M> models,
                                                                          std::span<const typename M::State> x0,
                                                                          double t0, double t_end,
                                                                          const TaylorOptions& opt = {}) {
  using Kernel = TaylorKernel<M>;
  using T = Lanes<L>;
  constexpr int N = M::kStateSize;
  constexpr int kStride = detail::taylor::kStride;
  opt.validate(N);
  if (opt.order != 0 || opt.fixed_step != 0)
    throw InvalidParameter("order", "0 with the ensemble driver (its order comes from the tolerance)",
                           std::to_string(opt.order));
  if (models.size() != x0.size())
    throw InvalidParameter("x0", "one initial state per model (" + std::to_string(models.size()) + ")",
                           std::to_string(x0.size()) + " states");
  for (const auto& x : x0) detail::validate_span(t0, x, t_end);
  const double rtol = opt.tolerances.rtol, atol = opt.tolerances.atol;
  const int p_rel = TaylorOptions::order_for(rtol), p_abs = TaylorOptions::order_for(atol > 0 ? atol : rtol);
  const auto inv = detail::taylor::reciprocals<T>();
  const auto inv_d = detail::taylor::reciprocals<double>();
  std::vector<SolveResult<double, N>> out(models.size());
  alignas(64) T w[Kernel::kRows][kStride];
  std::array<T, static_cast<std::size_t>(Kernel::kConstants > 0 ? Kernel::kConstants : 1)> c{};
  for (std::size_t first = 0; first < models.size(); first += L) {
    const detail::Stopwatch clock;
    std::array<std::size_t, L> traj;
    for (int l = 0; l < L; ++l) traj[l] = std::min(first + static_cast<std::size_t>(l), models.size() - 1);
    // each lane's constants from its own model's recorded tape
    for (int l = 0; l < L; ++l) {
      const taylor::Tape<double> tape = taylor::record<double>(models[traj[l]]);
      if (tape.signature() != Kernel::kSignature)
        throw std::logic_error("integrate_taylor_ensemble: the generated Taylor kernel does not match the model");
      int k = 0;
      for (std::size_t n = 0; n < tape.nodes.size(); ++n)
        if (tape.nodes[n].op == taylor::Op::constant) c[static_cast<std::size_t>(k++)][l] = tape.values[n];
    }
    for (auto& r : w) std::fill(std::begin(r), std::end(r), T(0.0));
    std::array<double, L> t, tc{}, done_at{};
    std::array<Eigen::Matrix<double, N, 1>, L> x, xc;
    std::array<long, L> steps{};
    std::array<bool, L> done{};
    for (int l = 0; l < L; ++l) {
      t[l] = t0;
      x[l] = x0[traj[l]];
      xc[l].setZero();
      done[l] = !(t_end > t0);
    }
    long attempts = 0;
    while (!std::all_of(done.begin(), done.end(), [](bool d) { return d; })) {
      if (++attempts > opt.max_steps)
        throw SolverError("integrate_taylor_ensemble", "too many steps (max_steps = " + std::to_string(opt.max_steps) + ")",
                          *std::min_element(t.begin(), t.end()));
      std::array<int, L> p;
      int p_max = 2;
      for (int l = 0; l < L; ++l) {
        const double xnorm = x[l].cwiseAbs().maxCoeff();
        p[l] = rtol * xnorm > atol ? p_rel : p_abs;
        p_max = std::max(p_max, p[l]);
        for (int i = 0; i < N; ++i) w[i][0][l] = x[l][i];
        w[N][0][l] = t[l];
        w[N][1][l] = 1;
      }
      Kernel::series(c.data(), w, inv.data(), p_max);
      for (int l = 0; l < L; ++l) {
        if (done[l]) continue;
        const int pl = p[l];
        const double xnorm = x[l].cwiseAbs().maxCoeff();
        const double m = rtol * xnorm > atol ? xnorm : 1.0;
        double n1 = 0, n2 = 0;
        for (int i = 0; i < N; ++i) {
          n1 = std::max(n1, std::abs(w[i][pl - 1][l]));
          n2 = std::max(n2, std::abs(w[i][pl][l]));
        }
        const double inf = std::numeric_limits<double>::infinity();
        const double l1 = n1 > 0 ? std::log(m / n1) * inv_d[static_cast<std::size_t>(pl - 1)] : inf;
        const double l2 = n2 > 0 ? std::log(m / n2) * inv_d[static_cast<std::size_t>(pl)] : inf;
        double h = std::exp(std::min(l1, l2) - 2 - 0.7 * inv_d[static_cast<std::size_t>(pl - 1)]);
        if (opt.max_step > 0) h = std::min(h, opt.max_step);
        bool last = false;
        if (!(t[l] + 1.01 * h < t_end)) h = t_end - t[l], last = true;
        if (!(0.1 * h > std::abs(t[l]) * std::numeric_limits<double>::epsilon()))
          throw SolverError("integrate_taylor_ensemble", "step size too small", t[l],
                            "h = " + detail::format_value(h) + " (trajectory " + std::to_string(traj[l]) + ")");
        Eigen::Matrix<double, N, 1> dx;
        for (int i = 0; i < N; ++i) {
          double v = w[i][pl][l];
          for (int k = pl - 1; k >= 1; --k) v = v * h + w[i][k][l];
          dx[i] = v * h;
        }
        if (!dx.allFinite())
          throw SolverError("integrate_taylor_ensemble", "non-finite state", t[l],
                            "trajectory " + std::to_string(traj[l]));
        const Eigen::Matrix<double, N, 1> y = dx - xc[l];
        const Eigen::Matrix<double, N, 1> xnew = x[l] + y;
        xc[l] = (xnew - x[l]) - y;
        x[l] = xnew;
        const double ty = h - tc[l];
        const double tnew = t[l] + ty;
        tc[l] = (tnew - t[l]) - ty;
        t[l] = last ? t_end : tnew;
        ++steps[l];
        if (last) done[l] = true, done_at[l] = clock.seconds();
      }
    }
    for (int l = 0; l < L && first + static_cast<std::size_t>(l) < models.size(); ++l) {
      auto& r = out[first + static_cast<std::size_t>(l)];
      r.t = t[l];
      r.x = x[l];
      r.stats.steps = r.stats.rhs_evals = steps[l];
      r.stats.wall_seconds = done_at[l];
    }
  }
  return out;
}

}  // namespace gyro
