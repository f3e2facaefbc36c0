#pragma once
/// @file
/// Resonances of the gyrocompass in a circulation (seed 001, section 4): instability tongues located by bisection
/// on the (correct) stability verdict, the candidate resonances and which of them really destabilise, and a
/// stability chart over an (ω, μ) grid computed on all cores.
///
/// Which resonances destabilise (shown by tests/analysis/resonance_test.cpp): W = M², M = S X(T/2), and M0 has
/// the eigenvalues e^{±iπν/ω}, −e^{±iπp/ω}. Instability needs a collision of eigenvalues of M, not of W:
///  - (4.4) p/ω = k/2 and (4.5) ν/ω = k/2: only even k (p/ω or ν/ω an integer); odd k are not resonant.
///    The tongue of k = 2 has width O(μ²) (the coupling K acts only between the two blocks).
///  - combination (ν + p)/ω = k, not listed by the paper: odd k only, a complex quadruplet (Krein collision,
///    missed by (4.1)); k = 1 has width O(μ). The difference resonances |ν − p|/ω = k do not destabilise: both
///    modes have the same Krein signature (the Hamiltonian of A0 is positive definite for J).

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <complex>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "gyro/analysis/floquet.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/errors.hpp"
#include "gyro/models/gyrocompass.hpp"

namespace gyro {

/// The gyrocompass's fundamental-matrix ODE X′ = A(t) X (2.1), what its Floquet analysis integrates: named so that
/// its Taylor kernel is generated (tools/taylor_generate.cpp) and `BasicFloquetOptions<TaylorOptions>` runs on it.
template <class S>
using GyrocompassFundamentalOde = detail::MatrixOdeModel<Gyrocompass<S>>;

/// The Floquet verdict of one parameter point.
struct StabilityPoint {
  GyrocompassParams<double> params;
  PalindromicInvariants<double> invariants;
  double max_abs_multiplier = 0;
  Stability stability = Stability::stable;
  bool criterion_41 = true;  ///< the paper's (4.1) (insufficient)
  Eigen::Vector4cd multipliers = Eigen::Vector4cd::Zero();
};

/// Floquet analysis of the gyrocompass at `q`. @throws InvalidParameter for bad parameters.
template <class Driver = Dop853Options>
StabilityPoint gyrocompass_stability(const GyrocompassParams<double>& q, const BasicFloquetOptions<Driver>& opt = {}) {
  const auto r = floquet(Gyrocompass<double>(q), opt);
  return {q, r.invariants, r.max_abs_multiplier, r.stability, r.criterion_41, r.multipliers};
}

/// An interval of a scanned parameter where the zero solution is unstable.
struct UnstableInterval {
  double lo = 0, hi = 0;                  ///< edges, located by bisection
  Stability kind = Stability::real_pair;  ///< the kind at the most unstable scanned point
  double max_abs_multiplier = 1;          ///< the largest max |λ| among the scanned points inside
  double at = 0;                          ///< where that was
  double width() const { return hi - lo; }
  double center() const { return (lo + hi) / 2; }
};

/// Scans x over `axis`, evaluating `at(x) -> StabilityPoint`, and bisects each stable/unstable edge to `xtol`.
/// Tongues narrower than the grid spacing can be missed: refine the scan around a candidate.
template <class At>
std::vector<UnstableInterval> unstable_intervals(At&& at, const GridAxis& axis, double xtol) {
  axis.validate("scan");
  detail::require_positive("xtol", xtol);
  const auto unstable = [&](double x) { return at(x).stability != Stability::stable; };
  const auto edge = [&](double a, double b) {  // a, b of different verdicts; returns the edge
    const bool ua = unstable(a);
    while (std::abs(b - a) > xtol) {
      const double m = (a + b) / 2;
      (unstable(m) == ua ? a : b) = m;
    }
    return (a + b) / 2;
  };
  std::vector<UnstableInterval> out;
  bool in = false;
  UnstableInterval cur;
  double prev_x = axis[0];
  for (int i = 0; i < axis.n; ++i) {
    const double x = axis[i];
    const StabilityPoint pt = at(x);
    const bool u = pt.stability != Stability::stable;
    if (u && !in) {
      cur = {};
      cur.lo = i == 0 ? x : edge(prev_x, x);
      cur.max_abs_multiplier = 0;
      in = true;
    }
    if (u && pt.max_abs_multiplier > cur.max_abs_multiplier) {
      cur.max_abs_multiplier = pt.max_abs_multiplier;
      cur.kind = pt.stability;
      cur.at = x;
    }
    if (!u && in) {
      cur.hi = edge(prev_x, x);
      out.push_back(cur);
      in = false;
    }
    prev_x = x;
  }
  if (in) {
    cur.hi = axis[axis.n - 1];
    out.push_back(cur);
  }
  return out;
}

/// The instability tongues crossed when ω runs over `omega` at fixed g, ν, p, μ (bisection to xtol).
template <class Driver = Dop853Options>
std::vector<UnstableInterval> tongues_in_omega(const GyrocompassParams<double>& q, const GridAxis& omega,
                                                      double xtol, const BasicFloquetOptions<Driver>& opt = {}) {
  return unstable_intervals(
      [&](double w) {
        auto qq = q;
        qq.omega = w;
        return gyrocompass_stability(qq, opt);
      },
      omega, xtol);
}

/// The same over the compass frequency p at fixed g, ν, μ, ω.
template <class Driver = Dop853Options>
std::vector<UnstableInterval> tongues_in_p(const GyrocompassParams<double>& q, const GridAxis& p, double xtol,
                                                  const BasicFloquetOptions<Driver>& opt = {}) {
  return unstable_intervals(
      [&](double pp) {
        auto qq = q;
        qq.p = pp;
        return gyrocompass_stability(qq, opt);
      },
      p, xtol);
}

/// A resonance ω = (frequency)/k of the unperturbed system, and whether theory says it destabilises.
struct ResonanceCandidate {
  std::string family;  ///< "(4.4) p/w=k/2", "(4.5) nu/w=k/2", "(nu+p)/w=k", "|nu-p|/w=k"
  int k = 0;
  double omega = 0;
  bool destabilises = false;  ///< even k for (4.4)/(4.5), odd k for the sum, never for the difference
  std::string order;          ///< the width's order in μ at its lowest order ("mu", "mu^2", …)
};

/// All candidates with ω in [lo, hi] and k ≤ k_max.
inline std::vector<ResonanceCandidate> resonance_candidates(double nu, double p, double lo, double hi, int k_max) {
  detail::require_positive("nu", nu);
  detail::require_positive("p", p);
  std::vector<ResonanceCandidate> out;
  const auto add = [&](std::string fam, int k, double w, bool d, int order) {
    if (w >= lo && w <= hi) out.push_back({std::move(fam), k, w, d, order == 1 ? "mu" : "mu^" + std::to_string(order)});
  };
  for (int k = 1; k <= k_max; ++k) {
    add("(4.4) p/w=k/2", k, 2 * p / k, k % 2 == 0, k);
    add("(4.5) nu/w=k/2", k, 2 * nu / k, k % 2 == 0, k);
    add("(nu+p)/w=k", k, (nu + p) / k, k % 2 == 1, k);
    if (nu != p) add("|nu-p|/w=k", k, std::abs(nu - p) / k, false, k);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.omega > b.omega; });
  return out;
}

/// A point's verdict, or the exception its analysis threw (then `point` holds only its parameters).
struct StabilityOutcome {
  StabilityPoint point;
  std::exception_ptr error;
};

namespace detail {
/// The outcome of each of `points` on `threads` threads (0: all cores), in order; with `stop_at_error`, the first
/// failure leaves the points not yet started without an outcome (neither verdict nor error).
template <class Driver>
std::vector<StabilityOutcome> stability_work(const std::vector<GyrocompassParams<double>>& points, unsigned threads,
                                             const BasicFloquetOptions<Driver>& opt, bool stop_at_error) {
  const std::size_t n = points.size();
  std::vector<StabilityOutcome> out(n);
  if (n == 0) return out;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<std::size_t>(threads, n));
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      try {
        out[k].point = gyrocompass_stability(points[k], opt);
      } catch (...) {
        out[k].point.params = points[k];
        out[k].error = std::current_exception();
        if (stop_at_error) next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  return out;
}
}  // namespace detail

/// The verdict at each of `points`, or the exception its analysis threw, computed on `threads` threads (0: all
/// cores), in order: a failing point does not stop the others (a grid's row per point says which failed).
template <class Driver = Dop853Options>
std::vector<StabilityOutcome> stability_outcomes(const std::vector<GyrocompassParams<double>>& points,
                                                 unsigned threads = 0, const BasicFloquetOptions<Driver>& opt = {}) {
  return detail::stability_work(points, threads, opt, false);
}

/// The verdict at each of `points`, computed on `threads` threads (0: all cores), in order. The first failure
/// stops the points not yet started, and the failure of the lowest index is rethrown.
template <class Driver = Dop853Options>
std::vector<StabilityPoint> stability_points(const std::vector<GyrocompassParams<double>>& points,
                                                    unsigned threads = 0, const BasicFloquetOptions<Driver>& opt = {}) {
  std::vector<StabilityOutcome> all = detail::stability_work(points, threads, opt, true);
  for (const auto& r : all)
    if (r.error) std::rethrow_exception(r.error);
  std::vector<StabilityPoint> out;
  out.reserve(all.size());
  for (auto& r : all) out.push_back(std::move(r.point));
  return out;
}

/// The stability chart over an (ω, μ) grid, row-major in μ (index = i_mu · n_omega + i_omega), on `threads`
/// threads (0: all cores). @throws InvalidParameter for a bad grid or base parameters.
template <class Driver = Dop853Options>
std::vector<StabilityPoint> stability_chart(const GyrocompassParams<double>& base, const GridAxis& omega,
                                                   const GridAxis& mu, unsigned threads = 0,
                                                   const BasicFloquetOptions<Driver>& opt = {}) {
  omega.validate("omega");
  mu.validate("mu");
  if (!(omega[0] > 0)) throw InvalidParameter("omega lo", "a finite value > 0", detail::format_value(omega.lo));
  (void)Gyrocompass<double>(base);  // validates g, ν, p before any thread starts
  std::vector<GyrocompassParams<double>> pts;
  pts.reserve(std::size_t(omega.n) * std::size_t(mu.n));
  for (int j = 0; j < mu.n; ++j)
    for (int i = 0; i < omega.n; ++i) {
      auto q = base;
      q.omega = omega[i];
      q.mu = mu[j];
      pts.push_back(q);
    }
  return stability_points(pts, threads, opt);
}

}  // namespace gyro
