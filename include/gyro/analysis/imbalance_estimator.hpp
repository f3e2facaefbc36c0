#pragma once
/// @file
/// The inverse problem of Zhbanov (1962): measure the generalized imbalance δ (6.3) from the azimuth
/// oscillation record of a compass on a fixed base with damping off.
///
/// Method. On a fixed base the azimuth error is the projection of the Schuler ellipse of w (3.8) on the
/// direction ⊥ v1, which turns against the ellipse at the pulsation rate Ω = U sin φ + δ g/(2uR) (6.6). In
/// the record this is two spectral lines, at ω̄ - Ω and ω̄ + Ω (ω̄ the Schuler frequency):
///   α(t) = c + a1 cos ω1 τ + b1 sin ω1 τ + a2 cos ω2 τ + b2 sin ω2 τ,   τ = t - t_mid.
/// fit_two_tone finds the seven parameters by a grid search of (ω̄, Ω) on the first three days (variable
/// projection: the five linear ones by least squares at each node) and a Levenberg–Marquardt refinement over
/// spans doubling up to the whole record (so the cost grows only linearly with the record); the standard errors come
/// from σ² (JᵀJ)⁻¹ with σ² the residual variance (white noise assumed). Then T = 2π/Ω, and δ by inverting (6.6)
/// (delta_from_pulsation_period), with σ_δ = σ_Ω 2uR/g.
/// Two lines a resolution 2π/duration apart can be told apart only if the record is longer than a node
/// spacing T/2 = π/Ω; shorter records are refused.
///
/// What the estimate refuses, and what its uncertainty holds (the estimator knows its limits):
/// - a moving base: a record that carries the base's position (latitude/longitude per sample) must keep it
///   fixed to kFixedBaseTolerance; on a moving ship the speed error and the transport rate turn the ellipse too,
///   and (6.6) does not hold. A record without positions is taken to be from a fixed base.
/// - a record at another latitude than the one given (when it carries its own): Ω depends on sin φ, and a 60°
///   record read at 30° gives a δ twelve times too large.
/// - no significant pulsation: on white noise of variance σ² (σ: the fit's residual) the amplitude A of a
///   sinusoid fitted at one frequency satisfies z = A²N/(4σ²) ~ Exp(1); the search scans M independent
///   frequencies (the band over the resolution 2π/duration), so both lines must reach z ≥ ln(M/P_FA) with a
///   false-alarm probability P_FA = 1e-3, else the record holds no pulsation to measure.
/// - model error: (6.6) with the θv1 refinement is first order in δ and in the oscillation's amplitude; against
///   the nonlinear compass (6.1) it is accurate to kModelErrorAbsolute + kModelErrorRelative |δ| (latitudes
///   30–75° either side, |δ| ≤ 5e-4, a 1' tilt: tests/analysis/imbalance_estimator_test.cpp). That bound is
///   added in quadrature to the fit's standard error, so δ ± 2σ covers the true δ whatever dominates.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"

namespace gyro {

/// An azimuth record: times [s] (strictly increasing) and azimuth errors [rad], and where the record has it,
/// the base's position per sample (empty when it does not).
struct AzimuthRecord {
  std::vector<double> t;
  std::vector<double> azimuth_error;
  std::vector<double> latitude, longitude;  ///< [rad], geodetic; empty or one per sample
};

/// A fixed base keeps its position to this [rad] (≈ 0.6 m on the Earth's surface).
inline constexpr double kFixedBaseTolerance = 1e-7;
/// The false-alarm probability of the detection test (both pulsation lines above the noise).
inline constexpr double kDetectionFalseAlarm = 1e-3;
/// The first-order theory's accuracy against the nonlinear compass: |Δδ| ≤ absolute + relative |δ| [rad].
inline constexpr double kModelErrorAbsolute = 2e-7, kModelErrorRelative = 3e-3;

/// The fit of two sinusoids and an offset.
struct TwoToneFit {
  double omega1 = 0, omega2 = 0;          ///< the two line frequencies [rad/s], omega1 < omega2
  double omega1_se = 0, omega2_se = 0;    ///< their standard errors
  double half_difference = 0;             ///< (omega2 - omega1)/2: the pulsation rate |Ω| [rad/s]
  double half_difference_se = 0;          ///< its standard error
  double mean = 0, mean_se = 0;           ///< (omega1 + omega2)/2: the Schuler frequency [rad/s]
  double amplitude1 = 0, amplitude2 = 0;  ///< √(a² + b²) of each line
  double offset = 0;                      ///< c
  double rms_residual = 0;                ///< √(RSS/(N - 7))
  int iterations = 0;                     ///< Levenberg–Marquardt iterations
};

namespace detail {

/// Least squares of y on [1, cos ω1τ, sin ω1τ, cos ω2τ, sin ω2τ]; returns the residual sum of squares.
inline double two_tone_linear(const std::vector<double>& tau, const std::vector<double>& y, double w1, double w2,
                              Eigen::Matrix<double, 5, 1>& beta) {
  Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
  double yy = 0;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    Eigen::Matrix<double, 5, 1> phi;
    phi << 1, std::cos(w1 * tau[i]), std::sin(w1 * tau[i]), std::cos(w2 * tau[i]), std::sin(w2 * tau[i]);
    A.selfadjointView<Eigen::Lower>().rankUpdate(phi);
    rhs += phi * y[i];
    yy += y[i] * y[i];
  }
  A = A.selfadjointView<Eigen::Lower>();
  beta = A.ldlt().solve(rhs);
  return std::max(0.0, yy - rhs.dot(beta));
}

}  // namespace detail

/// Fits α(t) = c + Σ_j (a_j cos ω_j τ + b_j sin ω_j τ) with ω_{1,2} = ω̄ ∓ Ω, searching ω̄ within
/// center·(1 ± center_range) and Ω within [half_sep_min, half_sep_max].
/// @throws InvalidParameter for mismatched or too short inputs or bad search ranges.
inline TwoToneFit fit_two_tone(const std::vector<double>& t, const std::vector<double>& y, double center,
                               double center_range, double half_sep_min, double half_sep_max) {
  if (t.size() != y.size())
    throw InvalidParameter("record", "as many times as values",
                           std::to_string(t.size()) + " and " + std::to_string(y.size()));
  if (t.size() < 16) throw InvalidParameter("record", "at least 16 samples", std::to_string(t.size()));
  detail::require_positive("center frequency", center);
  detail::require_non_negative("center range", center_range);
  detail::require_positive("half separation min", half_sep_min);
  if (!(half_sep_max > half_sep_min))
    throw InvalidParameter("half separation max", "a value > " + detail::format_value(half_sep_min),
                           detail::format_value(half_sep_max));
  const std::size_t N = t.size();
  const double tmid = (t.front() + t.back()) / 2, duration = t.back() - t.front();
  std::vector<double> tau(N);
  for (std::size_t i = 0; i < N; ++i) tau[i] = t[i] - tmid;

  // 1. Grid search (variable projection) on the first kGridSpan of the record, decimated to at most
  //    kGridSamples samples (still >= 8 per Schuler period: no aliasing of the lines near ω̄), in steps of
  //    1/4 of that span's resolution 2π/span. Its cost does not grow with the record.
  constexpr double kGridSpan = 3 * 86400.0;
  constexpr std::size_t kGridSamples = 4000;
  const double grid_span = std::min(duration, kGridSpan);
  std::size_t n_grid = N;
  while (n_grid > 16 && t[n_grid - 1] - t.front() > grid_span) --n_grid;
  std::size_t stride = std::max<std::size_t>(1, n_grid / kGridSamples);
  while (stride > 1 && grid_span / static_cast<double>(n_grid / stride) > std::numbers::pi / (4 * center)) --stride;
  std::vector<double> tau_g, y_g;
  for (std::size_t i = 0; i < n_grid; i += stride) tau_g.push_back(tau[i]), y_g.push_back(y[i]);
  const double step = std::numbers::pi / (2 * grid_span);
  double best = std::numeric_limits<double>::infinity(), best_c = center, best_h = half_sep_min;
  Eigen::Matrix<double, 5, 1> beta;
  const int nc = std::max(0, static_cast<int>(std::ceil(center * center_range / step)));
  for (int ic = -nc; ic <= nc; ++ic) {
    const double wc = center + ic * step;
    for (double h = half_sep_min; h <= half_sep_max + step / 2; h += step) {
      const double rss = detail::two_tone_linear(tau_g, y_g, wc - h, wc + h, beta);
      if (rss < best) best = rss, best_c = wc, best_h = h;
    }
  }
  // 2. Levenberg–Marquardt on p = (c, a1, b1, ω1, a2, b2, ω2) over the first n samples, n doubling the span
  //    each time up to the whole record (each stage starts well inside the next one's resolution).
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  detail::two_tone_linear(tau_g, y_g, best_c - best_h, best_c + best_h, beta);
  Vec7 p;
  p << beta[0], beta[1], beta[2], best_c - best_h, beta[3], beta[4], best_c + best_h;
  std::size_t n = n_grid;
  const auto rss_of = [&](const Vec7& q) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double m = q[0] + q[1] * std::cos(q[3] * tau[i]) + q[2] * std::sin(q[3] * tau[i]) +
                       q[4] * std::cos(q[6] * tau[i]) + q[5] * std::sin(q[6] * tau[i]);
      s += (y[i] - m) * (y[i] - m);
    }
    return s;
  };
  const auto normal = [&](const Vec7& q, Mat7& JtJ, Vec7& Jtr) {
    JtJ.setZero();
    Jtr.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      const double c1 = std::cos(q[3] * tau[i]), s1 = std::sin(q[3] * tau[i]);
      const double c2 = std::cos(q[6] * tau[i]), s2 = std::sin(q[6] * tau[i]);
      Vec7 J;
      J << 1, c1, s1, tau[i] * (-q[1] * s1 + q[2] * c1), c2, s2, tau[i] * (-q[4] * s2 + q[5] * c2);
      const double r = y[i] - (q[0] + q[1] * c1 + q[2] * s1 + q[4] * c2 + q[5] * s2);
      JtJ.selfadjointView<Eigen::Lower>().rankUpdate(J);
      Jtr += J * r;
    }
    JtJ = JtJ.selfadjointView<Eigen::Lower>();
  };
  double rss = 0;
  Mat7 JtJ;
  Vec7 Jtr;
  int it = 0;
  while (true) {
    rss = rss_of(p);
    double lambda = 1e-3;
    const double span = t[n - 1] - t.front();
    bool converged = false;
    for (int stage_it = 0; stage_it < 100 && !converged; ++stage_it, ++it) {
      normal(p, JtJ, Jtr);
      bool improved = false;
      for (int k = 0; k < 30 && !improved; ++k) {
        Mat7 A = JtJ;
        A.diagonal() *= (1 + lambda);
        const Vec7 dp = A.ldlt().solve(Jtr);
        const Vec7 q = p + dp;
        const double rq = rss_of(q);
        if (rq <= rss) {
          const double gain = rss - rq;
          // converged when the phase moved by the step is negligible over the span, or RSS stalls
          const double phase_step = std::max(std::abs(dp[3]), std::abs(dp[6])) * span;
          p = q, rss = rq, lambda = std::max(lambda / 10, 1e-12), improved = true;
          if (phase_step < 1e-9 || gain <= 1e-12 * rss) converged = true;
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
    if (n == N) break;
    const double next_span = 2 * span;
    while (n < N && t[n] - t.front() <= next_span) ++n;
  }
  normal(p, JtJ, Jtr);
  const double s2 = rss / static_cast<double>(N - 7);
  const Mat7 cov = s2 * JtJ.ldlt().solve(Mat7::Identity());

  TwoToneFit f;
  const bool swap = p[3] > p[6];
  const int i1 = swap ? 6 : 3, i2 = swap ? 3 : 6;
  f.omega1 = p[i1], f.omega2 = p[i2];
  f.omega1_se = std::sqrt(cov(i1, i1)), f.omega2_se = std::sqrt(cov(i2, i2));
  f.half_difference = (f.omega2 - f.omega1) / 2;
  f.half_difference_se = std::sqrt(std::max(0.0, cov(3, 3) + cov(6, 6) - 2 * cov(3, 6))) / 2;
  f.mean = (f.omega1 + f.omega2) / 2;
  f.mean_se = std::sqrt(std::max(0.0, cov(3, 3) + cov(6, 6) + 2 * cov(3, 6))) / 2;
  f.amplitude1 = swap ? std::hypot(p[4], p[5]) : std::hypot(p[1], p[2]);
  f.amplitude2 = swap ? std::hypot(p[1], p[2]) : std::hypot(p[4], p[5]);
  f.offset = p[0];
  f.rms_residual = std::sqrt(s2);
  f.iterations = it;
  return f;
}

/// The estimate of δ and what it came from.
struct ImbalanceEstimate {
  double delta = 0;                       ///< δ [rad]
  double delta_std_error = 0;             ///< its uncertainty [rad]: the fit's and the model's in quadrature
  double delta_fit_std_error = 0;         ///< the fit's standard error alone (white noise) [rad]
  double delta_model_error = 0;           ///< the first-order theory's bound at this δ [rad]
  double detection_z = 0;                 ///< the weaker line's z = A²N/(4σ²)
  double detection_threshold = 0;         ///< ln(M/P_FA): z must reach it
  double pulsation_period = 0;            ///< T = 2π/Ω [s]
  double pulsation_period_std_error = 0;  ///< [s]
  double node_spacing = 0;                ///< T/2 [s]
  double schuler_period = 0;              ///< 2π/ω̄ [s]
  double rms_residual = 0;                ///< of the fit [rad]
  long samples = 0;
  double duration = 0;  ///< t_last - t_first [s]
};

/// Options of estimate_imbalance.
struct ImbalanceEstimatorOptions {
  EarthParameters earth;
  double schuler_search = 0.02;        ///< search ω̄ within ±2 % of √(g/R)
  double pulsation_search_min = 0.05;  ///< search Ω from 0.05 U|sin φ| ...
  double pulsation_search_max = 3.0;   ///< ... to 3 U|sin φ|
};

namespace detail {
/// An angle [rad] in degrees as a reader wants it (10 significant digits: 60, not 59.999999999999993).
inline std::string degrees_text(double rad) {
  std::ostringstream os;
  os.precision(10);
  os << rad * 180 / std::numbers::pi;
  return os.str();
}
}  // namespace detail

/// Checks a record: sizes, finiteness, strictly increasing times, and a fixed base where it has positions.
/// @throws InvalidParameter naming the first bad sample.
inline void validate_record(const AzimuthRecord& rec) {
  if (rec.t.size() != rec.azimuth_error.size())
    throw InvalidParameter("record", "as many times as azimuth errors",
                           std::to_string(rec.t.size()) + " and " + std::to_string(rec.azimuth_error.size()));
  for (const auto* pos : {&rec.latitude, &rec.longitude})
    if (!pos->empty() && pos->size() != rec.t.size())
      throw InvalidParameter("record", std::string("a ") + (pos == &rec.latitude ? "latitude" : "longitude") +
                                           " per sample or none",
                             std::to_string(pos->size()) + " for " + std::to_string(rec.t.size()) + " samples");
  if (rec.t.size() < 16) throw InvalidParameter("record", "at least 16 samples", std::to_string(rec.t.size()));
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    const std::string where = "record sample " + std::to_string(i);
    detail::require_finite(where + " t", rec.t[i]);
    detail::require_finite(where + " azimuth_error", rec.azimuth_error[i]);
    if (i > 0 && !(rec.t[i] > rec.t[i - 1]))
      throw InvalidParameter(where + " t", "t > " + detail::format_value(rec.t[i - 1]) + " (strictly increasing)",
                             detail::format_value(rec.t[i]));
  }
  for (const auto* pos : {&rec.latitude, &rec.longitude}) {
    if (pos->empty()) continue;
    const char* name = pos == &rec.latitude ? "latitude" : "longitude";
    for (std::size_t i = 0; i < pos->size(); ++i) {
      detail::require_finite("record sample " + std::to_string(i) + " " + name, (*pos)[i]);
      // the longitude is compared across the ±180° seam the short way round
      double d = (*pos)[i] - pos->front();
      if (pos == &rec.longitude) d = std::remainder(d, 2 * std::numbers::pi);
      if (std::abs(d) > kFixedBaseTolerance)
        throw InvalidParameter("record", std::string("a fixed base (the ") + name +
                                             " constant to 1e-7 rad; (6.6) does not hold on a moving ship)",
                               std::string(name) + " " + detail::degrees_text((*pos)[i]) + " deg at t = " +
                                   detail::format_value(rec.t[i]) + " s against " +
                                   detail::degrees_text(pos->front()) + " deg at t = " +
                                   detail::format_value(rec.t.front()) + " s");
    }
  }
}

/// The latitude the record carries (its first sample's; validate_record checks that it is constant), if any.
inline std::optional<double> record_latitude(const AzimuthRecord& rec) {
  if (rec.latitude.empty()) return std::nullopt;
  return rec.latitude.front();
}

/// Estimates δ from an azimuth record on a fixed base at `latitude` [rad].
/// @throws InvalidParameter for a bad latitude (|φ| >= π/2 or φ = 0), a malformed record, samples further
///         apart than T_s/4, or a record shorter than a node spacing.
inline ImbalanceEstimate estimate_imbalance(const AzimuthRecord& rec, double latitude,
                                            const ImbalanceEstimatorOptions& opt = {}) {
  const EarthParameters& E = opt.earth;
  E.validate();
  detail::validate_latitude(latitude);
  const double U_sin = E.rotation_rate * std::abs(std::sin(latitude));
  if (!(U_sin > 0)) throw InvalidParameter("latitude", "a latitude off the equator (no pulsation there)", "0");
  validate_record(rec);
  if (const auto own = record_latitude(rec); own && std::abs(*own - latitude) > kFixedBaseTolerance)
    throw InvalidParameter("latitude", "the record's own latitude " + detail::degrees_text(*own) +
                                           " deg (or none: the record's is used)",
                           detail::degrees_text(latitude) + " deg");
  const double Ts = schuler_period(E);
  const double ws = schuler_modes(E, E.rotation_rate * std::cos(latitude)).mean();
  double max_gap = 0;
  for (std::size_t i = 1; i < rec.t.size(); ++i) max_gap = std::max(max_gap, rec.t[i] - rec.t[i - 1]);
  if (max_gap > Ts / 4)
    throw InvalidParameter("record sampling",
                           "samples at most T_schuler/4 = " + detail::format_value(Ts / 4) + " s apart",
                           detail::format_value(max_gap) + " s");
  const double duration = rec.t.back() - rec.t.front();
  const double node0 = std::numbers::pi / U_sin;  // the node spacing at δ = 0
  const auto hours = [](double s) {
    std::ostringstream os;
    os.precision(4);
    os << s / 3600 << " h";
    return os.str();
  };
  if (duration < node0)
    throw InvalidParameter("record duration",
                           "at least one node spacing pi/(U |sin(latitude)|) = " + hours(node0) +
                               " (the two pulsation lines are not resolved in a shorter record)",
                           hours(duration));
  const TwoToneFit f = fit_two_tone(rec.t, rec.azimuth_error, ws, opt.schuler_search, opt.pulsation_search_min * U_sin,
                                    opt.pulsation_search_max * U_sin);
  ImbalanceEstimate est;
  // the detection test (see the file comment): M independent frequencies in the band the lines were sought in
  const double N = static_cast<double>(rec.t.size());
  const double band = 2 * (ws * opt.schuler_search + opt.pulsation_search_max * U_sin);
  const double M = 1 + band * duration / (2 * std::numbers::pi);
  est.detection_threshold = std::log(M / kDetectionFalseAlarm);
  const double a_min = std::min(f.amplitude1, f.amplitude2);
  est.detection_z = f.rms_residual > 0 ? a_min * a_min * N / (4 * f.rms_residual * f.rms_residual)
                                       : std::numeric_limits<double>::infinity();
  if (!(est.detection_z >= est.detection_threshold))
    throw InvalidParameter("record", "a significant pulsation (both lines above the noise: z = A^2 N/(4 sigma^2) >= " +
                                         detail::format_value(est.detection_threshold) + " for a false-alarm "
                                         "probability of 1e-3)",
                           "z = " + detail::format_value(est.detection_z) + " (line amplitudes " +
                               detail::format_value(f.amplitude1) + " and " + detail::format_value(f.amplitude2) +
                               " rad, residual " + detail::format_value(f.rms_residual) + " rad)");
  est.pulsation_period = 2 * std::numbers::pi / f.half_difference;
  est.pulsation_period_std_error = est.pulsation_period * f.half_difference_se / f.half_difference;
  est.node_spacing = est.pulsation_period / 2;
  if (duration < est.node_spacing)
    throw InvalidParameter("record duration", "at least the fitted node spacing T/2 = " + hours(est.node_spacing),
                           hours(duration));
  est.delta = delta_from_pulsation_period(E, latitude, est.pulsation_period, /*refined=*/true);
  const double u = E.rotation_rate * std::cos(latitude);
  // dδ/dω_T = (ω_T/Ω) 2uR/g on the refined branch (Ω = √(ω_T² - κ²))
  const double k = schuler_modes(E, u).half_split();
  const double Om = std::sqrt(std::max(0.0, f.half_difference * f.half_difference - k * k));
  est.delta_fit_std_error =
      f.half_difference_se * (f.half_difference / std::max(Om, 1e-300)) * 2 * u * E.radius / E.gravity;
  est.delta_model_error = kModelErrorAbsolute + kModelErrorRelative * std::abs(est.delta);
  est.delta_std_error = std::hypot(est.delta_fit_std_error, est.delta_model_error);
  est.schuler_period = 2 * std::numbers::pi / f.mean;
  est.rms_residual = f.rms_residual;
  est.samples = static_cast<long>(rec.t.size());
  est.duration = duration;
  return est;
}

}  // namespace gyro
