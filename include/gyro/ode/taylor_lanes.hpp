#pragma once
/// @file
/// SIMD lanes for the ensemble drivers (taylor_ensemble.hpp, dop853_ensemble.hpp): `Lanes<L>`, L doubles of L
/// independent trajectories in one GCC vector; the Taylor recurrences at a compile-time order with the sums over
/// the orders spelled out (the generated `lanes_k<K>` calls them: every operation is one vector operation across
/// the lanes, no horizontal sum); and the run-time choice of the widest lanes the processor runs.
///
/// The default build is x86-64 baseline, where a 4-double vector is two SSE2 halves. A model's lane kernels are
/// therefore compiled apart (a TU per model, e.g. src/taylor_lanes_cardan.cpp) twice, for AVX2 + FMA on 4 lanes
/// and for AVX-512 on 8, each order a function with the target attribute into which everything is flattened;
/// `TaylorLaneKernel<M>::width()` says which of them this processor runs (0: none, use the header's loop kernel).

// GCC notes that a 32- or 64-byte vector passed by value would use another ABI with AVX: every use is inline
#pragma GCC diagnostic ignored "-Wpsabi"

#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "gyro/ode/detail/taylor_series.hpp"

// The sanitizer build compiles no lane kernels (GYRO_LANES_SANITIZED: the ensembles run the loop kernel, whose
// rows the sanitizers check): GCC says so by __SANITIZE_ADDRESS__, clang 14 only by __has_feature (compiling the
// flattened kernels under clang's ASan took 4 min of CPU time).
#if defined(__SANITIZE_ADDRESS__)
#define GYRO_LANES_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GYRO_LANES_SANITIZED 1
#endif
#endif

namespace gyro {

namespace detail {
// GCC drops a vector_size that depends on a template parameter: one type per width
using DoubleVector4 = double __attribute__((vector_size(32)));
using DoubleVector8 = double __attribute__((vector_size(64)));
}  // namespace detail

/// L doubles, one per trajectory, in one GCC vector: the arithmetic the kernels need, with sin, cos and exp lane
/// by lane for argument-dependent lookup.
template <int L>
  requires(L == 4 || L == 8)
struct Lanes {
  using V = std::conditional_t<L == 4, detail::DoubleVector4, detail::DoubleVector8>;
  static constexpr int kWidth = L;
  V v;
  Lanes() = default;
  [[gnu::always_inline]] Lanes(double s) : v(V{} + s) {}  // NOLINT: a kernel constant, the same in every lane
  [[gnu::always_inline]] explicit Lanes(const V& x) : v(x) {}
  double& operator[](int i) { return reinterpret_cast<double*>(&v)[i]; }
  double operator[](int i) const { return v[i]; }
  [[gnu::always_inline]] friend Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
  [[gnu::always_inline]] friend Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
  [[gnu::always_inline]] friend Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }
  [[gnu::always_inline]] friend Lanes operator-(const Lanes& a) { return Lanes(-a.v); }
  [[gnu::always_inline]] Lanes& operator+=(const Lanes& b) { return v += b.v, *this; }
  [[gnu::always_inline]] Lanes& operator-=(const Lanes& b) { return v -= b.v, *this; }
  [[gnu::always_inline]] Lanes& operator*=(const Lanes& b) { return v *= b.v, *this; }
  [[gnu::always_inline]] Lanes& operator/=(const Lanes& b) { return v /= b.v, *this; }
  friend Lanes sin(const Lanes& a) { return map(a, [](double x) { return std::sin(x); }); }
  friend Lanes cos(const Lanes& a) { return map(a, [](double x) { return std::cos(x); }); }
  friend Lanes exp(const Lanes& a) { return map(a, [](double x) { return std::exp(x); }); }
  friend Lanes log(const Lanes& a) { return map(a, [](double x) { return std::log(x); }); }

 private:
  template <class F>
  static Lanes map(const Lanes& a, F f) {
    Lanes r;
    for (int i = 0; i < L; ++i) r.v[i] = f(a.v[i]);
    return r;
  }
};

/// A model's Taylor kernel compiled for vector units, specialised (declared) by the generated header for the
/// models whose lane kernels a TU compiles (CMake target gyro::taylor_lanes):
///   static int width();   8 (AVX-512), 4 (AVX2 + FMA) or 0: the widest lanes this processor runs
///   static void series(const Lanes<L>* c, Lanes<L> (*w)[kLaneStride], int p);   orders 0..p−1, p <= 22 (L = 4, 8)
///   static void step(LaneStep<L, N>& s, const Lanes<L> (*w)[kLaneStride]);      detail::taylor::lane_step
template <class M>
struct TaylorLaneKernel;

/// The lanes of a Taylor ensemble around one step (detail::taylor::lane_step): their states and compensations,
/// what the step needs of each lane, and what it gives back.
template <int L, int N>
struct LaneStep {
  std::array<Lanes<L>, N> x, xc;  ///< the state, its Kahan compensation (updated where active)
  Lanes<L> t, tc;                 ///< the time, its compensation (updated where active)
  Lanes<L> order;                 ///< each lane's order p (<= p_max)
  Lanes<L> m;                     ///< ‖x‖∞ (relative regime) or 1 (absolute)
  Lanes<L> active;                ///< 1: the lane integrates, 0: it idles (nothing of it is updated)
  int p_max = 2;                  ///< the order the series was computed to
  bool uniform = true;            ///< every lane at order p_max (the masks left out: the same sums)
  double t_end = 0, max_step = 0; ///< the stop time; max_step > 0 caps h
  Lanes<L> h, last;               ///< out: the step size taken; 1 where it ended at t_end
  std::array<Lanes<L>, N> dx;     ///< out: the increment (the caller checks it is finite)
};

/// A model with compiled lane kernels.
template <class M>
concept HasTaylorLaneKernel = requires { TaylorLaneKernel<M>::width(); };

}  // namespace gyro

namespace gyro::detail::taylor {

/// The highest order p whose lane kernels are compiled (orders 0..p−1 give the coefficients up to p), as the
/// scalar driver's unrolled kernels (taylor_codegen.hpp); beyond it the ensemble uses the header's loop kernel.
inline constexpr int kMaxLaneOrder = 22;
/// The lane kernels' rows hold coefficients 0..kMaxLaneOrder, packed: 23 vectors, so that rows are not a power of
/// two apart (with 32 coefficients of 32 or 64 bytes, every 4th or 2nd row lies 4 KiB apart, and a load from one
/// row waited on the store to another just before it: 4K aliasing, which made an order cost 3× its arithmetic).
inline constexpr int kLaneStride = kMaxLaneOrder + 1;

/// The recurrences of taylor_series.hpp at a compile-time order K, every sum spelled out for the lane kernels:
/// each term is one vector multiply-add across the lanes. The terms that read a coefficient of order K, written
/// just before in the same order, come last: the sums over the older coefficients do not wait for them, so the
/// chain of an order through the DAG is a few operations per node, not a whole sum (this reorders the sums of
/// `cauchy` & co., a difference within rounding).
template <class F, int... J>
[[gnu::always_inline]] inline void each(F&& f, std::integer_sequence<int, J...>) {
  (f(std::integral_constant<int, J>{}), ...);
}
/// Σ_{i=lo}^{lo+n−1} (i) a_i b_{m−i} for n >= 1 terms (the factor i when `weighted`), two accumulators.
template <int lo, int n, int m, bool weighted, class T>
[[gnu::always_inline]] inline T dot_range(const T* a, const T* b) {
  const auto term = [&](auto i) __attribute__((always_inline)) {
    if constexpr (weighted)
      return T(double(i.value)) * a[i.value] * b[m - i.value];
    else
      return a[i.value] * b[m - i.value];
  };
  if constexpr (n == 1) {
    return term(std::integral_constant<int, lo>{});
  } else {
    T s0 = term(std::integral_constant<int, lo>{}), s1 = term(std::integral_constant<int, lo + 1>{});
    each([&](auto j) __attribute__((always_inline)) {
      constexpr int i = lo + 2 + j;
      if constexpr (j % 2 == 0)
        s0 += term(std::integral_constant<int, i>{});
      else
        s1 += term(std::integral_constant<int, i>{});
    }, std::make_integer_sequence<int, n - 2>{});
    return s0 + s1;
  }
}
/// (u v)_K: the old terms j = 1..K−1, then u_0 v_K + u_K v_0.
template <int K, class T>
[[gnu::always_inline]] inline T cauchy_k(const T* u, const T* v) {
  if constexpr (K == 0)
    return u[0] * v[0];
  else if constexpr (K == 1)
    return u[0] * v[1] + u[1] * v[0];
  else
    return dot_range<1, K - 1, K, false>(u, v) + (u[0] * v[K] + u[K] * v[0]);
}
/// (u²)_K = 2 Σ_{2j<K} u_j u_{K−j} (+ u_{K/2}²), the new term u_0 u_K last.
template <int K, class T>
[[gnu::always_inline]] inline T square_k(const T* u) {
  constexpr int half = (K + 1) / 2;  // terms j < half
  if constexpr (K == 0) {
    return u[0] * u[0];
  } else {
    T s = u[0] * u[K];
    if constexpr (half >= 2) s = dot_range<1, half - 1, K, false>(u, u) + s;
    s += s;
    if constexpr (K % 2 == 0) s += u[K / 2] * u[K / 2];
    return s;
  }
}
/// w = u / v: w_K = (u_K − Σ_{j=1}^{K} v_j w_{K−j}) / v_0, the new term v_K w_0 last.
template <int K, class T>
[[gnu::always_inline]] inline T quotient_k(const T& uk, const T* v, const T* w) {
  if constexpr (K == 0)
    return uk / v[0];
  else if constexpr (K == 1)
    return (uk - v[1] * w[0]) / v[0];
  else
    return (uk - (dot_range<1, K - 1, K, false>(v, w) + v[K] * w[0])) / v[0];
}
/// Σ_{j=1}^{K} j u_j a_{K−j} (K >= 1), the new term K u_K a_0 last: the sums of sin, cos and exp.
template <int K, class T>
[[gnu::always_inline]] inline T weighted_k(const T* u, const T* a) {
  if constexpr (K == 1)
    return u[1] * a[0];
  else
    return dot_range<1, K - 1, K, true>(u, a) + T(double(K)) * u[K] * a[0];
}
/// s = sin u, c = cos u at order K.
template <int K, class T>
[[gnu::always_inline]] inline void sin_cos_k(const T* u, T* s, T* c) {
  using std::cos;
  using std::sin;
  if constexpr (K == 0) {
    s[0] = sin(u[0]);
    c[0] = cos(u[0]);
  } else {
    s[K] = weighted_k<K>(u, c) * T(1.0 / K);
    c[K] = -(weighted_k<K>(u, s) * T(1.0 / K));
  }
}
/// w = exp u at order K.
template <int K, class T>
[[gnu::always_inline]] inline T exp_k(const T* u, const T* w) {
  using std::exp;
  if constexpr (K == 0)
    return exp(u[0]);
  else
    return weighted_k<K>(u, w) * T(1.0 / K);
}

/// One Taylor step of every lane after the series to order s.p_max (rows w, lane type T: Lanes<L> or a TU's
/// own of its layout): each lane's step size as TaylorIntegrator::step_size, h = exp(min(ln(m/n_{p−1})/(p−1),
/// ln(m/n_p)/p) − 2 − 0.7/(p−1)) with n_k = max_i |x_{i,k}|, capped at max_step and cut at t_end (last = 1);
/// x(t + h) by Horner from each lane's own order (above it the mask feeds zeros: 0·h + x_p = x_p exactly, so
/// a lane's sum is the one it would have alone); the compensated updates of x and t where active. Every
/// operation is the scalar driver's, lane by lane.
template <class T, int N, int S>
[[gnu::always_inline]] inline void lane_step(LaneStep<T::kWidth, N>& s, const T (*w)[S]) {
  using V = typename T::V;
  const auto abs = [](V v) { return v < 0 ? -v : v; };
  const V order = s.order.v, m = s.m.v;
  V n1 = V{} + 0.0, n2 = V{} + 0.0;
  for (int i = 0; i < N; ++i) {
    V a1 = w[i][s.p_max - 1].v, a2 = w[i][s.p_max].v;  // x_{i,p−1} and x_{i,p} of each lane's own p
    if (!s.uniform)
      for (int k = 2; k < s.p_max; ++k) {
        a1 = order == double(k) ? w[i][k - 1].v : a1;
        a2 = order == double(k) ? w[i][k].v : a2;
      }
    n1 = n1 < abs(a1) ? abs(a1) : n1;  // std::max(n1, |a1|)
    n2 = n2 < abs(a2) ? abs(a2) : n2;
  }
  const V inf = V{} + std::numeric_limits<double>::infinity();
  const V inv1 = 1.0 / (order - 1.0), inv2 = 1.0 / order;
  using std::exp;
  using std::log;
  const V l1 = n1 > 0 ? (log(T(m / n1)).v * inv1) : inf;
  const V l2 = n2 > 0 ? (log(T(m / n2)).v * inv2) : inf;
  V h = exp(T((l2 < l1 ? l2 : l1) - 2.0 - 0.7 * inv1)).v;
  if (s.max_step > 0) h = s.max_step < h ? V{} + s.max_step : h;
  const V t = s.t.v;
  const auto last = !(t + 1.01 * h < s.t_end);
  h = last ? s.t_end - t : h;
  s.h = Lanes<T::kWidth>(h);
  s.last = Lanes<T::kWidth>(last ? V{} + 1.0 : V{} + 0.0);
  const auto keep = s.active.v == 0;
  for (int i = 0; i < N; ++i) {
    V v = w[i][s.p_max].v;
    if (s.uniform) {
      for (int k = s.p_max - 1; k >= 1; --k) v = v * h + w[i][k].v;
    } else {
      v = order == double(s.p_max) ? v : V{} + 0.0;
      for (int k = s.p_max - 1; k >= 1; --k) v = v * h + (order >= double(k) ? w[i][k].v : V{} + 0.0);
    }
    const V dx = v * h;
    s.dx[static_cast<std::size_t>(i)] = Lanes<T::kWidth>(dx);
    const V x = s.x[static_cast<std::size_t>(i)].v, xc = s.xc[static_cast<std::size_t>(i)].v;
    const V y = dx - xc;
    const V xnew = x + y;
    s.xc[static_cast<std::size_t>(i)] = Lanes<T::kWidth>(keep ? xc : (xnew - x) - y);
    s.x[static_cast<std::size_t>(i)] = Lanes<T::kWidth>(keep ? x : xnew);
  }
  const V tc = s.tc.v;
  const V ty = h - tc;
  const V tnew = t + ty;
  s.tc = Lanes<T::kWidth>(keep ? tc : (tnew - t) - ty);
  s.t = Lanes<T::kWidth>(keep ? t : tnew);
}

/// The lane kernel's orders compiled for one instruction set: `lane_series` calls order<0> .. order<p−1>
/// through a table. Used by the TUs that compile a model's lane kernels (Kernel = TaylorKernel<M>); `T` may be a
/// TU's own type of the same layout as Lanes<L> (its own sin and cos: src/taylor_lanes_cardan.cpp).
#if defined(__x86_64__)
template <class Kernel, int K, class T>
[[gnu::noinline, gnu::flatten, gnu::target("avx2,fma")]] void lane_order_avx2(const Lanes<4>* c,
                                                                              Lanes<4> (*w)[kLaneStride]) {
  Kernel::template lanes_k<K, kLaneStride>(reinterpret_cast<const T*>(c), reinterpret_cast<T(*)[kLaneStride]>(w));
}
template <class Kernel, int K, class T>
[[gnu::noinline, gnu::flatten, gnu::target("avx512f,avx512dq,avx2,fma")]] void lane_order_avx512(
    const Lanes<8>* c, Lanes<8> (*w)[kLaneStride]) {
  Kernel::template lanes_k<K, kLaneStride>(reinterpret_cast<const T*>(c), reinterpret_cast<T(*)[kLaneStride]>(w));
}
template <int N, class T>
[[gnu::noinline, gnu::flatten, gnu::target("avx2,fma")]] void lane_step_avx2(LaneStep<4, N>& s,
                                                                             const Lanes<4> (*w)[kLaneStride]) {
  lane_step<T>(s, reinterpret_cast<const T(*)[kLaneStride]>(w));
}
template <int N, class T>
[[gnu::noinline, gnu::flatten, gnu::target("avx512f,avx512dq,avx2,fma")]] void lane_step_avx512(
    LaneStep<8, N>& s, const Lanes<8> (*w)[kLaneStride]) {
  lane_step<T>(s, reinterpret_cast<const T(*)[kLaneStride]>(w));
}
template <class Kernel, int L, class T = Lanes<L>>
void lane_series(const Lanes<L>* c, Lanes<L> (*w)[kLaneStride], int p) {
  static_assert(sizeof(T) == sizeof(Lanes<L>) && alignof(T) == alignof(Lanes<L>));
  using Fn = void (*)(const Lanes<L>*, Lanes<L> (*)[kLaneStride]);
  static constexpr auto table = []<int... K>(std::integer_sequence<int, K...>) {
    if constexpr (L == 4)
      return std::array<Fn, sizeof...(K)>{&lane_order_avx2<Kernel, K, T>...};
    else
      return std::array<Fn, sizeof...(K)>{&lane_order_avx512<Kernel, K, T>...};
  }(std::make_integer_sequence<int, kMaxLaneOrder>{});
  for (int k = 0; k < p; ++k) table[static_cast<std::size_t>(k)](c, w);
}
/// 8 with AVX-512 (F, DQ), 4 with AVX2 + FMA, else 0.
inline int processor_lanes() {
  static const int lanes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") ? 8
                           : __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")  ? 4
                                                                                              : 0;
  return lanes;
}
#else
inline int processor_lanes() { return 0; }
#endif

}  // namespace gyro::detail::taylor
