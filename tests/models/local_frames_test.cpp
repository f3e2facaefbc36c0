#include "gyro/models/local_frames.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "support/matchers.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::BaseSample;
using gyro::deg;
using gyro::EarthParameters;
using gyro::GeoPoint;
using gyro::Matrix3;
using gyro::Route;
using gyro::Vector3;
using gyro::testing::IsApprox;
using V3 = Vector3<double>;

namespace {

const EarthParameters kEarth{};
const double kR = kEarth.radius, kU = kEarth.rotation_rate;

/// The textbook Earth-fixed NED axes at (φ, λ) (the rows of the ECEF-to-NED matrix), written out independently.
Matrix3<double> textbook_ned(double lat, double lon) {
  const double sp = std::sin(lat), cp = std::cos(lat), sl = std::sin(lon), cl = std::cos(lon);
  Matrix3<double> m;
  m << -sp * cl, -sl, -cp * cl,  //
      -sp * sl, cl, -cp * sl,    //
      cp, 0, -sp;
  return m;
}

/// Max-abs comparison of two base samples, each vector against its own scale (rtol relative to |v1|, |a1|).
void check_same_sample(const BaseSample<double>& a, const BaseSample<double>& b, double rtol) {
  CHECK_THAT(a.r1, IsApprox(b.r1, rtol));
  CHECK_THAT(a.v1, IsApprox(b.v1, rtol * b.v1.norm()));
  CHECK_THAT(a.a1, IsApprox(b.a1, rtol * b.a1.norm()));
}

/// NED velocity (v_N, v_E) of a base sample, by hand: R (ṙ1 − U ẑ × r1) on the textbook axes at r1's position.
V3 ned_velocity(const BaseSample<double>& b, double t) {
  const V3 w = kR * (b.v1 - kU * V3(-b.r1.y(), b.r1.x(), 0));
  const double Lam = std::atan2(b.r1.y(), b.r1.x());  // inertial longitude; NED axes are those at λ = Λ - U t,
  const Matrix3<double> ned = textbook_ned(std::asin(b.r1.z()), Lam);  // turned by U t: the same at Λ
  (void)t;
  return ned.transpose() * w;
}

}  // namespace

TEST_CASE("NED and ENU axes: the textbook matrices, orthonormal and right-handed, round trips", "[models][frames]") {
  for (const double lat_deg : {-80.0, -30.0, 0.0, 45.0, 89.0})
    for (const double lon_deg : {-170.0, 0.0, 33.0, 120.0}) {
      CAPTURE(lat_deg, lon_deg);
      const GeoPoint p{deg(lat_deg), deg(lon_deg)};
      const V3 q = gyro::earth_fixed_vertical(p);
      const Matrix3<double> ned = gyro::ned_axes(q), enu = gyro::enu_axes(q);
      // round-off of a few flops on unit vectors
      CHECK_THAT(ned, IsApprox(textbook_ned(p.latitude, p.longitude), 1e-15));
      CHECK_THAT(Matrix3<double>(ned.transpose() * ned), IsApprox(Matrix3<double>::Identity(), 1e-15));
      CHECK_THAT(ned.determinant(), WithinAbs(1, 1e-15));
      CHECK_THAT(enu.determinant(), WithinAbs(1, 1e-15));
      CHECK_THAT(V3(ned.col(2)), IsApprox(V3(-q), 0));
      const V3 v(3.5, -1.25, 0.5);
      CHECK_THAT(gyro::from_ned(q, gyro::to_ned(q, v)), IsApprox(v, 1e-15));
      CHECK_THAT(gyro::from_enu(q, gyro::to_enu(q, v)), IsApprox(v, 1e-15));
      CHECK_THAT(gyro::to_enu(q, v), IsApprox(gyro::ned_to_enu(gyro::to_ned(q, v)), 1e-15));
      CHECK_THAT(gyro::enu_to_ned(gyro::ned_to_enu(v)), IsApprox(v, 0));
      const GeoPoint back = gyro::geo_point(q);
      CHECK_THAT(back.latitude, WithinAbs(p.latitude, 1e-15));
      CHECK_THAT(std::remainder(back.longitude - p.longitude, 2 * std::numbers::pi), WithinAbs(0, 1e-15));
    }
  // at (0, 0): north = z, east = y, down = -x
  const Matrix3<double> ned0 = gyro::ned_axes(V3(1, 0, 0));
  CHECK_THAT(V3(ned0.col(0)), IsApprox(V3(0, 0, 1), 0));
  CHECK_THAT(V3(ned0.col(1)), IsApprox(V3(0, 1, 0), 0));
}

TEST_CASE("inertial and Earth-fixed: Rz(U t), NED axes turning with the Earth, positions of the trajectories",
          "[models][frames]") {
  const GeoPoint p{deg(57.7), deg(11.9)};
  const double t = 5000;
  const V3 v(1, -2, 3);
  CHECK_THAT(gyro::inertial_to_earth(kEarth, t, gyro::earth_to_inertial(kEarth, t, v)), IsApprox(v, 1e-15));
  // a base at rest: r1 is q turned by U t, its inertial NED axes are the Earth-fixed ones turned
  const BaseSample<double> b = gyro::at_rest<double>(kEarth, p).sample(t);
  CHECK_THAT(gyro::earth_to_inertial(kEarth, t, gyro::earth_fixed_vertical(p)), IsApprox(b.r1, 1e-15));
  CHECK_THAT(gyro::ned_axes_inertial(kEarth, t, p), IsApprox(gyro::ned_axes(b.r1), 1e-15));
  // a ship's position from its inertial r1
  const auto ship = gyro::straight_run<double>(kEarth, p, deg(30), 12);
  const GeoPoint here = gyro::geo_point_at(kEarth, t, ship.sample(t).r1), expected = ship.position(t);
  CHECK_THAT(here.latitude, WithinAbs(expected.latitude, 1e-14));
  CHECK_THAT(here.longitude, WithinAbs(expected.longitude, 1e-14));
}

TEST_CASE("FRD body axes from heading, pitch and roll", "[models][frames]") {
  using gyro::frd_to_ned;
  // heading 0: forward north, right east, down down
  CHECK_THAT(frd_to_ned(0.0), IsApprox(Matrix3<double>::Identity(), 0));
  // heading 90°: forward east, right south
  const Matrix3<double> east = frd_to_ned(deg(90));
  CHECK_THAT(V3(east.col(0)), IsApprox(V3(0, 1, 0), 1e-16));
  CHECK_THAT(V3(east.col(1)), IsApprox(V3(-1, 0, 0), 1e-16));
  // nose up: forward rises (negative down component); starboard down: the right axis dips (positive down)
  CHECK(frd_to_ned(deg(40), deg(10), 0.0)(2, 0) < 0);
  CHECK_THAT(frd_to_ned(deg(40), deg(10), 0.0)(2, 0), WithinAbs(-std::sin(deg(10)), 1e-16));
  CHECK_THAT(frd_to_ned(deg(40), 0.0, deg(10))(2, 1), WithinAbs(std::sin(deg(10)), 1e-16));
  const Matrix3<double> m = frd_to_ned(deg(200), deg(-5), deg(7));
  CHECK_THAT(Matrix3<double>(m.transpose() * m), IsApprox(Matrix3<double>::Identity(), 1e-15));
  CHECK_THAT(m.determinant(), WithinAbs(1, 1e-15));
  // inertial FRD axes at a ship's r1 and the heading read back from the forward axis
  const V3 r1 = gyro::straight_run<double>(kEarth, {deg(-33), deg(151)}, deg(250), 8).sample(100).r1;
  for (const double h_deg : {0.0, 45.0, 179.0, -179.0, -90.0}) {
    const Matrix3<double> frd = gyro::frd_axes(r1, deg(h_deg), deg(3), deg(-4));
    CHECK_THAT(gyro::heading_of(r1, V3(frd.col(0))), WithinAbs(deg(h_deg), 1e-15));
    CHECK_THAT(gyro::to_ned(r1, V3(frd.col(0))), IsApprox(V3(frd_to_ned(deg(h_deg), deg(3), deg(-4)).col(0)), 1e-15));
  }
}

TEST_CASE("base_sample_from_ned reproduces ShipTrajectory's closed forms", "[models][frames]") {
  // The ship's own r1, ṙ1, r̈1 against the helper fed with its position and NED velocity and rate, each computed
  // here from the route's definition (not from base_sample_from_ned's formulas). Both sides are closed forms
  // evaluated in double; the worst cancellation is in q̈ (~V²/R² against U² terms) and tan φ at 80° (5.7):
  // a relative 1e-11 of |ṙ1|, |r̈1| is ~1e5 ulps, while a dropped transport term is ~1e-3 of |r̈1| at 20 m/s.
  constexpr double kTol = 1e-11;
  SECTION("rhumb line: constant NED velocity V (cos C, sin C, 0), zero rate") {
    for (const double lat_deg : {-60.0, 0.0, 45.0, 80.0})
      for (const double c_deg : {0.0, 30.0, 90.0, 200.0, 315.0}) {
        CAPTURE(lat_deg, c_deg);
        const double V = 20, C = deg(c_deg);
        const auto ship = gyro::straight_run<double>(kEarth, {deg(lat_deg), deg(40)}, C, V);
        for (const double t : {0.0, 1800.0, 7200.0})
          check_same_sample(gyro::base_sample_from_ned(kEarth, t, ship.position(t), V3(V * std::cos(C), V * std::sin(C), 0),
                                                       V3::Zero()),
                            ship.sample(t), kTol);
      }
  }
  SECTION("speed change on a rhumb line: V(t) and V'(t) of the cosine ramp") {
    const double V0 = 4, V1 = 14, ts = 600, tau = 900, C = deg(120);
    const auto ship = gyro::speed_change<double>(kEarth, {deg(50), deg(-5)}, C, V0, V1, ts, tau);
    for (const double t : {300.0, 700.0, 1050.0, 1400.0, 3000.0}) {
      const double x = std::clamp((t - ts) / tau, 0.0, 1.0), pi = std::numbers::pi;
      const double V = V0 + (V1 - V0) * (1 - std::cos(pi * x)) / 2;
      const double Vd = (x > 0 && x < 1) ? (V1 - V0) * pi * std::sin(pi * x) / (2 * tau) : 0;
      check_same_sample(gyro::base_sample_from_ned(kEarth, t, ship.position(t), V3(V * std::cos(C), V * std::sin(C), 0),
                                                   V3(Vd * std::cos(C), Vd * std::sin(C), 0)),
                        ship.sample(t), kTol);
    }
  }
  SECTION("great circle and small circle: the course turns at dC/dt = kappa V + V sin C tan(lat) / R") {
    // Clairaut (geodesic, kappa = 0) and a circulation (kappa V = the turn rate): a_NED = V dC/dt (-sin C, cos C)
    struct Case {
      const char* name;
      gyro::ShipTrajectory<double> ship;
      double turn_rate;
    };
    const Case cases[] = {
        {"great circle", gyro::straight_run<double>(kEarth, {deg(60), 0}, deg(70), 15, Route::great_circle), 0},
        {"circulation", gyro::circulation<double>(kEarth, {deg(-20), deg(100)}, deg(10), 8, deg(0.3)), deg(0.3)},
    };
    for (const auto& c : cases)
      for (const double t : {0.0, 500.0, 4000.0}) {
        CAPTURE(c.name, t);
        const BaseSample<double> b = c.ship.sample(t);
        const V3 vn = ned_velocity(b, t);
        const double V = std::hypot(vn.x(), vn.y()), C = std::atan2(vn.y(), vn.x());
        const GeoPoint where = c.ship.position(t);
        const double Cd = c.turn_rate + V * std::sin(C) * std::tan(where.latitude) / kR;
        check_same_sample(gyro::base_sample_from_ned(kEarth, t, where, V3(vn.x(), vn.y(), 0),
                                                     V3(-V * Cd * std::sin(C), V * Cd * std::cos(C), 0)),
                          b, kTol);
      }
  }
  SECTION("at rest") {
    const GeoPoint p{deg(10), deg(20)};
    check_same_sample(gyro::base_sample_from_ned(kEarth, 999.0, p, V3::Zero(), V3::Zero()),
                      gyro::at_rest<double>(kEarth, p).sample(999), 1e-15);
  }
}

TEST_CASE("base_sample_from_ned rejects bad input by name", "[models][frames]") {
  const GeoPoint p{deg(10), 0};
  CHECK_THROWS_WITH(gyro::base_sample_from_ned(kEarth, 0.0, p, V3(1, 0, 0.5), V3::Zero()),
                    Contains("NED velocity down: expected 0 within 1e-6 m/s (the base moves on the sphere), got 0.5"));
  CHECK_THROWS_WITH(gyro::base_sample_from_ned(kEarth, 0.0, p, V3(1, 0, 0), V3(0, 0, -9.81)),
                    Contains("NED acceleration down: expected 0 within 1e-6 m/s^2"));
  CHECK_THROWS_WITH(gyro::base_sample_from_ned(kEarth, 0.0, {deg(90), 0}, V3::Zero(), V3::Zero()),
                    Contains("latitude: expected |latitude| < pi/2"));
  CHECK_THROWS_WITH(gyro::base_sample_from_ned(kEarth, 0.0, p, V3(std::nan(""), 0, 0), V3::Zero()),
                    Contains("NED velocity: expected a finite value, got nan"));
}

namespace {

/// A user's trajectory built with base_sample_from_ned (latitude and longitude by hand), optionally with one
/// of the issue's unit slips in its Earth-relative velocity and acceleration parts.
struct UserTrack {
  using Scalar = double;
  enum class Slip { none, speed_as_rate, tangent_over_R, no_coriolis, radius_vector };
  Slip slip = Slip::none;
  double lat0 = deg(57.7), lon0 = deg(11.9), V = 10, C = deg(45);

  BaseSample<double> sample(double t) const {
    // latitude and longitude at constant rates: vN = R φ̇, vE = R cos φ λ̇, and their derivatives 0, −R sin φ φ̇ λ̇
    const double phid = V * std::cos(C) / kR, lamd = V * std::sin(C) / (kR * std::cos(lat0));
    const double lat = lat0 + phid * t, lon = lon0 + lamd * t;
    BaseSample<double> b =
        gyro::base_sample_from_ned(kEarth, t, {lat, lon}, V3(kR * phid, kR * std::cos(lat) * lamd, 0),
                                   V3(0, -kR * std::sin(lat) * phid * lamd, 0));
    const V3 zr = V3(-b.r1.y(), b.r1.x(), 0);
    const auto earth_part = [&](const V3& w) { return V3(2 * kU * V3(-w.y(), w.x(), 0) + kU * kU * V3(-zr.y(), zr.x(), 0)); };
    const V3 w = b.v1 - kU * zr;  // V/R along the track
    const V3 a_rel = b.a1 - earth_part(w);
    switch (slip) {
      case Slip::speed_as_rate:  // ṙ1 ~ V instead of V/R (the Coriolis term made from that ṙ1)
        b.v1 = kU * zr + kR * w;
        b.a1 = earth_part(kR * w) + kR * a_rel;
        break;
      case Slip::tangent_over_R:  // V/R times a tangent of norm 1/R
        b.v1 = kU * zr + w / kR;
        b.a1 = earth_part(w / kR) + a_rel / kR;
        break;
      case Slip::no_coriolis:  // r̈1 without 2U ẑ × ṙ1
        b.a1 -= 2 * kU * V3(-w.y(), w.x(), 0);
        break;
      case Slip::radius_vector:  // r1 in metres
        b.r1 *= kR;
        break;
      case Slip::none:
        break;
    }
    return b;
  }
};

}  // namespace

TEST_CASE("check_base_trajectory: the built-in trajectories and a user's NED track are consistent", "[models][frames]") {
  const GeoPoint start{deg(60), deg(5)};
  CHECK(gyro::check_base_trajectory(gyro::at_rest<double>(kEarth, {deg(89), 0}), kEarth, 0, 86400).ok());
  CHECK(gyro::check_base_trajectory(gyro::straight_run<double>(kEarth, start, deg(45), 15), kEarth, 0, 86400).ok());
  // a turn at 1°/s: its breakpoints are stepped around (a difference across the jump of r̈1 would fail)
  const auto turn = gyro::turn<double>(kEarth, start, 0, 10, 1000, deg(120), deg(1));
  const auto c = gyro::check_base_trajectory(turn, kEarth, 900, 1200, {.samples = 3001});
  INFO(c.message());
  CHECK(c.ok());
  CHECK(gyro::check_base_trajectory(gyro::circulation<double>(kEarth, start, 0, 10, deg(1)), kEarth, 0, 3600).ok());
  CHECK(gyro::check_base_trajectory(UserTrack{}, kEarth, 0, 7200).ok());
  CHECK_NOTHROW(gyro::require_consistent_base_trajectory(UserTrack{}, kEarth, 0, 7200));
}

TEST_CASE("check_base_trajectory names the issue's unit slips, what is wrong and when", "[models][frames]") {
  using Slip = UserTrack::Slip;
  SECTION("a speed given as an angular rate: v1 ~ V instead of V/R") {
    const auto c = gyro::check_base_trajectory(UserTrack{Slip::speed_as_rate}, kEarth, 0, 600);
    INFO(c.message());
    REQUIRE_FALSE(c.ok());
    CHECK_THAT(c.message(), Contains("v1 disagrees with the central difference of r1 (relative) at t = 0.01 s"));
    CHECK_THAT(c.message(), Contains("the Earth-relative part of v1 is R = 6.371e+06 times too large: a speed in m/s "
                                     "given where V/R [1/s] is wanted"));
    CHECK_THAT(c.message(), Contains("the ground speed R |v1 - U z x r1| is beyond any vehicle's [m/s] at t = 0.01 s"));
    CHECK_THROWS_AS(gyro::require_consistent_base_trajectory(UserTrack{Slip::speed_as_rate}, kEarth, 0, 600),
                    gyro::InvalidParameter);
    CHECK_THROWS_WITH(gyro::require_consistent_base_trajectory(UserTrack{Slip::speed_as_rate}, kEarth, 0, 600),
                      Contains("base trajectory: expected |r1| = 1, v1 perpendicular to r1, and v1, a1 the derivatives "
                               "of r1, v1 over [0, 600] s, got "));
  }
  SECTION("a tangent of norm 1/R") {
    const auto c = gyro::check_base_trajectory(UserTrack{Slip::tangent_over_R}, kEarth, 0, 600);
    INFO(c.message());
    // r1 is right, so v1 disagrees with it everywhere, and a1 (right for that v1) with v1's differences too
    REQUIRE(c.findings.size() >= 1);
    CHECK(c.findings[0].what == "v1 disagrees with the central difference of r1 (relative)");
    CHECK(c.findings[0].count == c.samples);
    CHECK_THAT(c.message(), Contains("v1 disagrees with the central difference of r1"));
    CHECK_THAT(c.message(), Contains("the Earth-relative part of v1 is 1/R times too small: V/R times a tangent of "
                                     "norm 1/R (the tangent must be a unit vector)"));
  }
  SECTION("r1 in metres") {
    const auto c = gyro::check_base_trajectory(UserTrack{Slip::radius_vector}, kEarth, 0, 600);
    REQUIRE_FALSE(c.ok());
    CHECK_THAT(c.message(), Contains("r1 is not a unit vector (||r1| - 1|) at t = 0.01 s"));
  }
  SECTION("an acceleration without the Coriolis term") {
    const auto c = gyro::check_base_trajectory(UserTrack{Slip::no_coriolis}, kEarth, 0, 600);
    INFO(c.message());
    REQUIRE(c.findings.size() == 1);
    CHECK_THAT(c.message(), Contains("a1 = d2r1/dt2 disagrees with the central difference of v1 (relative) at t = 0.01 s"));
  }
  SECTION("a jump of r̈1 not declared as a breakpoint shows where it is") {
    // the turn's start at t = 1000 s without its breakpoints(): the differences straddling it fail, and only they
    // (the jump of r̈1 is the turn's V ω / R = 2.7e-8 1/s², ten times |r̈1| = U² cos φ before it; the kink of r̈1
    // also costs the difference of r1 h |Δr̈1| / 4 ~ 7e-11 against |ṙ1| = 3.6e-5, just over 1e-6)
    struct Undeclared {
      using Scalar = double;
      gyro::ShipTrajectory<double> turn;
      BaseSample<double> sample(double t) const { return turn.sample(t); }
    };
    const Undeclared u{gyro::turn<double>(kEarth, {deg(60), deg(5)}, 0, 10, 1000, deg(120), deg(1))};
    const auto c = gyro::check_base_trajectory(u, kEarth, 999.5, 1000.5, {.samples = 101});
    INFO(c.message());
    REQUIRE_FALSE(c.ok());
    CHECK(c.findings.back().what == "a1 = d2r1/dt2 disagrees with the central difference of v1 (relative)");
    for (const auto& f : c.findings) {
      CHECK_THAT(f.t_first, WithinAbs(1000, 0.011));
      CHECK(f.count <= 3);
    }
    // declared (the trajectory itself), it passes
    CHECK(gyro::check_base_trajectory(u.turn, kEarth, 999.5, 1000.5, {.samples = 101}).ok());
  }
  SECTION("bad options and spans are named") {
    CHECK_THROWS_WITH(gyro::check_base_trajectory(UserTrack{}, kEarth, 0, 0.01),
                      Contains("t1: expected a time more than 2 h = 0.02 s after t0, got 0.01"));
    CHECK_THROWS_WITH(gyro::check_base_trajectory(UserTrack{}, kEarth, 0, 10, {.samples = 1}),
                      Contains("samples: expected an integer >= 2, got 1"));
  }
}
