#pragma once
/// @file
/// Ship tracks from logs (docs/navigation.md): the fixes of a CSV or an NMEA 0183 log, and the smooth base
/// trajectory a compass is run over.
///
/// Reading (no I/O here: any std::istream). CSV: a header naming t [s], lat_deg, lon_deg and optionally
/// heading_deg, sog_mps, cog_deg, in any order, then one fix per row. NMEA 0183: GGA and RMC give the time and
/// position (RMC also speed and course over ground), VTG speed and course, HDT and THS the heading; VTG, HDT and THS
/// belong to the fix of the GGA/RMC before them; GGA and RMC of one time are one fix. Every sentence's checksum is
/// verified. Other sentence types are skipped. A line that is not usable is counted and kept with its number and
/// reason (TrackLog::bad): a bad checksum, no checksum (a truncated line), a malformed field, a GGA without a fix
/// or an RMC marked void, a time not after the previous fix's. NMEA times are times of day: a time more than 12 h
/// before the previous one is the next day; a time up to 12 h before it, or more than 12 h after it (before
/// midnight, after it), goes backwards (a bad line). A log is
/// refused (require_usable) when more than kMaxBadFraction of its non-empty lines are bad, or when it has fewer
/// than kMinFixes fixes.
///
/// Smoothing (SmoothedTrack): latitude φ(t) and longitude λ(t) (unwrapped) are each a quintic B-spline (degree 5:
/// r̈1, which needs φ̈ and λ̈, is continuous with its first two derivatives) on uniform knots a spacing h apart, the
/// penalised least-squares fit (P-spline) of the fixes
///   min Σ_i (y_i − f(t_i))² + λ_p Σ_k (Δ³ c_k)²,   λ_p = τ⁶ / (Δt h⁵),
/// with c the B-spline coefficients, Δt the mean fix interval and τ the smoothing time. Since Δ³c / h³ is f‴ and
/// the sums approximate integrals (Σ_i ≈ ∫ dt/Δt, Σ_k ≈ ∫ dt/h), this is ∫ (y − f)² + τ⁶ ∫ f‴² up to the factor
/// 1/Δt: a low-pass filter of response ≈ 1/(1 + (ωτ)⁶), which passes a manoeuvre slower than 1/τ rad/s and
/// suppresses the fixes' noise; a straight, uniform run (f‴ = 0 on the sphere's rhumb line in φ) is kept. White noise
/// of deviation σ on the fixes leaves a velocity error of deviation σ √(Δt / (12 τ³)) (∫ ω² |H|² dω / 2π = π/6τ³).
/// The knots are the integrator's breakpoints (breakpoints()). The base sample is geodetic_sample of (φ, λ) and
/// their derivatives: the same formula on the sphere and on an ellipsoid (the unit normal), so the fixes' latitude
/// is geodetic.

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <istream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/heading.hpp"

namespace gyro {

/// One fix of a logged track. Angles in radians; the optional values are NaN when the log has none.
struct TrackFix {
  double t = 0;          ///< [s], from the log's first fix (CSV: the t column as given)
  double latitude = 0;   ///< φ [rad], geodetic
  double longitude = 0;  ///< λ [rad]
  double heading = std::numeric_limits<double>::quiet_NaN();  ///< true heading [rad] (HDT, THS, heading_deg)
  double sog = std::numeric_limits<double>::quiet_NaN();      ///< speed over ground [m/s] (RMC, VTG, sog_mps)
  double cog = std::numeric_limits<double>::quiet_NaN();      ///< course over ground [rad] (RMC, VTG, cog_deg)
  long line = 0;         ///< the line of the log it starts on (1-based)
};

/// What was read from a log: its fixes in time order and the lines that could not be used.
struct TrackLog {
  struct BadLine {
    long line;         ///< 1-based
    std::string what;  ///< why it was not used
  };
  std::vector<TrackFix> fixes;
  std::vector<BadLine> bad;
  long lines = 0;  ///< non-empty lines read
};

/// A log is refused when more than this fraction of its non-empty lines are bad.
inline constexpr double kMaxBadFraction = 0.1;
/// ... or when it has fewer fixes than this (a quintic needs six coefficients; four fixes and the smoothing fix them).
inline constexpr std::size_t kMinFixes = 4;

namespace detail {

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

inline std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

/// A whole field as a finite number, or nothing.
inline std::optional<double> number(std::string_view f) {
  f = trim(f);
  if (f.empty()) return std::nullopt;
  if (f.front() == '+') f.remove_prefix(1);
  double v;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// NMEA's (d)ddmm.mmmm with its hemisphere letter as an angle [rad], or nothing when malformed.
inline std::optional<double> nmea_angle(std::string_view value, std::string_view hemisphere, char positive,
                                        char negative, double max_deg) {
  const auto v = number(value);
  if (!v || *v < 0 || hemisphere.size() != 1) return std::nullopt;
  const double degrees = std::floor(*v / 100), minutes = *v - 100 * degrees;
  if (!(minutes < 60)) return std::nullopt;
  const double d = degrees + minutes / 60;
  if (!(d <= max_deg)) return std::nullopt;
  if (hemisphere[0] == positive) return d * std::numbers::pi / 180;
  if (hemisphere[0] == negative) return -d * std::numbers::pi / 180;
  return std::nullopt;
}

/// hhmmss(.ss) as seconds of the day, or nothing.
inline std::optional<double> nmea_time(std::string_view f) {
  const auto v = number(f);
  if (!v || *v < 0 || f.size() < 6) return std::nullopt;
  const double hh = std::floor(*v / 10000), mm = std::floor((*v - hh * 10000) / 100), ss = *v - hh * 10000 - mm * 100;
  if (!(hh < 24 && mm < 60 && ss < 60)) return std::nullopt;
  return hh * 3600 + mm * 60 + ss;
}

inline int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

inline std::string hex2(unsigned v) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  return {kHex[(v >> 4) & 0xF], kHex[v & 0xF]};
}

}  // namespace detail

/// Reads an NMEA 0183 log (file comment). Never throws for a bad line: it is counted in the result.
inline TrackLog read_nmea_log(std::istream& in) {
  constexpr double kKnot = 1852.0 / 3600;  // [m/s]
  constexpr double kDeg = std::numbers::pi / 180;
  TrackLog log;
  std::string raw;
  long line = 0;
  std::optional<TrackFix> current;  // the fix being assembled (its GGA/RMC time)
  double day_offset = 0, last_time_of_day = -1;
  const auto bad = [&](std::string what) { log.bad.push_back({line, std::move(what)}); };
  const auto finish = [&] {
    if (current) log.fixes.push_back(*current);
    current.reset();
  };
  // starts or continues the fix at the time of day `tod`; false (a bad line) when the time goes backwards
  const auto at_time = [&](double tod) {
    if (last_time_of_day >= 0 && tod != last_time_of_day) {
      if (tod < last_time_of_day - 43200)
        day_offset += 86400;  // past midnight
      else if (tod < last_time_of_day || tod > last_time_of_day + 43200) {  // back, or back across midnight
        bad("time " + detail::format_value(tod) + " s of day goes back from " + detail::format_value(last_time_of_day));
        return false;
      }
    }
    const double t = day_offset + tod;
    if (!current || current->t != t) {
      finish();
      current = TrackFix{};
      current->t = t;
      current->line = line;
      current->latitude = current->longitude = std::numeric_limits<double>::quiet_NaN();
    }
    last_time_of_day = tod;
    return true;
  };
  while (std::getline(in, raw)) {
    ++line;
    const std::string_view s = detail::trim(raw);
    if (s.empty()) continue;
    ++log.lines;
    if (s.front() != '$') {
      bad("not an NMEA sentence (no leading '$')");
      continue;
    }
    const auto star = s.rfind('*');
    if (star == std::string_view::npos || star + 3 != s.size()) {
      bad("no checksum '*hh' at the end (a truncated line?)");
      continue;
    }
    const std::string_view body = s.substr(1, star - 1);
    const int h1 = detail::hex_digit(s[star + 1]), h2 = detail::hex_digit(s[star + 2]);
    unsigned sum = 0;
    for (const char c : body) sum ^= static_cast<unsigned char>(c);
    if (h1 < 0 || h2 < 0 || unsigned(h1 * 16 + h2) != sum) {
      bad("checksum " + std::string(s.substr(star + 1)) + ", computed " + detail::hex2(sum));
      continue;
    }
    const auto f = detail::split(body, ',');
    if (f[0].size() != 5) {
      bad("malformed address field '" + std::string(f[0]) + "'");
      continue;
    }
    const std::string_view type = f[0].substr(2);
    if (type == "GGA") {
      if (f.size() < 7) {
        bad("GGA with " + std::to_string(f.size()) + " fields, expected at least 7");
        continue;
      }
      const auto tod = detail::nmea_time(f[1]);
      const auto lat = detail::nmea_angle(f[2], f[3], 'N', 'S', 90), lon = detail::nmea_angle(f[4], f[5], 'E', 'W', 180);
      const auto quality = detail::number(f[6]);
      if (!tod || !lat || !lon || !quality) {
        bad("GGA with a malformed time, position or fix quality");
        continue;
      }
      if (*quality == 0) {
        bad("GGA without a fix (quality 0)");
        continue;
      }
      if (!at_time(*tod)) continue;
      current->latitude = *lat, current->longitude = *lon;
    } else if (type == "RMC") {
      if (f.size() < 10) {
        bad("RMC with " + std::to_string(f.size()) + " fields, expected at least 10");
        continue;
      }
      const auto tod = detail::nmea_time(f[1]);
      const auto lat = detail::nmea_angle(f[3], f[4], 'N', 'S', 90), lon = detail::nmea_angle(f[5], f[6], 'E', 'W', 180);
      if (!tod || !lat || !lon || f[2].size() != 1) {
        bad("RMC with a malformed time, status or position");
        continue;
      }
      if (f[2][0] != 'A') {
        bad("RMC marked void (status " + std::string(f[2]) + ")");
        continue;
      }
      if (!at_time(*tod)) continue;
      current->latitude = *lat, current->longitude = *lon;
      if (const auto v = detail::number(f[7])) current->sog = *v * kKnot;
      if (const auto c = detail::number(f[8])) current->cog = *c * kDeg;
    } else if (type == "VTG" || type == "HDT" || type == "THS") {
      if (!current) continue;  // before the first fix: nothing to attach it to
      if (type == "VTG") {
        if (f.size() < 8) {
          bad("VTG with " + std::to_string(f.size()) + " fields, expected at least 8");
          continue;
        }
        if (const auto c = detail::number(f[1])) current->cog = *c * kDeg;
        if (const auto v = detail::number(f[5])) current->sog = *v * kKnot;
      } else {
        const auto h = f.size() >= 3 ? detail::number(f[1]) : std::nullopt;
        if (!h || (type == "THS" && f[2] == "V")) {
          bad(std::string(type) + " without a valid heading");
          continue;
        }
        current->heading = *h * kDeg;
      }
    }
  }
  finish();
  // a fix needs a position (an HDT-only epoch has none)
  std::erase_if(log.fixes, [](const TrackFix& x) { return !std::isfinite(x.latitude); });
  if (!log.fixes.empty()) {
    const double t0 = log.fixes.front().t;
    for (auto& x : log.fixes) x.t -= t0;
  }
  return log;
}

/// Reads a CSV track (file comment). @throws InvalidParameter("trajectory", ...) when the header lacks a column.
inline TrackLog read_track_csv(std::istream& in) {
  constexpr double kDeg = std::numbers::pi / 180;
  TrackLog log;
  std::string raw;
  long line = 0;
  std::array<int, 6> col{-1, -1, -1, -1, -1, -1};  // t, lat, lon, heading, sog, cog
  static constexpr std::array<std::string_view, 6> kNames{"t", "lat_deg", "lon_deg", "heading_deg", "sog_mps",
                                                          "cog_deg"};
  std::size_t columns = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string_view s = detail::trim(raw);
    if (s.empty()) continue;
    const auto f = detail::split(s, ',');
    if (columns == 0) {  // the header
      for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t k = 0; k < kNames.size(); ++k)
          if (detail::trim(f[i]) == kNames[k]) col[k] = int(i);
      for (int k = 0; k < 3; ++k)
        if (col[k] < 0)
          throw InvalidParameter("trajectory", "a CSV header with the columns t, lat_deg, lon_deg",
                                 "'" + std::string(s) + "'");
      columns = f.size();
      continue;
    }
    ++log.lines;
    if (f.size() != columns) {
      log.bad.push_back({line, std::to_string(f.size()) + " fields, expected " + std::to_string(columns)});
      continue;
    }
    std::array<std::optional<double>, 6> v;
    for (std::size_t k = 0; k < 6; ++k)
      if (col[k] >= 0) v[k] = detail::number(f[col[k]]);
    if (!v[0] || !v[1] || !v[2] || !(std::abs(*v[1]) < 90)) {
      log.bad.push_back({line, "a malformed t, lat_deg or lon_deg (|lat_deg| < 90)"});
      continue;
    }
    if (!log.fixes.empty() && !(*v[0] > log.fixes.back().t)) {
      log.bad.push_back({line, "t = " + detail::format_value(*v[0]) + " s is not after the previous fix's " +
                                   detail::format_value(log.fixes.back().t)});
      continue;
    }
    TrackFix x;
    x.t = *v[0], x.latitude = *v[1] * kDeg, x.longitude = *v[2] * kDeg, x.line = line;
    if (v[3]) x.heading = *v[3] * kDeg;
    if (v[4]) x.sog = *v[4];
    if (v[5]) x.cog = *v[5] * kDeg;
    log.fixes.push_back(x);
  }
  return log;
}

/// A CSV or an NMEA log, told apart by the first non-blank character ('$': NMEA).
inline TrackLog read_track(std::istream& in) {
  while (in && (in.peek() == ' ' || in.peek() == '\n' || in.peek() == '\r' || in.peek() == '\t')) in.get();
  return in.peek() == '$' ? read_nmea_log(in) : read_track_csv(in);
}

/// @throws InvalidParameter("trajectory", ...) when more than kMaxBadFraction of the lines are bad or fewer than
/// kMinFixes fixes remain; `name` is the log's name as the user gave it.
inline void require_usable(const TrackLog& log, const std::string& name) {
  if (double(log.bad.size()) > kMaxBadFraction * double(log.lines))
    throw InvalidParameter("trajectory",
                           "a log with at most 10 % bad lines ('" + name + "': first bad line " +
                               std::to_string(log.bad.front().line) + ": " + log.bad.front().what + ")",
                           std::to_string(log.bad.size()) + " bad of " + std::to_string(log.lines));
  if (log.fixes.size() < kMinFixes)
    throw InvalidParameter("trajectory", "a log with at least 4 fixes ('" + name + "')",
                           std::to_string(log.fixes.size()));
}

/// How a track is smoothed (file comment).
struct TrackSmoothing {
  double smoothing_time = 30;  ///< τ [s]: the filter's corner 1/τ [rad/s]; > 0
  double knot_spacing = 0;     ///< h [s]; 0: the median fix interval (at least 1 s)
  double max_gap = 60;         ///< the longest interval between fixes [s]; a longer gap is an error

  void validate() const {
    detail::require_positive("track smoothing time", smoothing_time);
    detail::require_non_negative("track knot spacing", knot_spacing);
    detail::require_positive("track max gap", max_gap);
  }
};

namespace detail {

/// The values and first two derivatives (in u) of the six quintic B-splines that are non-zero on [j, j + 1) of
/// the uniform knots 0, 1, 2, ... at u = j + x, x in [0, 1]: Cox–de Boor with derivatives (Piegl & Tiller's
/// algorithm A2.3) on the integer knots.
inline std::array<std::array<double, 6>, 3> quintic_basis(double x) {
  constexpr int p = 5;
  // knots relative to the interval start: U[k] = k - p for k = 0 .. 2p + 1, the interval is [U[p], U[p + 1])
  double ndu[p + 1][p + 1], left[p + 1], right[p + 1];
  ndu[0][0] = 1;
  for (int j = 1; j <= p; ++j) {
    left[j] = x - (1 - j);   // u − U[span + 1 − j]
    right[j] = j - x;        // U[span + j] − u
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  std::array<std::array<double, 6>, 3> ders{};
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  constexpr int n = 2;
  for (int r = 0; r <= p; ++r) {
    double a[2][p + 1] = {};
    int s1 = 0, s2 = 1;
    a[0][0] = 1;
    for (int k = 1; k <= n; ++k) {
      double d = 0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk, j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double f = p;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= f;
    f *= p - k;
  }
  return ders;
}

}  // namespace detail

/// A ship's logged track smoothed into a base trajectory (file comment): a BaseTrajectory with breakpoints (its
/// knots) and a span (the log's first to last fix, t = 0 at the first). Immutable.
template <class S = double>
class SmoothedTrack {
 public:
  using Scalar = S;

  /// @throws InvalidParameter for bad options, fewer than kMinFixes fixes, unsorted times, a fix off the Earth, or a
  ///         gap longer than opt.max_gap (naming the times and the log's line).
  SmoothedTrack(const EarthParameters& earth, std::vector<TrackFix> fixes, TrackSmoothing opt = {}) : earth_(earth) {
    earth.validate();
    opt.validate();
    if (fixes.size() < kMinFixes)
      throw InvalidParameter("trajectory", "at least 4 fixes", std::to_string(fixes.size()));
    const double t0 = fixes.front().t;
    std::vector<double> gaps;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      detail::require_finite("fix time", fixes[i].t);
      detail::validate_geo({fixes[i].latitude, fixes[i].longitude});
      fixes[i].t -= t0;
      if (i == 0) continue;
      const double gap = fixes[i].t - fixes[i - 1].t;
      if (!(gap > 0))
        throw InvalidParameter("trajectory", "fix times in ascending order",
                               "t = " + detail::format_value(fixes[i].t + t0) + " s after " +
                                   detail::format_value(fixes[i - 1].t + t0) + " s (line " +
                                   std::to_string(fixes[i].line) + ")");
      if (gap > opt.max_gap)
        throw InvalidParameter("trajectory",
                               "fixes at most " + detail::format_value(opt.max_gap) + " s apart (the track max gap)",
                               "a gap of " + detail::format_value(gap) + " s after t = " +
                                   detail::format_value(fixes[i - 1].t + t0) + " s (line " +
                                   std::to_string(fixes[i].line) + ")");
      gaps.push_back(gap);
    }
    span_ = fixes.back().t;
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    h_ = opt.knot_spacing > 0 ? opt.knot_spacing : std::max(1.0, gaps[gaps.size() / 2]);
    intervals_ = std::max(1, int(std::ceil(span_ / h_ - 1e-9)));
    const double dt_mean = span_ / double(fixes.size() - 1);
    const double lambda = std::pow(opt.smoothing_time, 6) / (dt_mean * std::pow(h_, 5));
    // latitude and the unwrapped longitude, from the first fix's: coefficients of the size of the track's extent,
    // not of 1 rad, keep the round-off of the derivatives (a difference of six coefficients over h) that much
    // smaller (at 1 rad, 1e-16 rad over h = 10 s would be 1e-6 of r̈1's differences in the consistency check)
    lat0_ = fixes.front().latitude, lon0_ = fixes.front().longitude;
    Eigen::VectorXd lat(fixes.size()), lon(fixes.size());
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      lat[i] = fixes[i].latitude - lat0_;
      lon[i] = i == 0 ? 0.0 : lon[i - 1] + std::remainder(fixes[i].longitude - fixes[i - 1].longitude, 2 * std::numbers::pi);
    }
    fit(fixes, lambda, lat, lon);
  }

  /// r1, ṙ1, r̈1 at t (inertial).
  BaseSample<S> sample(S t) const {
    const auto g = geodetic(t);
    return detail::geodetic_sample<S>(S(earth_.rotation_rate), t, g[0], g[1], g[2], g[3], g[4], g[5]);
  }

  /// The smoothed position at t [rad], longitude in (−π, π].
  GeoPoint position(S t) const {
    const auto g = geodetic(t);
    return {static_cast<double>(g[0]), std::remainder(static_cast<double>(g[1]), 2 * std::numbers::pi)};
  }

  /// The interior knots: where the fifth derivative of φ, λ jumps.
  std::vector<double> breakpoints() const {
    std::vector<double> out;
    for (int k = 1; k < intervals_; ++k) out.push_back(k * h_);
    return out;
  }

  /// @throws InvalidParameter for t_end beyond the last fix.
  void check_span(double t_end) const {
    if (!(t_end <= span_))
      throw InvalidParameter("t-end", "a time <= the track's last fix at " + detail::format_value(span_) + " s",
                             detail::format_value(t_end));
  }

  double span() const { return span_; }          ///< the last fix's time [s]
  double knot_spacing() const { return h_; }     ///< h [s]
  double rms_residual() const { return rms_; }   ///< of the fixes against the spline [m] (R = the Earth's radius)

 private:
  void fit(const std::vector<TrackFix>& fixes, double lambda, const Eigen::VectorXd& lat, const Eigen::VectorXd& lon) {
    const int n = intervals_ + 5;
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd rhs_lat = Eigen::VectorXd::Zero(n), rhs_lon = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      const auto [j, x] = locate(fixes[i].t);
      const auto b = detail::quintic_basis(x)[0];
      for (int a = 0; a < 6; ++a) {
        rhs_lat[j + a] += b[a] * lat[i];
        rhs_lon[j + a] += b[a] * lon[i];
        for (int c = 0; c < 6; ++c) trip.emplace_back(j + a, j + c, b[a] * b[c]);
      }
    }
    // λ Σ (Δ³c)²: Δ³c_k = c_{k+3} − 3 c_{k+2} + 3 c_{k+1} − c_k
    constexpr double d3[4] = {-1, 3, -3, 1};
    for (int k = 0; k + 3 < n; ++k)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c) trip.emplace_back(k + a, k + c, lambda * d3[a] * d3[c]);
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success)
      throw InvalidParameter("trajectory", "fixes that determine the spline (a knot spacing the fixes cover)",
                             "a singular fit at knot spacing " + detail::format_value(h_) + " s");
    c_lat_ = ldlt.solve(rhs_lat);
    c_lon_ = ldlt.solve(rhs_lon);
    double ss = 0;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      const auto g = geodetic(S(fixes[i].t));
      const double dn = double(g[0]) - lat0_ - lat[i], de = (double(g[1]) - lon0_ - lon[i]) * std::cos(fixes[i].latitude);
      ss += dn * dn + de * de;
    }
    rms_ = earth_.radius * std::sqrt(ss / double(fixes.size()));
  }

  /// The knot interval j of t (clamped to the span) and the local coordinate x in it.
  std::pair<int, double> locate(double t) const {
    const double u = t / h_;
    const int j = std::clamp(int(std::floor(u)), 0, intervals_ - 1);
    return {j, u - j};
  }

  /// φ, λ, φ̇, λ̇, φ̈, λ̈ at t.
  std::array<S, 6> geodetic(S t) const {
    const auto [j, x] = locate(static_cast<double>(t));
    const auto b = detail::quintic_basis(x);
    std::array<S, 6> g{};
    const double scale[3] = {1, 1 / h_, 1 / (h_ * h_)};
    for (int d = 0; d < 3; ++d) {
      double yl = 0, yo = 0;
      for (int a = 0; a < 6; ++a) {
        yl += b[d][a] * c_lat_[j + a];
        yo += b[d][a] * c_lon_[j + a];
      }
      g[2 * d] = S(yl * scale[d]);
      g[2 * d + 1] = S(yo * scale[d]);
    }
    g[0] += S(lat0_), g[1] += S(lon0_);
    return g;
  }

  EarthParameters earth_;
  double span_ = 0, h_ = 1, rms_ = 0, lat0_ = 0, lon0_ = 0;
  int intervals_ = 1;
  Eigen::VectorXd c_lat_, c_lon_;
};

/// How a smoothed track agrees with what its log says beside the positions: the rms differences of the smoothed
/// speed and course over ground from the logged ones, and of the logged heading from the smoothed course (a ship
/// heading where it goes, as heading.hpp's true heading), over the fixes that have them and lie more than
/// `margin` [s] from the track's ends; courses only where the smoothed speed is >= 0.5 m/s (below, a course is
/// noise). NaN and a count of 0 where no fix has the value.
struct TrackAgreement {
  double sog_rms = std::numeric_limits<double>::quiet_NaN();      ///< [m/s]
  double cog_rms = std::numeric_limits<double>::quiet_NaN();      ///< [rad], on the circle
  double heading_rms = std::numeric_limits<double>::quiet_NaN();  ///< logged heading − smoothed course [rad]
  long sog_count = 0, cog_count = 0, heading_count = 0;
};

template <class S>
TrackAgreement compare_with_log(const SmoothedTrack<S>& track, const EarthParameters& earth,
                                const std::vector<TrackFix>& fixes, double margin = 0) {
  double ss[3] = {0, 0, 0};
  long n[3] = {0, 0, 0};
  const double t0 = fixes.empty() ? 0 : fixes.front().t;
  for (const TrackFix& f : fixes) {
    const double t = f.t - t0;
    if (t < margin || t > track.span() - margin) continue;
    const GroundTrack<S> g = ground_track<S>(earth, track.sample(S(t)), S(0));
    const double v = double(g.speed), c = double(g.course);
    const auto add = [&](int k, double d) { ss[k] += d * d, ++n[k]; };
    if (std::isfinite(f.sog)) add(0, v - f.sog);
    if (v >= 0.5 && std::isfinite(f.cog)) add(1, std::remainder(c - f.cog, 2 * std::numbers::pi));
    if (v >= 0.5 && std::isfinite(f.heading)) add(2, std::remainder(f.heading - c, 2 * std::numbers::pi));
  }
  TrackAgreement a;
  const auto rms = [&](int k) { return n[k] ? std::sqrt(ss[k] / double(n[k])) : std::numeric_limits<double>::quiet_NaN(); };
  a.sog_rms = rms(0), a.cog_rms = rms(1), a.heading_rms = rms(2);
  a.sog_count = n[0], a.cog_count = n[1], a.heading_count = n[2];
  return a;
}

}  // namespace gyro
