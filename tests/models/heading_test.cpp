#include "gyro/models/heading.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/horizon_observables.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::AnyBaseTrajectory;
using gyro::BaseSample;
using gyro::deg;
using gyro::EarthParameters;
using gyro::GeoPoint;
using gyro::HorizonCompass;
using gyro::HorizonCompassParameters;
using gyro::Route;
using gyro::Vector3;

namespace {

const EarthParameters kEarth{};
constexpr double kPi = std::numbers::pi;

/// The textbook speed error, written out here independently of gyro::speed_error (atan, not atan2: valid while
/// R U cos φ + v sin C > 0, which holds for every case it is used on).
double textbook_speed_error(double lat, double v, double course) {
  const double RU = kEarth.radius * kEarth.rotation_rate;
  return std::atan(v * std::cos(course) / (RU * std::cos(lat) + v * std::sin(course)));
}

/// Local north, east at r1 and the course over ground, computed here by hand (not with the header's helpers).
struct Local {
  Vector3<double> n, e;
};
Local local(const Vector3<double>& r1) {
  const Vector3<double> e = Vector3<double>(-r1.y(), r1.x(), 0).normalized();
  return {r1.cross(e), e};
}
double course_of(const BaseSample<double>& b) {
  const Vector3<double> w = b.v1 - kEarth.rotation_rate * Vector3<double>(-b.r1.y(), b.r1.x(), 0);
  const Local l = local(b.r1);
  return std::atan2(w.dot(l.e), w.dot(l.n));
}

/// The exact ideal compass over b: H = a m R r1 × ṙ1 (1.5), Ḣ = a m R r1 × r̈1.
Vector3<double> ideal_H(const BaseSample<double>& b) { return HorizonCompassParameters{}.amR() * b.r1.cross(b.v1); }
Vector3<double> ideal_H_dot(const BaseSample<double>& b) {
  return HorizonCompassParameters{}.amR() * b.r1.cross(b.a1);
}

}  // namespace

TEST_CASE("angle wraps: [0, 360) and (-180, 180], radians alike, with the boundaries on the right side",
          "[models][heading]") {
  CHECK(gyro::wrap_360(360) == 0);
  CHECK(gyro::wrap_360(0) == 0);
  CHECK(gyro::wrap_360(-90) == 270);
  CHECK(gyro::wrap_360(725) == 5);
  CHECK(gyro::wrap_360(-1e-20) == 0);  // 360 - 1e-20 rounds to 360, which is not in [0, 360)
  CHECK(gyro::wrap_360(-720) == 0);
  CHECK(gyro::wrap_180(180) == 180);
  CHECK(gyro::wrap_180(-180) == 180);
  CHECK(gyro::wrap_180(190) == -170);
  CHECK(gyro::wrap_180(-190) == 170);
  CHECK(gyro::wrap_180(540) == 180);
  CHECK(gyro::wrap_two_pi(-1e-20) == 0);
  CHECK(gyro::wrap_two_pi(2 * kPi) == 0);
  CHECK_THAT(gyro::wrap_two_pi(-kPi / 2), WithinAbs(3 * kPi / 2, 1e-15));
  CHECK(gyro::wrap_pi(-kPi) == kPi);
  CHECK(gyro::wrap_pi(kPi) == kPi);
  CHECK_THAT(gyro::wrap_pi(3 * kPi / 2), WithinAbs(-kPi / 2, 1e-15));
  CHECK(gyro::heading_deg(2 * kPi - 1e-17) == 0);  // converted then wrapped: never 360
  CHECK(gyro::heading_deg(-1e-13) == 0);            // round-off west of north reads north, not 359.99999999999
  CHECK(gyro::heading_deg(1e-13) == Approx(1e-13 * 180 / kPi).epsilon(1e-12));
  CHECK(gyro::heading_deg(-deg(1e-8)) == Approx(360 - 1e-8).epsilon(1e-15));  // beyond the snap: kept
  CHECK(gyro::heading_deg(-deg(10)) == Approx(350).epsilon(1e-15));
  CHECK(gyro::signed_deg(kPi) == 180);
  CHECK(gyro::signed_deg(-kPi) == 180);
}

TEST_CASE("indicated heading and heading error from a north axis turned by a known angle", "[models][heading]") {
  // The definitions on a constructed axis: H along cos(b) n + sin(b) e is the north axis turned b clockwise
  // (east) of true north; a ship heading C then reads C - b, and the error is -b. Near 0/360 the heading wraps
  // and the error does not.
  const auto b = gyro::at_rest<double>(kEarth, {deg(50), deg(10)}).sample(1234.5);
  const Local l = local(b.r1);
  struct Case {
    double axis_deg, heading_deg, indicated_deg, error_deg;
  };
  for (const Case c : {Case{10, 5, 355, -10}, Case{-10, 355, 5, 10}, Case{0, 0, 0, 0}, Case{3, 180, 177, -3},
                       Case{-179, 2, 181, 179}}) {
    CAPTURE(c.axis_deg, c.heading_deg);
    const Vector3<double> H = std::cos(deg(c.axis_deg)) * l.n + std::sin(deg(c.axis_deg)) * l.e + 0.3 * b.r1;
    const auto o = gyro::heading_observables_from<double>(kEarth, b, H, deg(c.heading_deg));
    CHECK_THAT(gyro::heading_deg(o.indicated), WithinAbs(c.indicated_deg, 1e-12));
    CHECK_THAT(gyro::heading_deg(o.true_heading), WithinAbs(c.heading_deg, 1e-12));
    CHECK_THAT(gyro::signed_deg(o.error), WithinAbs(c.error_deg, 1e-12));
    CHECK_THAT(gyro::signed_deg(o.compass_north_azimuth), WithinAbs(c.axis_deg, 1e-12));
    CHECK(o.speed_error == 0);  // at rest
  }
}

TEST_CASE("the exact ideal compass's heading error is the closed-form speed error at any speed, course, latitude",
          "[models][heading]") {
  // H = a m R r1 × ṙ1 exactly (no integration), so the only difference is round-off: the course comes from
  // ṙ1 - U ẑ×r1, a cancellation that loses a factor R U/v <= ~500 here (v >= 1 m/s), ~1e-13 rad at most.
  double worst = 0;
  for (const double lat_deg : {-70.0, -30.0, 0.0, 45.0, 60.0, 80.0})
    for (const double v : {1.0, 10.0, 30.0})
      for (const double c_deg : {0.0, 30.0, 90.0, 135.0, 180.0, 250.0, 315.0, 359.5}) {
        CAPTURE(lat_deg, v, c_deg);
        const auto traj = gyro::straight_run<double>(kEarth, {deg(lat_deg), deg(20)}, deg(c_deg), v);
        const auto b = traj.sample(600);
        const double lat = traj.position(600).latitude;
        const auto o = gyro::heading_observables_from<double>(kEarth, b, ideal_H(b), 0.0);
        const double expected = textbook_speed_error(lat, v, deg(c_deg));
        CHECK_THAT(o.error, WithinAbs(expected, 1e-12));
        CHECK_THAT(o.speed_error, WithinAbs(expected, 1e-12));
        CHECK_THAT(gyro::wrap_pi(o.true_heading - deg(c_deg)), WithinAbs(0, 1e-12));  // a rhumb line holds C
        CHECK_THAT(o.compass_north_azimuth, WithinAbs(-expected, 1e-12));
        worst = std::max(worst, std::abs(o.error - expected));
      }
  INFO("worst |heading error - speed error| of the exact ideal compass: " << worst << " rad");
  CHECK(worst < 1e-12);
}

TEST_CASE("sign conventions: northerly courses read high, southerly low, east and west true", "[models][heading]") {
  // 60 N, 10 m/s: δ = atan(10 / (R U cos 60°)) = 2.465° (R U cos 60° = 232.3 m/s).
  const GeoPoint at{deg(60), 0};
  const auto read = [&](double course_deg) {
    const auto b = gyro::straight_run<double>(kEarth, at, deg(course_deg), 10).sample(0);
    return gyro::heading_observables_from<double>(kEarth, b, ideal_H(b), 0.0);
  };
  const double delta = std::atan(10 / (kEarth.radius * kEarth.rotation_rate * 0.5));
  REQUIRE_THAT(gyro::signed_deg(delta), WithinAbs(2.465, 5e-4));
  const auto north = read(0), south = read(180), east = read(90), west = read(270);
  CHECK(north.compass_north_azimuth < 0);  // the north axis lies west of true north
  CHECK_THAT(north.error, WithinAbs(delta, 1e-13));
  CHECK_THAT(gyro::heading_deg(north.indicated), WithinAbs(gyro::signed_deg(delta), 1e-11));
  CHECK_THAT(south.error, WithinAbs(-delta, 1e-13));
  CHECK_THAT(gyro::heading_deg(south.indicated), WithinAbs(180 - gyro::signed_deg(delta), 1e-11));
  CHECK_THAT(east.error, WithinAbs(0, 1e-13));
  CHECK_THAT(west.error, WithinAbs(0, 1e-13));
  // just west of north: the true heading 359.5°, the indicated one wraps past 0 to ~2°, the error stays ~+2.47°
  const auto nw = read(359.5);
  CHECK(gyro::heading_deg(nw.indicated) < 3);
  CHECK_THAT(gyro::signed_deg(nw.error), WithinAbs(gyro::signed_deg(textbook_speed_error(deg(60), 10, deg(359.5))), 1e-10));
  // a ship at rest: the heading given, no error
  const auto rest_b = gyro::at_rest<double>(kEarth, at).sample(100);
  const auto rest = gyro::heading_observables_from<double>(kEarth, rest_b, ideal_H(rest_b), deg(42));
  CHECK_THAT(gyro::heading_deg(rest.true_heading), WithinAbs(42, 1e-12));
  CHECK_THAT(rest.error, WithinAbs(0, 1e-15));
  CHECK(rest.speed_error == 0);
}

TEST_CASE("speed error beyond the textbook formula's range: v > R U cos(latitude) heading west", "[models][heading]") {
  // At 89° R U cos φ = 8.1 m/s; at 10 m/s due west ṙ1 points west, the ideal north axis points south: the
  // error is 180°, which atan2 gives and the textbook atan (denominator < 0) would not.
  const auto b = gyro::straight_run<double>(kEarth, {deg(89), 0}, deg(270), 10).sample(0);
  const auto o = gyro::heading_observables_from<double>(kEarth, b, ideal_H(b), 0.0);
  CHECK_THAT(std::abs(gyro::signed_deg(o.error)), WithinAbs(180, 1e-9));
  CHECK_THAT(gyro::wrap_pi(o.error - o.speed_error), WithinAbs(0, 1e-12));
}

TEST_CASE("speed_error rejects bad input by name", "[models][heading]") {
  CHECK_THROWS_WITH(gyro::speed_error(kEarth, deg(90), 1.0, 0.0), Contains("latitude: expected |latitude| < pi/2"));
  CHECK_THROWS_WITH(gyro::speed_error(kEarth, 0.5, -1.0, 0.0), Contains("speed: expected a finite value >= 0, got -1"));
  CHECK_THROWS_WITH(gyro::speed_error(kEarth, 0.5, 1.0, std::nan("")), Contains("course: expected a finite value"));
}

TEST_CASE("the integrated ideal compass's heading error equals the speed error to 1e-9 rad on manoeuvres",
          "[models][heading]") {
  // The ideal compass follows the absolute velocity exactly: H stays a m R r1 × ṙ1, so its heading error is δ of
  // the current latitude, speed and course, exactly, and what is measured is DOP853's error in the direction of H.
  // That error is the one the ideal-property test bounds (tests/models/horizon_compass_test.cpp: tilt and
  // azimuth error <= 1e-9 rad over a day at rtol 1e-12); the closed form itself is exact on the sphere (round-off
  // ~1e-15, previous case). Measured over these 6 h runs: <= 2.4e-12 rad (the turn); 1e-9 rad is the bound,
  // kept as the integration's acceptance bound, and a wrong sign or a dropped term (~1e-2 rad here) cannot pass.
  const GeoPoint start{deg(57.7), deg(11.9)};
  struct Case {
    const char* name;
    AnyBaseTrajectory<double> base;
  };
  const Case cases[] = {
      {"rhumb 10 m/s NE", gyro::straight_run<double>(kEarth, start, deg(45), 10)},
      {"rhumb 25 m/s S from 30 S", gyro::straight_run<double>(kEarth, {deg(-30), 0}, deg(190), 25)},
      {"great circle 15 m/s", gyro::straight_run<double>(kEarth, {deg(70), 0}, deg(300), 15, Route::great_circle)},
      {"speed change 5 -> 15 m/s north", gyro::speed_change<double>(kEarth, start, deg(0), 5, 15, 3600, 600)},
      {"turn 120° to starboard", gyro::turn<double>(kEarth, {deg(10), 0}, deg(350), 10, 3600, deg(120), deg(1))},
      {"circulation to port", gyro::circulation<double>(kEarth, {deg(45), 0}, deg(0), 8, -deg(0.5))},
  };
  for (const auto& c : cases) {
    const HorizonCompass<double> compass(HorizonCompassParameters{}, c.base);
    gyro::HorizonIntegrationOptions opt;
    opt.rtol = 1e-12;
    opt.dt_out = 300;
    double worst = 0, largest = 0;
    long n = 0;
    gyro::integrate_horizon(
        compass, 0, compass.ideal_start(0), 6 * 3600,
        [&](double t, const auto& x) {
          const auto b = compass.base().sample(t);
          const auto o = gyro::heading_observables(kEarth, b, x, 0.0);
          const double lat = std::asin(b.r1.z());
          const Vector3<double> vg = gyro::ground_velocity(kEarth, b);
          // the course and latitude by hand (course_of), the speed error by the textbook formula
          const double expected = textbook_speed_error(lat, vg.norm(), course_of(b));
          worst = std::max(worst, std::abs(o.error - expected));
          largest = std::max(largest, std::abs(expected));
          ++n;
        },
        opt);
    INFO(c.name << ": " << n << " outputs, max |heading error - speed error| = " << worst << " rad, max |speed error| = "
                << largest << " rad");
    CHECK(worst < 1e-9);
    CHECK(largest > 1e-3);  // the comparison is not between two zeros
  }
}

TEST_CASE("the rate of turn of the indicated heading is the derivative of the indicated heading",
          "[models][heading]") {
  // Analytic (r̈1, Ḣ) against a central difference of the indicated heading on the exact ideal compass. The
  // difference's error is h²/6 |ψ⃛| + round-off/h: in a 1°/s turn ψ⃛ is at most ω² |Ċ| plus δ's share,
  // ~3e-4 · 1.8e-2 ~ 6e-6 rad/s³, so h = 0.05 s gives ~2.5e-9 rad/s and round-off (1e-15 rad)/h ~ 2e-14; the
  // samples stay clear of the turn's ends (where r̈1 jumps). 1e-8 rad/s against rates up to 1.8e-2 rad/s.
  const double h = 0.05;
  const auto check_traj = [&](const auto& traj, double t0, double t1, double sign) {
    double worst = 0, mean = 0;
    const int n = 40;
    for (int i = 0; i < n; ++i) {
      const double t = t0 + (t1 - t0) * (i + 0.5) / n;
      const auto psi = [&](double s) {
        const auto b = traj.sample(s);
        return gyro::heading_observables_from<double>(kEarth, b, ideal_H(b), 0.0).indicated;
      };
      const double fd = gyro::wrap_pi(psi(t + h) - psi(t - h)) / (2 * h);
      const auto b = traj.sample(t);
      const double rate = gyro::indicated_heading_rate<double>(kEarth, b, ideal_H(b), ideal_H_dot(b));
      worst = std::max(worst, std::abs(rate - fd));
      mean += rate / n;
    }
    INFO("max |rate - central difference| = " << worst << " rad/s, mean rate " << mean << " rad/s");
    CHECK(worst < 1e-8);
    CHECK(sign * mean > 0);
  };
  SECTION("a turn to starboard: positive") {
    check_traj(gyro::turn<double>(kEarth, {deg(60), 0}, deg(0), 10, 100, deg(90), deg(1)), 101, 189, +1);
  }
  SECTION("a turn to port: negative (minus to port)") {
    check_traj(gyro::turn<double>(kEarth, {deg(-40), 0}, deg(30), 12, 100, -deg(90), deg(1)), 101, 189, -1);
  }
  SECTION("a great circle: the course turns by meridian convergence alone") {
    // at 70 N heading 60°, Ċ = v sin C tan φ / R > 0 (Clairaut)
    check_traj(gyro::straight_run<double>(kEarth, {deg(70), 0}, deg(60), 15, Route::great_circle), 0, 3600, +1);
  }
  SECTION("a speed change on a meridian: the indicated heading turns with δ (C stays 0)") {
    // δ grows with the speed on a northerly course: the compass reads higher and higher, ψ_i turns to starboard
    check_traj(gyro::speed_change<double>(kEarth, {deg(30), 0}, 0, 5, 15, 100, 600), 101, 699, +1);
  }
}

TEST_CASE("azimuth_error stays measured from v1: 0 for the ideal compass while its heading error is δ",
          "[models][heading]") {
  const auto b = gyro::straight_run<double>(kEarth, {deg(60), 0}, 0, 10).sample(0);
  const Eigen::Matrix<double, 6, 1> x = (Eigen::Matrix<double, 6, 1>() << ideal_H(b), b.r1).finished();
  CHECK_THAT(gyro::horizon_observables(b, x).azimuth_error, WithinAbs(0, 1e-15));
  CHECK(gyro::heading_observables(kEarth, b, x, 0.0).error > 0.04);
}
