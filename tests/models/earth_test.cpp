#include "gyro/models/earth.hpp"

#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <GeographicLib/Rhumb.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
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

namespace {

constexpr double kPi = std::numbers::pi;
const EarthParameters kWgs84 = EarthParameters::wgs84();
const GeographicLib::Ellipsoid& kGeoEllipsoid = GeographicLib::Ellipsoid::WGS84();

/// A ship on a rhumb line from `start` at `speed` [m/s] on `course` [rad], tabulated by CommandedRoute.
gyro::CommandedRoute<double> rhumb_route(const EarthParameters& earth, gyro::GeoPoint start, double speed,
                                         double course, double t_end) {
  return {earth, start, gyro::Helm::steady(speed, course), {}, 60, t_end};
}

}  // namespace

TEST_CASE("the WGS-84 constants are those of the standard, and the sphere stays the default", "[models][earth]") {
  CHECK(kWgs84.radius == 6378137.0);
  CHECK(kWgs84.flattening == 1 / 298.257223563);
  CHECK(kWgs84.rotation_rate == 7.292115e-5);
  CHECK(kWgs84.ellipsoidal());
  const EarthParameters sphere;
  CHECK_FALSE(sphere.ellipsoidal());
  CHECK(sphere.radius == 6.371e6);
  // the sphere's radii and gravity are R and g at every latitude, its tuning g/R exactly as before
  for (const double lat : {-1.2, 0.0, 0.7}) {
    const auto r = sphere.radii(lat);
    CHECK(r.meridian == sphere.radius);
    CHECK(r.normal == sphere.radius);
    CHECK(r.d_meridian == 0);
    CHECK(sphere.normal_gravity(lat) == sphere.gravity);
    CHECK(sphere.schuler_rate_squared_at_sin(std::sin(lat)) == sphere.gravity / sphere.radius);
  }
}

TEST_CASE("the WGS-84 meridian and normal radii equal GeographicLib's, their latitude derivatives its differences",
          "[models][earth]") {
  REQUIRE(kGeoEllipsoid.EquatorialRadius() == kWgs84.radius);
  REQUIRE(kGeoEllipsoid.Flattening() == kWgs84.flattening);
  for (const double lat_deg : {-89.0, -60.0, -30.0, 0.0, 10.0, 45.0, 60.0, 75.0, 89.5}) {
    const double phi = deg(lat_deg);
    const auto r = kWgs84.radii(phi);
    // the same closed forms evaluated two ways: round-off, a few ulps of 6.4e6 m
    CHECK_THAT(r.meridian, WithinRel(kGeoEllipsoid.MeridionalCurvatureRadius(lat_deg), 1e-14));
    CHECK_THAT(r.normal, WithinRel(kGeoEllipsoid.TransverseCurvatureRadius(lat_deg), 1e-14));
    // central differences at h = 1e-4 rad: truncation h²/6 |M'''| ~ 1e-8 × 3 e² a ~ 1e-3 m/rad, round-off
    // eps a / h ~ 1e-5 m/rad; the derivatives are up to 3 e² a ~ 6e4 m/rad
    const double h = 1e-4, hd = h * 180 / kPi;
    const double dM = (kGeoEllipsoid.MeridionalCurvatureRadius(lat_deg + hd) -
                       kGeoEllipsoid.MeridionalCurvatureRadius(lat_deg - hd)) / (2 * h);
    const double dN = (kGeoEllipsoid.TransverseCurvatureRadius(lat_deg + hd) -
                       kGeoEllipsoid.TransverseCurvatureRadius(lat_deg - hd)) / (2 * h);
    CHECK_THAT(r.d_meridian, WithinAbs(dM, 1e-2));
    CHECK_THAT(r.d_normal, WithinAbs(dN, 1e-2));
    // the Schuler radius is the Gaussian mean radius √(M N)
    CHECK_THAT(kWgs84.schuler_radius(phi), WithinRel(std::sqrt(r.meridian * r.normal), 1e-15));
  }
}

TEST_CASE("the WGS-84 normal gravity (Somigliana) equals GeographicLib's and the published equator and pole values",
          "[models][earth]") {
  const GeographicLib::NormalGravity& g = GeographicLib::NormalGravity::WGS84();
  // GeographicLib derives γ from GM, J2 and ω; the standard's γ_e, γ_p are rounded to 1e-10 m/s²: 1e-10 relative
  for (const double lat_deg : {-90.0, -45.0, 0.0, 30.0, 60.0, 90.0})
    CHECK_THAT(kWgs84.normal_gravity(deg(lat_deg)), WithinRel(g.SurfaceGravity(lat_deg), 1e-10));
  CHECK_THAT(kWgs84.normal_gravity(0.0), WithinAbs(9.7803253359, 1e-13));
  CHECK_THAT(kWgs84.normal_gravity(kPi / 2), WithinAbs(9.8321849378, 1e-13));
}

TEST_CASE("a rhumb line steered on WGS-84 (transport rate v_N/M, v_E/(N cos φ)) lands where GeographicLib's does",
          "[models][earth]") {
  // DOP853 at rtol 1e-14 over 2 h of a rhumb line: ~1e-13 rad. GeographicLib's Rhumb is good to ~1e-15 rad.
  // A sphere of radius a misses by 2e-6 rad (north: M(55°) is within 5e-5 of a) to 4e-5 rad (N is 0.2 % above a).
  const GeographicLib::Rhumb& rh = GeographicLib::Rhumb::WGS84();
  const double t = 7200, v = 15;
  for (const double course_deg : {0.0, 30.0, 90.0, 225.0}) {
    const auto route = rhumb_route(kWgs84, {deg(55), deg(10)}, v, deg(course_deg), t);
    const gyro::GeoPoint p = route.position(t);
    double lat2, lon2;
    rh.Direct(55, 10, course_deg, v * t, lat2, lon2);
    CHECK_THAT(p.latitude, WithinAbs(deg(lat2), 1e-12));
    CHECK_THAT(std::remainder(p.longitude - deg(lon2), 2 * kPi), WithinAbs(0, 1e-12));
    EarthParameters sphere_a;  // a sphere of radius a: its rhumb line ends far from the ellipsoid's
    sphere_a.radius = kWgs84.radius;
    const gyro::GeoPoint q = rhumb_route(sphere_a, {deg(55), deg(10)}, v, deg(course_deg), t).position(t);
    CHECK(std::hypot(q.latitude - deg(lat2), std::remainder(q.longitude - deg(lon2), 2 * kPi) * std::cos(deg(55))) > 1e-6);
    // and the base samples are consistent (|r1| = 1, v1, a1 the derivatives of r1, v1)
    const auto c = gyro::check_base_trajectory(route, kWgs84, 0, t);
    CHECK(c.ok());
    INFO(c.message());
  }
}

TEST_CASE("base_sample_from_ned on WGS-84 gives the velocity and acceleration of a steered ship", "[models][earth]") {
  // A ship turning at 0.5°/s while accelerating at 0.05 m/s²: the NED velocity (V cos χ, V sin χ) and its rate
  // (V̇ cos χ − V χ̇ sin χ, V̇ sin χ + V χ̇ cos χ) give the helm's base sample (steered_motion, the same kinematics
  // through φ̈, λ̈): round-off of the two formulas, 1e-12 relative.
  const double V = 8, chi = deg(40), Vd = 0.05, chid = deg(0.5), t = 100;
  const gyro::Helm helm = gyro::Helm::steady(V, chi).command(t, V + 10 * Vd, chi + 10 * chid, 10);
  // at t the ramp starts: speed V, course χ, rates Vd, chid
  const gyro::GeoPoint where{deg(48), deg(-5)};
  const auto m = gyro::steered_motion<double>(kWgs84, helm, t, where.latitude, where.longitude);
  const gyro::Vector3<double> v_ned(V * std::cos(chi), V * std::sin(chi), 0);
  const gyro::Vector3<double> a_ned(Vd * std::cos(chi) - V * chid * std::sin(chi),
                                    Vd * std::sin(chi) + V * chid * std::cos(chi), 0);
  const auto b = gyro::base_sample_from_ned<double>(kWgs84, t, where, v_ned, a_ned);
  CHECK((b.r1 - m.base.r1).norm() < 1e-15);
  CHECK((b.v1 - m.base.v1).norm() < 1e-12 * m.base.v1.norm());
  CHECK((b.a1 - m.base.a1).norm() < 1e-12 * m.base.a1.norm());
  // the ground velocity read back from the sample is the NED velocity (M, N undo the transport rate)
  const auto vg = gyro::to_ned<double>(b.r1, gyro::ground_velocity(kWgs84, b));
  CHECK_THAT(vg.x(), WithinAbs(v_ned.x(), 1e-12));
  CHECK_THAT(vg.y(), WithinAbs(v_ned.y(), 1e-12));
}

TEST_CASE("the course rate on WGS-84 is the derivative of the course over ground", "[models][earth]") {
  // a 1°/s turn at 6 m/s: central differences of the course over ground at h = 0.01 s, error h² χ⃛/6 ~ 1e-10
  const auto route = gyro::CommandedRoute<double>(kWgs84, {deg(62), deg(4)}, gyro::Helm::steady(6, deg(10)),
                                                  {{0, 6.5, deg(80)}}, 70, 100);
  for (const double t : {10.0, 35.0, 60.0}) {
    const double h = 0.01;
    const auto course = [&](double s) { return gyro::ground_track(kWgs84, route.sample(s), 0.0).course; };
    const double fd = (course(t + h) - course(t - h)) / (2 * h);
    CHECK_THAT(gyro::course_rate(kWgs84, route.sample(t)), WithinAbs(fd, 1e-9));
    CHECK_THAT(fd, WithinAbs(deg(1), 1e-3));  // the helm turns 70° in 70 s
  }
}

TEST_CASE("the ideal compass on WGS-84 reads the ellipsoid's speed error atan2(v cos C / M, U cos φ + v sin C / N)",
          "[models][earth][compass]") {
  // The ideal compass keeps H ∥ r1 × ṙ1 whatever its tuning (1.6), and ṙ1 is the transport rate plus the Earth's
  // rate: its heading error is the closed form, with M and N from GeographicLib here. DOP853 at rtol 1e-12 over
  // an hour: 1e-9 rad, as on the sphere. The sphere's formula differs by ~e² δ ~ 1e-4 rad.
  gyro::HorizonCompassParameters p;
  p.earth = kWgs84;
  const double U = kWgs84.rotation_rate;
  for (const double v : {5.0, 15.0}) {
    for (const double course_deg : {0.0, 45.0, 160.0, 300.0}) {
      const double C = deg(course_deg), t_end = 3600;
      const gyro::HorizonCompass<double, gyro::CommandedRoute<double>> compass(
          p, rhumb_route(kWgs84, {deg(60), 0}, v, C, t_end));
      double worst = 0, sphere_gap = 1;
      gyro::HorizonIntegrationOptions opt;
      opt.rtol = 1e-12;
      opt.dt_out = 600;
      gyro::integrate_horizon(
          compass, 0, compass.ideal_start(0), t_end,
          [&](double t, const auto& x) {
            const auto b = compass.base().sample(t);
            const double lat = std::asin(b.r1.z()), lat_deg = lat * 180 / kPi;
            const double M = kGeoEllipsoid.MeridionalCurvatureRadius(lat_deg);
            const double N = kGeoEllipsoid.TransverseCurvatureRadius(lat_deg);
            const double delta = std::atan2(v * std::cos(C) / M, U * std::cos(lat) + v * std::sin(C) / N);
            const auto hd = gyro::heading_observables(kWgs84, b, x, 0.0);
            worst = std::max(worst, std::abs(hd.error - delta));
            CHECK_THAT(hd.speed_error, WithinAbs(delta, 1e-14));  // the header's closed form
            CHECK_THAT(std::remainder(hd.true_heading - C, 2 * kPi), WithinAbs(0, 1e-12));  // the helm's course
            const double sphere_delta = gyro::speed_error(EarthParameters{}, lat, v, C);
            sphere_gap = std::min(sphere_gap, std::abs(sphere_delta - delta));
          },
          opt);
      CHECK(worst < 1e-9);
      if (std::cos(C) != 0) CHECK(sphere_gap > 1e-6);
    }
  }
}

TEST_CASE("the compass's Schuler period follows the Earth model: 2π√(R/g) on the sphere, 2π√(√(MN)/γ) on WGS-84",
          "[models][earth][compass]") {
  // At the equator at rest a 1-arcmin northward tilt is the mode across v1 (v1 points east), of frequency ν with
  // ν² the tuning g/R exactly in the linearised equations (no Foucault coupling: U sin φ = 0); the nonlinear
  // terms shift it by O(tilt²) ~ 1e-7. The period is measured from 6 zero crossings of tilt_n, located by
  // linear interpolation on 5 s outputs (error ~ (ν dt)² dt / 12 ~ 1e-4 s per crossing, 1e-8 of the period).
  // On WGS-84 the period is 2π √(b/γ_e) at the equator (√(MN) = a √(1 − e²) = b there): 4e-4 longer than the
  // sphere's, 390 times the tolerance.
  for (const EarthParameters& earth : {EarthParameters{}, kWgs84}) {
    gyro::HorizonCompassParameters p;
    p.earth = earth;
    // the closed form from independent numbers: R, g of the sphere; GeographicLib's M, N, γ at the equator
    const double expected =
        earth.ellipsoidal()
            ? 2 * kPi * std::sqrt(std::sqrt(kGeoEllipsoid.MeridionalCurvatureRadius(0.0) *
                                            kGeoEllipsoid.TransverseCurvatureRadius(0.0)) /
                                  GeographicLib::NormalGravity::WGS84().SurfaceGravity(0.0))
            : 2 * kPi * std::sqrt(earth.radius / earth.gravity);
    const double t_end = 3.2 * expected;
    const gyro::HorizonCompass<double, gyro::CommandedRoute<double>> compass(
        p, gyro::CommandedRoute<double>(earth, {0, 0}, gyro::Helm::steady(0, 0), {}, 60, t_end));
    std::vector<double> crossings;
    double t_prev = 0, y_prev = 0;
    gyro::HorizonIntegrationOptions opt;
    opt.rtol = 1e-12;
    opt.dt_out = 5;
    gyro::integrate_horizon(
        compass, 0, compass.tilted_start(0, deg(1.0 / 60), 0), t_end,
        [&](double t, const auto& x) {
          const double y = gyro::horizon_observables(compass.base().sample(t), x).tilt_n;
          if (t > 0 && (y_prev < 0) != (y < 0)) crossings.push_back(t_prev + (t - t_prev) * y_prev / (y_prev - y));
          t_prev = t, y_prev = y;
        },
        opt);
    REQUIRE(crossings.size() >= 6);
    const double measured = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    CHECK_THAT(measured, WithinRel(expected, 1e-6));
  }
  const double b = kWgs84.radius * (1 - kWgs84.flattening);
  CHECK_THAT(kWgs84.schuler_period(0), WithinRel(2 * kPi * std::sqrt(b / 9.7803253359), 1e-15));
  CHECK(kWgs84.schuler_period(0) / EarthParameters{}.schuler_period(0) - 1 > 3.9e-4);
}

TEST_CASE("an ellipsoid is refused by the sphere's closed-form routes and a bad flattening by name", "[models][earth]") {
  CHECK_THROWS_WITH(gyro::straight_run<double>(kWgs84, {0.5, 0}, 0, 10),
                    Contains("earth: expected the sphere for a closed-form route"));
  EarthParameters bad = kWgs84;
  bad.flattening = 1.5;
  CHECK_THROWS_WITH(bad.validate(), Contains("earth flattening: expected a value < 1, got 1.5"));
  bad = kWgs84;
  bad.polar_gravity = 0;
  CHECK_THROWS_WITH(bad.validate(), Contains("polar gravity: expected a finite value > 0, got 0"));
}
