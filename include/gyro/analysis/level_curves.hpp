#pragma once
/// @file
/// Tracing a level curve h(α, β) = 0 of a smooth function by predictor–corrector continuation, and the
/// two traced curves of seed 000: the potential trajectory F = F0 (section 1) and the energy trajectory
/// K = 0 (section 4).

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <vector>

#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/errors.hpp"

namespace gyro {

using Point2 = Eigen::Vector2d;

/// Options of trace_level_curve.
struct LevelCurveOptions {
  double step = 1e-2;        ///< arc length between points [rad]
  int max_points = 2000;     ///< points before stopping
  double tolerance = 1e-12;  ///< |h| after the Newton correction, relative to |∇h| [rad]
  double fd_step = 1e-7;     ///< central-difference step for ∇h [rad]
};

/// Points of the level curve h = 0 through (near) `start`, followed in the direction `orientation`
/// (+1: ∇h rotated by +90°). Stops when the curve closes (returns within a step of the first point
/// after leaving it), leaves |β| < π/2, or after max_points.
/// @throws InvalidParameter when `start` cannot be corrected onto the curve (∇h vanishes or h has no
///         zero nearby).
inline std::vector<Point2> trace_level_curve(const std::function<double(double, double)>& h, Point2 start,
                                             const LevelCurveOptions& opt = {}, int orientation = +1) {
  const auto grad = [&](const Point2& p) {
    const double d = opt.fd_step;
    return Point2((h(p[0] + d, p[1]) - h(p[0] - d, p[1])) / (2 * d), (h(p[0], p[1] + d) - h(p[0], p[1] - d)) / (2 * d));
  };
  const auto correct = [&](Point2 p) {  // Newton along ∇h
    for (int it = 0; it < 50; ++it) {
      const Point2 gr = grad(p);
      const double g2 = gr.squaredNorm(), v = h(p[0], p[1]);
      if (!(g2 > 0) || !std::isfinite(v)) return Point2(NAN, NAN);
      p -= v / g2 * gr;
      if (std::abs(v) <= opt.tolerance * std::sqrt(g2)) return p;
    }
    return Point2(NAN, NAN);
  };
  std::vector<Point2> pts;
  Point2 p = correct(start);
  if (!p.allFinite())
    throw InvalidParameter("start", "a point near the level curve with a non-zero gradient",
                           "(" + detail::format_value(start[0]) + ", " + detail::format_value(start[1]) + ")");
  pts.push_back(p);
  bool left = false;
  for (int i = 1; i < opt.max_points; ++i) {
    const Point2 gr = grad(p);
    const Point2 tangent = orientation * Point2(-gr[1], gr[0]).normalized();
    const Point2 q = correct(p + opt.step * tangent);
    if (!q.allFinite() || !(std::abs(q[1]) < M_PI / 2)) break;
    p = q;
    pts.push_back(p);
    const double d0 = (p - pts.front()).norm();
    if (d0 > 2 * opt.step) left = true;
    if (left && d0 < 0.75 * opt.step) break;  // closed
  }
  return pts;
}

/// The potential trajectory (section 1): the level line F = F0 through (α0, β0), inside the well.
inline std::vector<Point2> potential_trajectory(const CardanGyro<double>& g, const CardanInitial& ic,
                                                const LevelCurveOptions& opt = {}) {
  const double F0 = g.F(ic.alpha0, ic.beta0);
  // F is of order Ω: scale it so the tolerance is in radians
  return trace_level_curve([&](double a, double b) { return (g.F(a, b) - F0) / g.Omega(); },
                           Point2(ic.alpha0, ic.beta0), opt);
}

/// The energy trajectory K = 0 (section 4), started from the zero of K nearest to `near` along ∇F
/// (e.g. a first-kind marked point, where K > 0).
/// @throws InvalidParameter when K has no zero within `search` radians of `near` along ∇F.
inline std::vector<Point2> energy_trajectory(const CardanGyro<double>& g, const CardanInitial& ic, Point2 near,
                                             double search = 1e-2, const LevelCurveOptions& opt = {}) {
  const auto K = [&](double a, double b) { return energy_function_K(g, ic, a, b); };
  const Point2 n = Point2(g.F_alpha(near[0], near[1]), g.F_beta(near[0], near[1])).normalized();
  const double k0 = K(near[0], near[1]);
  // march outwards both ways until K changes sign, then bisect
  for (double s = search / 1024; s <= search; s *= 2) {
    for (int sign : {+1, -1}) {
      const Point2 q = near + sign * s * n;
      if (K(q[0], q[1]) * k0 < 0) {
        double lo = 0, hi = s;
        for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
          const double mid = 0.5 * (lo + hi);
          const Point2 m = near + sign * mid * n;
          (K(m[0], m[1]) * k0 > 0 ? lo : hi) = mid;
        }
        const Point2 z = near + sign * hi * n;
        // K scales like Ω³: normalise by its gradient inside trace_level_curve's tolerance
        return trace_level_curve(K, z, opt);
      }
    }
  }
  throw InvalidParameter("near",
                         "a point with a zero of K within " + detail::format_value(search) + " rad along grad F",
                         "(" + detail::format_value(near[0]) + ", " + detail::format_value(near[1]) + ")");
}

}  // namespace gyro
