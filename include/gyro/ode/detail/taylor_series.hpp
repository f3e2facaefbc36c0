#pragma once
/// @file
/// The Taylor-coefficient recurrences of the elementary operations (normalised coefficients, u(t0 + s) =
/// Σ u_k s^k), called by the generated kernels order by order, and the root isolation of a polynomial on an
/// interval (Descartes' rule of signs with bisection) that the Taylor driver's events use.

#include <cstring>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace gyro::detail::taylor {

/// The largest order a kernel's rows hold (kStride = kMaxOrder + 1 coefficients): Jorba–Zou's order for a
/// tolerance of 1e-19 is 23.
inline constexpr int kMaxOrder = 31;
inline constexpr int kStride = kMaxOrder + 1;

/// (u v)_k = Σ_{j=0}^{k} u_j v_{k−j}; two accumulators, so the sum is not one chain of dependent adds.
template <class T>
inline T cauchy(const T* u, const T* v, int k) {
  T s0 = 0, s1 = 0;
  int j = 0;
  for (; j + 1 <= k; j += 2) {
    s0 += u[j] * v[k - j];
    s1 += u[j + 1] * v[k - j - 1];
  }
  if (j == k) s0 += u[k] * v[0];
  return s0 + s1;
}

/// (u²)_k = 2 Σ_{j<k/2} u_j u_{k−j} (+ u_{k/2}² for even k): half the products of cauchy.
template <class T>
inline T square(const T* u, int k) {
  T s = 0;
  for (int j = 0; 2 * j < k; ++j) s += u[j] * u[k - j];
  s += s;
  if (k % 2 == 0) s += u[k / 2] * u[k / 2];
  return s;
}

/// w = u / v: w_k = (u_k − Σ_{j=1}^{k} v_j w_{k−j}) / v_0.
template <class T>
inline T quotient(T uk, const T* v, const T* w, int k) {
  T s0 = 0, s1 = 0;
  int j = 1;
  for (; j + 1 <= k; j += 2) {
    s0 += v[j] * w[k - j];
    s1 += v[j + 1] * w[k - j - 1];
  }
  if (j == k) s0 += v[k] * w[0];
  return (uk - (s0 + s1)) / v[0];
}

/// s = sin u, c = cos u: s_k = (1/k) Σ_{j=1}^{k} j u_j c_{k−j}, c_k = −(1/k) Σ j u_j s_{k−j}.
template <class T>
inline void sin_cos(const T* u, T* s, T* c, int k, const T* inv) {
  using std::cos;
  using std::sin;
  if (k == 0) {
    s[0] = sin(u[0]);
    c[0] = cos(u[0]);
    return;
  }
  T ss = 0, cc = 0;
  for (int j = 1; j <= k; ++j) {
    const T ju = T(j) * u[j];
    ss += ju * c[k - j];
    cc += ju * s[k - j];
  }
  s[k] = ss * inv[k];
  c[k] = -cc * inv[k];
}

/// w = exp u: w_k = (1/k) Σ_{j=1}^{k} j u_j w_{k−j}.
template <class T>
inline T exp_series(const T* u, const T* w, int k, const T* inv) {
  using std::exp;
  if (k == 0) return exp(u[0]);
  T s = 0;
  for (int j = 1; j <= k; ++j) s += T(j) * u[j] * w[k - j];
  return s * inv[k];
}

/// Σ_{j<n} a_j b_j for a compile-time n: the unrolled kernels' convolutions, with b a row stored in reverse
/// (see taylor_codegen.hpp), so both operands are contiguous. For double, in 4-wide vectors (GCC's vector
/// extension: AVX2 in the kernels compiled for it, two SSE2 halves in the baseline build): the sum is
/// reassociated, which changes a coefficient within its rounding only.
template <int n, class T>
[[gnu::always_inline]] inline T dot_k(const T* a, const T* b) {
  if constexpr (n == 0) {
    return T(0);
  } else if constexpr (std::is_same_v<T, double> && n >= 4) {
    using V = double __attribute__((vector_size(32)));
    // unaligned loads (the rows are 8-byte aligned): memcpy, which both compilers turn into one vmovupd (an
    // under-aligned vector typedef is honoured by GCC only: clang's UBSan reports the 32-byte load misaligned);
    // into locals, not returned by a helper (a 32-byte vector return changes the ABI without AVX)
    V x, y;
    std::memcpy(&x, a, sizeof x);
    std::memcpy(&y, b, sizeof y);
    V acc = x * y;
    [&]<int... C>(std::integer_sequence<int, C...>) __attribute__((always_inline)) {
      ((std::memcpy(&x, a + 4 * (C + 1), sizeof x), std::memcpy(&y, b + 4 * (C + 1), sizeof y), acc += x * y), ...);
    }(std::make_integer_sequence<int, n / 4 - 1>{});
    T s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    [&]<int... J>(std::integer_sequence<int, J...>) __attribute__((always_inline)) {
      ((s += a[n / 4 * 4 + J] * b[n / 4 * 4 + J]), ...);
    }(std::make_integer_sequence<int, n % 4>{});
    return s;
  } else {
    return [&]<int... J>(std::integer_sequence<int, J...>) __attribute__((always_inline)) {
      T s0 = 0, s1 = 0;
      ((J % 2 == 0 ? s0 += a[J] * b[J] : s1 += a[J] * b[J]), ...);
      return s0 + s1;
    }(std::make_integer_sequence<int, n>{});
  }
}

/// The unrolled kernels' recurrences at order K over dot_k; `r…` point into rows stored in reverse, `du1` at
/// coefficient 1 of the row j·u_j. The coefficients written in this order (u_K, and the reversed copy's first
/// element) are multiplied apart: a vector load spanning a store just made would wait for it (no store
/// forwarding), so the vectors read only the older coefficients.
/// Σ_{j<n} a_j b_j with a_{n−1} just written.
template <int n, class T>
[[gnu::always_inline]] inline T dot_last(const T* a, const T* b) {
  if constexpr (n == 0)
    return T(0);
  else
    return dot_k<n - 1>(a, b) + a[n - 1] * b[n - 1];
}
/// (u v)_K = Σ_{j=0}^{K} u_j rv_j with rv pointing at v_K in v's reversed copy (u_K and v_K just written).
template <int K, class T>
[[gnu::always_inline]] inline T conv_dot(const T* u, const T* rv) {
  if constexpr (K == 0)
    return u[0] * rv[0];
  else
    return dot_k<K - 1>(u + 1, rv + 1) + (u[0] * rv[0] + u[K] * rv[K]);
}
/// (u²)_K = 2 Σ_{j<(K+1)/2} u_j u_{K−j} (+ u_{K/2}² for even K), ru pointing at u_K in u's reversed copy.
template <int K, class T>
[[gnu::always_inline]] inline T square_dot(const T* u, const T* ru) {
  T h = 0;
  if constexpr (K > 0) h = u[0] * ru[0] + dot_k<(K + 1) / 2 - 1>(u + 1, ru + 1);
  if constexpr (K % 2 == 0)
    return h + h + u[K / 2] * u[K / 2];
  else
    return h + h;
}
/// s_K = (1/K) Σ_{j=1}^{K} j u_j c_{K−j}, c_K = −(1/K) Σ j u_j s_{K−j}.
template <int K, class T>
[[gnu::always_inline]] inline void sin_cos_dot(const T* u, const T* du1, const T* rs, const T* rc, T* s, T* c) {
  using std::cos;
  using std::sin;
  if constexpr (K == 0) {
    s[0] = sin(u[0]);
    c[0] = cos(u[0]);
  } else {
    s[K] = dot_last<K>(du1, rc) * (T(1) / T(K));
    c[K] = -dot_last<K>(du1, rs) * (T(1) / T(K));
  }
}
/// w_K = (1/K) Σ_{j=1}^{K} j u_j w_{K−j}.
template <int K, class T>
[[gnu::always_inline]] inline T exp_dot(const T* u, const T* du1, const T* rw) {
  using std::exp;
  if constexpr (K == 0)
    return exp(u[0]);
  else
    return dot_last<K>(du1, rw) * (T(1) / T(K));
}

/// 1/k for k = 0..kStride (inv[0] unused).
template <class T>
std::array<T, kStride + 1> reciprocals() {
  std::array<T, kStride + 1> r{};
  for (int k = 1; k <= kStride; ++k) r[static_cast<std::size_t>(k)] = T(1) / T(k);
  return r;
}

/// Σ c_k s^k (Horner), n + 1 coefficients.
template <class T>
T horner(const T* c, int n, T s) {
  T v = c[n];
  for (int k = n - 1; k >= 0; --k) v = v * s + c[k];
  return v;
}

/// Sign changes of c_0..c_n, zeros skipped.
template <class T>
int sign_changes(const T* c, int n) {
  int changes = 0, last = 0;
  for (int k = 0; k <= n; ++k) {
    const int sg = c[k] > 0 ? 1 : (c[k] < 0 ? -1 : 0);
    if (sg != 0 && last != 0 && sg != last) ++changes;
    if (sg != 0) last = sg;
  }
  return changes;
}

/// Descartes' bound on the roots of p in (a, b): the sign changes of (1 + y)^n p((a + b y)/(1 + y)) (y in (0, ∞)).
/// Exact when it is 0 or 1. p has n + 1 coefficients (n <= kMaxOrder).
template <class T>
int descartes_bound(const T* p, int n, T a, T b) {
  std::array<T, kStride> q{};
  // q(x) = p(a + (b − a) x): Taylor shift by a, then scaling
  for (int k = 0; k <= n; ++k) q[static_cast<std::size_t>(k)] = p[k];
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k) q[static_cast<std::size_t>(k)] += a * q[static_cast<std::size_t>(k + 1)];
  T scale = 1;
  for (int k = 0; k <= n; ++k, scale *= (b - a)) q[static_cast<std::size_t>(k)] *= scale;
  // (1 + y)^n q(1/(1 + y)): reverse, then Taylor shift by 1
  for (int k = 0; 2 * k < n; ++k) std::swap(q[static_cast<std::size_t>(k)], q[static_cast<std::size_t>(n - k)]);
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k) q[static_cast<std::size_t>(k)] += q[static_cast<std::size_t>(k + 1)];
  return sign_changes(q.data(), n);
}

/// The simple roots of the polynomial p (n + 1 coefficients) in (lo, hi], each isolated by Descartes' rule and
/// bisection, then refined by the Illinois method to an interval of width <= tol; calls found(s, direction) in
/// ascending s with s the first point at or past the crossing and direction +1 (rising) or −1 (falling).
/// A root of even multiplicity is no crossing and is not reported.
template <class T, class Found>
void isolate_roots(const T* p, int n, T lo, T hi, T tol, Found&& found) {
  struct Interval {
    T a, b;
    int depth;
  };
  std::array<Interval, 2 * 64> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = {lo, hi, 0};
  // depth-first, right half pushed first, so the roots come out in ascending order
  while (top > 0) {
    const Interval iv = stack[static_cast<std::size_t>(--top)];
    const T ga = horner(p, n, iv.a), gb = horner(p, n, iv.b);
    const int bound = descartes_bound(p, n, iv.a, iv.b);
    if (bound == 0) continue;
    const bool crossing = (ga < 0 && gb >= 0) || (ga > 0 && gb <= 0);
    if (bound == 1 || iv.b - iv.a <= tol || iv.depth >= 60) {
      if (!crossing) continue;
      // Illinois (modified regula falsi) on [a, b]
      T a = iv.a, b = iv.b, fa = ga, fb = gb;
      int side = 0;
      for (int it = 0; it < 200 && b - a > tol && fb != 0; ++it) {
        T s = (a * fb - b * fa) / (fb - fa);
        if (!(s > a && s < b)) s = T(0.5) * (a + b);
        const T fs = horner(p, n, s);
        if (fs == 0) {
          b = s;
          fb = 0;
          break;
        }
        if ((fs < 0) == (fa < 0)) {
          a = s, fa = fs;
          if (side == -1) fb *= T(0.5);
          side = -1;
        } else {
          b = s, fb = fs;
          if (side == +1) fa *= T(0.5);
          side = +1;
        }
      }
      found(b, ga < 0 ? +1 : -1);
      continue;
    }
    const T mid = T(0.5) * (iv.a + iv.b);
    stack[static_cast<std::size_t>(top++)] = {mid, iv.b, iv.depth + 1};
    stack[static_cast<std::size_t>(top++)] = {iv.a, mid, iv.depth + 1};
  }
}

/// A crossing of an event function in a step: s since the step began, which function, which way.
template <class T>
struct Crossing {
  T s;
  int i, dir;
};

/// The Taylor drivers' event location (TaylorIntegrator, the ensemble's lanes): the crossings in (0, h] of event
/// functions 0..count−1, whose order-k coefficient in the step is coefficient(i, k) (k = 0..p), into `found` in
/// time order. Roots are isolated and refined to tol (isolate_roots); a root at s = 0 is divided out; only
/// direction(i) is kept (0: both); a root within tol of the start is the one reported at the previous step's end
/// when last_event[i] (the time of function i's last crossing) is there, and is dropped.
template <class T, class Coefficient, class Direction>
void event_crossings(int count, int p, T h, T tol, T t_prev, const T* last_event, Coefficient&& coefficient,
                     Direction&& direction, std::vector<Crossing<T>>& found) {
  found.clear();
  for (int i = 0; i < count; ++i) {
    std::array<T, kStride> g;
    for (int k = 0; k <= p; ++k) g[static_cast<std::size_t>(k)] = coefficient(i, k);
    int lead = 0;  // a root at s = 0 was the previous step's: divide it out
    while (lead < p && g[static_cast<std::size_t>(lead)] == 0) ++lead;
    const int want = direction(i);
    isolate_roots(g.data() + lead, p - lead, T(0), h, tol, [&](T s, int dir) {
      if (want != 0 && want != dir) return;
      // the previous step reported this crossing at its end (the rounded g there differs in sign)
      if (s <= tol && last_event[i] >= t_prev - tol) return;
      found.push_back({s, i, dir});
    });
  }
  std::sort(found.begin(), found.end(), [](const Crossing<T>& a, const Crossing<T>& b) { return a.s < b.s; });
}

}  // namespace gyro::detail::taylor
