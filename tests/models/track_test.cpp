#include "gyro/models/track.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/models/heading.hpp"
#include "gyro/models/helm.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/horizon_observables.hpp"
#include "gyro/models/local_frames.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::deg;
using gyro::EarthParameters;
using gyro::TrackFix;

namespace {

constexpr double kPi = std::numbers::pi;
const EarthParameters kEarth{};

/// A sentence with its checksum, computed here (not with the CLI's writer).
std::string nmea(const std::string& body) {
  unsigned c = 0;
  for (const char ch : body) c ^= static_cast<unsigned char>(ch);
  char buf[8];
  std::snprintf(buf, sizeof buf, "*%02X", c);
  return "$" + body + buf;
}

std::string ddmm(double rad, bool lat) {
  const double total = std::round(std::abs(rad) * 180 / kPi * 60 * 1e5) / 1e5;  // minutes, to the 5 decimals written
  const double whole = std::floor(total / 60), minutes = total - 60 * whole;
  char buf[32];
  std::snprintf(buf, sizeof buf, lat ? "%02d%08.5f,%c" : "%03d%08.5f,%c", int(whole), minutes,
                lat ? (rad >= 0 ? 'N' : 'S') : (rad >= 0 ? 'E' : 'W'));
  return buf;
}

std::string hhmmss(double tod) {
  const int h = int(tod / 3600), m = int((tod - h * 3600) / 60);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d%02d%05.2f", h, m, tod - h * 3600 - m * 60);
  return buf;
}

/// GGA, RMC and HDT of one fix at the time of day tod.
std::string epoch(double tod, double lat, double lon, double sog, double cog, double heading) {
  char rmc_tail[64];
  std::snprintf(rmc_tail, sizeof rmc_tail, ",%.2f,%.2f,151226,,", sog * 3600 / 1852, cog * 180 / kPi);
  char hdt[32];
  std::snprintf(hdt, sizeof hdt, "HEHDT,%.2f,T", heading * 180 / kPi);
  return nmea("GPGGA," + hhmmss(tod) + "," + ddmm(lat, true) + "," + ddmm(lon, false) + ",1,09,0.9,12.0,M,40.0,M,,") +
         "\r\n" + nmea("GPRMC," + hhmmss(tod) + ",A," + ddmm(lat, true) + "," + ddmm(lon, false) + rmc_tail) + "\r\n" +
         nmea(hdt) + "\r\n";
}

}  // namespace

TEST_CASE("the quintic B-splines sum to one and their derivatives are their differences", "[models][track]") {
  for (const double x : {0.0, 0.13, 0.5, 0.97}) {
    const auto b = gyro::detail::quintic_basis(x);
    double sum = 0, dsum = 0, ddsum = 0;
    for (int a = 0; a < 6; ++a) sum += b[0][a], dsum += b[1][a], ddsum += b[2][a];
    CHECK_THAT(sum, WithinAbs(1, 1e-15));
    CHECK_THAT(dsum, WithinAbs(0, 1e-14));
    CHECK_THAT(ddsum, WithinAbs(0, 1e-13));
    // central differences at 1e-5: truncation h²/6 |B'''| ~ 1e-10, round-off 1e-16/1e-5 (first), 1e-16/1e-10 (second)
    const double h = 1e-5;
    const auto p = gyro::detail::quintic_basis(x + h), m = gyro::detail::quintic_basis(x - h);
    for (int a = 0; a < 6; ++a) {
      CHECK_THAT(b[1][a], WithinAbs((p[0][a] - m[0][a]) / (2 * h), 1e-9));
      CHECK_THAT(b[2][a], WithinAbs((p[1][a] - m[1][a]) / (2 * h), 1e-8));
    }
  }
  // the uniform quintic B-spline at a knot: 1/120, 26/120, 66/120, 26/120, 1/120, 0
  const auto k = gyro::detail::quintic_basis(0);
  CHECK_THAT(k[0][0], WithinAbs(1.0 / 120, 1e-16));
  CHECK_THAT(k[0][2], WithinAbs(66.0 / 120, 1e-15));
  CHECK_THAT(k[0][5], WithinAbs(0, 1e-16));
}

TEST_CASE("a smoothed track reproduces a quadratic motion exactly, whatever the smoothing", "[models][track]") {
  // the penalty acts on third differences, which vanish on a quadratic: the fit is exact to round-off. The normal
  // equations' condition grows like λ_p (4.7e4 at τ = 60 s): ~λ_p eps ~ 1e-11 relative on the coefficients, amplified
  // by the differences of six of them over h for each derivative: 1e-8 on ṙ1 and 1e-6 on r̈1, relative, as bounds
  const double a0 = deg(50), a1 = 8.0 / 6.371e6, a2 = 1e-3 / 6.371e6;  // φ(t) = a0 + a1 t + a2 t²
  const double b0 = deg(3), b1 = 5.0 / (6.371e6 * std::cos(a0)), b2 = -2e-3 / 6.371e6;
  std::vector<TrackFix> fixes;
  for (int i = 0; i <= 120; ++i) {
    const double t = 10.0 * i;
    TrackFix f;
    f.t = t, f.latitude = a0 + a1 * t + a2 * t * t, f.longitude = b0 + b1 * t + b2 * t * t, f.line = i + 1;
    fixes.push_back(f);
  }
  for (const double tau : {5.0, 60.0}) {
    const gyro::SmoothedTrack<double> track(kEarth, fixes, {tau, 0, 60});
    CHECK(track.knot_spacing() == 10);
    CHECK(track.breakpoints().size() == 119);
    for (const double t : {0.0, 333.3, 1200.0}) {
      const auto b = track.sample(t);
      const double phi = a0 + a1 * t + a2 * t * t, lam = b0 + b1 * t + b2 * t * t;
      const auto expected = gyro::detail::geodetic_sample<double>(kEarth.rotation_rate, t, phi, lam, a1 + 2 * a2 * t,
                                                                  b1 + 2 * b2 * t, 2 * a2, 2 * b2);
      INFO("t = " << t << " tau = " << tau << ": dv1 " << (b.v1 - expected.v1).norm() << " of " << expected.v1.norm()
                  << ", da1 " << (b.a1 - expected.a1).norm() << " of " << expected.a1.norm());
      CHECK((b.r1 - expected.r1).norm() < 1e-12);
      CHECK((b.v1 - expected.v1).norm() < 1e-8 * expected.v1.norm());
      CHECK((b.a1 - expected.a1).norm() < 1e-6 * expected.a1.norm());
    }
    CHECK(track.rms_residual() < 1e-5);  // [m]
  }
}

TEST_CASE("the NMEA reader verifies checksums and counts bad lines by number, with their reasons", "[models][track]") {
  std::string log = epoch(86390, deg(60), deg(5), 5, 0, 0);                   // lines 1-3 (the day before)
  log += epoch(0, deg(60.0005), deg(5), 5, 0, 0);                            // 4-6: 00:00:00, the next day
  log += nmea("GPGSV,3,1,11,03,03,111,00") + "\r\n";                        // 7: skipped (not a track sentence)
  std::string bad = epoch(10, deg(60.001), deg(5), 5, 0, 0);
  bad[bad.find('*') + 1] = bad[bad.find('*') + 1] == '0' ? '1' : '0';         // 8: a bad checksum
  log += bad;                                                                 // 9, 10 fine (RMC, HDT of t = 10)
  log += "$GPGGA,000020.00,6000.1,N,00500.0\r\n";                             // 11: truncated
  log += epoch(5, deg(60.002), deg(5), 5, 0, 0);  // 12-13: time going backwards; 14: its HDT joins the last fix
  log += nmea("GPRMC,000030.00,V,6000.12,N,00500.00,E,0.0,0.0,151226,,") + "\r\n";  // 15: void
  log += nmea("GPGGA,000040.00,6000.13,N,00500.00,E,0,00,,,M,,M,,") + "\r\n";       // 16: no fix
  log += "\r\n";                                                              // 17: empty, not counted
  log += epoch(50, deg(60.003), deg(5), 5, 0, 0);                             // 18-20
  std::istringstream in(log);
  const gyro::TrackLog r = gyro::read_track(in);
  for (const auto& f : r.fixes) UNSCOPED_INFO("fix t = " << f.t << " line " << f.line);
  for (const auto& b : r.bad) UNSCOPED_INFO("bad line " << b.line << ": " << b.what);
  REQUIRE(r.fixes.size() == 4);  // 23:59:50, 00:00:00, 00:00:10 (from its RMC), 00:00:50
  CHECK(r.fixes[0].t == 0);
  CHECK_THAT(r.fixes[1].t, WithinAbs(10, 1e-9));   // across midnight
  CHECK_THAT(r.fixes[2].t, WithinAbs(20, 1e-9));
  CHECK_THAT(r.fixes[3].t, WithinAbs(60, 1e-9));
  CHECK(r.fixes[2].line == 9);
  CHECK_THAT(r.fixes[1].latitude, WithinAbs(deg(60.0005), 1e-12));
  CHECK_THAT(r.fixes[0].sog, WithinAbs(5, 0.005 * 1852 / 3600));  // two decimals of knots
  CHECK(r.lines == 19);
  std::vector<long> lines;
  for (const auto& b : r.bad) lines.push_back(b.line);
  CHECK(lines == std::vector<long>{8, 11, 12, 13, 15, 16});
  CHECK_THAT(r.bad[0].what, Contains("checksum"));
  CHECK_THAT(r.bad[1].what, Contains("no checksum"));
  CHECK_THAT(r.bad[2].what, Contains("goes back"));
  CHECK_THAT(r.bad[4].what, Contains("void"));
  CHECK_THAT(r.bad[5].what, Contains("without a fix"));
  // 6 of 19 lines bad: more than 10 %, the log is refused by name
  CHECK_THROWS_WITH(gyro::require_usable(r, "x.nmea"),
                    Contains("trajectory: expected a log with at most 10 % bad lines ('x.nmea': first bad line 8: checksum"));
}

TEST_CASE("the CSV reader takes the columns by name and counts malformed rows", "[models][track]") {
  std::istringstream in(
      "lat_deg,t,lon_deg,sog_mps\n60,0,5,3\n60.001,10,5,3\n60.002,x,5,3\n60.003,30,5\n60.004,5,5,3\n60.005,40,5,3\n");
  const auto r = gyro::read_track(in);
  REQUIRE(r.fixes.size() == 3);
  CHECK(r.fixes[2].t == 40);
  CHECK(r.fixes[1].sog == 3);
  CHECK(std::isnan(r.fixes[1].heading));
  REQUIRE(r.bad.size() == 3);
  CHECK(r.bad[0].line == 4);
  CHECK_THAT(r.bad[1].what, Contains("3 fields, expected 4"));
  CHECK_THAT(r.bad[2].what, Contains("t = 5 s is not after the previous fix's 10"));
  std::istringstream no_lat("t,lon_deg\n0,5\n");
  CHECK_THROWS_WITH(gyro::read_track(no_lat), Contains("trajectory: expected a CSV header with the columns t, lat_deg, lon_deg"));
}

TEST_CASE("a gap in a track longer than the limit is an error naming the time and line", "[models][track]") {
  std::vector<TrackFix> fixes;
  for (const double t : {0.0, 10.0, 20.0, 100.0, 110.0}) {
    TrackFix f;
    f.t = t, f.latitude = deg(40), f.longitude = 0, f.line = int(t) + 1;
    fixes.push_back(f);
  }
  CHECK_THROWS_WITH(gyro::SmoothedTrack<double>(kEarth, fixes, {30, 0, 60}),
                    Contains("trajectory: expected fixes at most 60 s apart (the track max gap), got a gap of 80 s "
                             "after t = 20 s (line 101)"));
  CHECK_NOTHROW(gyro::SmoothedTrack<double>(kEarth, fixes, {30, 0, 90}));
  CHECK_THROWS_WITH(gyro::SmoothedTrack<double>(kEarth, fixes, {0, 0, 90}),
                    Contains("track smoothing time: expected a finite value > 0, got 0"));
}

TEST_CASE("a generated NMEA log of a zig-zag with a speed change replays to the analytic manoeuvre's compass",
          "[models][track][compass]") {
  // The analytic manoeuvre: a helm route at 60° N (CommandedRoute), 8 m/s on 0°, course orders ±10° every 600 s
  // (ramps of 120 s: 0.17°/s) and a speed change to 12 m/s at 1800 s (a ramp of 240 s). The log: GGA, RMC, HDT
  // every 10 s from 23:50:00 (it crosses midnight), positions with Gaussian noise σ = 3 m north and east.
  const double t_end = 3600, dt = 10, sigma = 3, tau = 10;
  const std::vector<gyro::HelmCommand> cmds{{600, 8, deg(10)},   {1200, 8, deg(-10)}, {1800, 12, deg(-10)},
                                            {2400, 12, deg(10)}, {3000, 12, deg(-10)}};
  const gyro::CommandedRoute<double> route(kEarth, {deg(60), deg(5)}, gyro::Helm::steady(8, 0), cmds, 120, t_end);
  std::mt19937_64 rng(16);
  std::normal_distribution<double> noise(0, sigma);
  std::string log;
  for (int i = 0; i * dt <= t_end; ++i) {
    const double t = i * dt;
    const gyro::GeoPoint p = route.position(t);
    const auto g = gyro::ground_track(kEarth, route.sample(t), 0.0);
    const double lat = p.latitude + noise(rng) / kEarth.radius;
    const double lon = p.longitude + noise(rng) / (kEarth.radius * std::cos(p.latitude));
    log += epoch(std::fmod(85800 + t, 86400), lat, lon, g.speed, g.course, g.course);
  }
  std::istringstream in(log);
  const auto r = gyro::read_nmea_log(in);
  REQUIRE(r.bad.empty());
  REQUIRE(r.fixes.size() == 361);
  const gyro::SmoothedTrack<double> track(kEarth, r.fixes, {tau, 0, 60});
  CHECK(track.knot_spacing() == dt);
  // the consistency check of any user trajectory passes on the smoothed one
  const auto check = gyro::check_base_trajectory(track, kEarth, 0, t_end);
  INFO(check.message());
  CHECK(check.ok());

  // Tolerance on the heading error, from the fix rate and the noise (track.hpp): the smoothed velocity has a noise of
  // σ_v = σ √(Δt/(12 τ³)) = 0.087 m/s per component, and at the ramps' ends (jumps of the acceleration a, at most
  // 12 m/s × 20°/120 s = 0.035 m/s²) a bias of at most a ∫ s |K(s)| ds ≈ a τ per end, two ends within reach: 2 a τ.
  // The ideal compass's heading error is δ = atan2(v_N, R U cos φ + v_E), whose gradient in (v_N, v_E) has norm
  // 1/D ≤ 1/(R U cos φ − v): |Δδ| ≤ (5 √2 σ_v + 2 a τ)/(R U cos φ − v_max), 5σ of a 2-D Gaussian, over the track
  // without its first and last 3τ (a smoothing spline's ends are one-sided).
  const double sigma_v = sigma * std::sqrt(dt / (12 * tau * tau * tau));
  const double a_max = 12 * deg(20) / 120;
  const double D = kEarth.radius * kEarth.rotation_rate * std::cos(deg(60.5)) - 12;  // the route stays below 60.5° N
  const double tolerance = (5 * std::sqrt(2.0) * sigma_v + 2 * a_max * tau) / D;
  gyro::HorizonCompassParameters p;
  const gyro::HorizonCompass<double, gyro::CommandedRoute<double>> analytic(p, route);
  const gyro::HorizonCompass<double, gyro::SmoothedTrack<double>> replay(p, track);
  std::vector<double> e_analytic, e_replay, tilt_replay;
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = 1e-11;
  opt.dt_out = dt;
  gyro::integrate_horizon(analytic, 0, analytic.ideal_start(0), t_end, [&](double t, const auto& x) {
    e_analytic.push_back(gyro::heading_observables(kEarth, analytic.base().sample(t), x, 0.0).error);
  }, opt);
  gyro::integrate_horizon(replay, 0, replay.ideal_start(0), t_end, [&](double t, const auto& x) {
    const auto b = replay.base().sample(t);
    e_replay.push_back(gyro::heading_observables(kEarth, b, x, 0.0).error);
    const auto o = gyro::horizon_observables(b, x);
    tilt_replay.push_back(std::hypot(o.tilt_n, o.tilt_e));
  }, opt);
  REQUIRE(e_analytic.size() == e_replay.size());
  double worst = 0, swing = 0;
  for (std::size_t i = 3; i + 3 < e_replay.size(); ++i) {
    worst = std::max(worst, std::abs(e_replay[i] - e_analytic[i]));
    swing = std::max(swing, std::abs(e_analytic[i] - e_analytic[3]));
  }
  INFO("worst " << worst << " rad, tolerance " << tolerance << " rad, swing of the analytic " << swing << " rad");
  CHECK(worst < tolerance);
  CHECK(swing > 2 * tolerance);  // the speed change moves the heading error (0.018 rad) well beyond the tolerance
  // The smoothed speed and course against the log's RMC values (the route's, to 0.01 kn and 0.01°): their rms is
  // the noise σ_v of the along-track velocity and σ_v/v across it (rms over the run: σ_v √(mean 1/v²) with half the
  // run at 8 m/s and half at 12), to within the kinks' bias (~a τ/3 over ~2τ at each of 10 ramp ends: 0.03 m/s in
  // rms) and the rms's own sampling error (~180 independent values over 3600 s / 2τ: 5 %). So [0.7, 1.3] times the
  // prediction checks the noise formula the tolerances rest on. HDT carries the route's course: the same rms.
  const auto agree = gyro::compare_with_log(track, kEarth, r.fixes, 3 * tau);
  const double cog_predicted = sigma_v * std::sqrt(0.5 / 64 + 0.5 / 144);
  INFO("sog rms " << agree.sog_rms << " (sigma_v " << sigma_v << "), cog rms " << agree.cog_rms << " (predicted "
                  << cog_predicted << ")");
  CHECK(agree.sog_count == 355);
  CHECK(agree.sog_rms > 0.7 * sigma_v);
  CHECK(agree.sog_rms < 1.3 * sigma_v);
  CHECK(agree.cog_rms > 0.7 * cog_predicted);
  CHECK(agree.cog_rms < 1.3 * cog_predicted);
  CHECK_THAT(agree.heading_rms, WithinRel(agree.cog_rms, 0.01));  // HDT = the course, rounded alike
  // the replayed compass stays ideal on its smoothed track (DOP853 at rtol 1e-11: 1e-9 rad)
  CHECK(*std::max_element(tilt_replay.begin(), tilt_replay.end()) < 1e-9);
}
