#include "gyro/models/base_motion.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support/matchers.hpp"

// The trajectories' bad-parameter cases are in the table of tests/models/conformance_test.cpp (they are the
// horizon compass's base).

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::BaseSample;
using gyro::deg;
using gyro::EarthParameters;
using gyro::GeoPoint;
using gyro::Route;
using gyro::ShipTrajectory;
using gyro::Vector3;
using LD = long double;
using gyro::testing::IsApprox;

namespace {

const EarthParameters kEarth{};

/// Largest relative mismatch between ṙ1, r̈1 and central differences of r1, ṙ1 over [t0, t1].
/// Central differences with step h have truncation error h²/6·|d³/dt³|; at h = 5 ms and the fastest motion
/// here (a 1 deg/s turn at 10 m/s: |r⁗1| ~ V ω³/R ~ 8e-12 s⁻⁴ against |r̈1| ~ 3e-8 s⁻²) that is ~1e-9 of |r̈1|;
/// long double keeps the round-off ~1e-14. The samples avoid the breakpoints (where r̈1 or its rate jumps).
template <class Traj>
double derivative_mismatch(const Traj& traj, double t0, double t1, int samples) {
  const LD h = 0.005L;
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    const LD t = LD(t0) + (LD(t1) - LD(t0)) * (LD(i) + 0.37L) / LD(samples);
    const BaseSample<LD> b = traj.sample(t), bp = traj.sample(t + h), bm = traj.sample(t - h);
    const Vector3<LD> v_fd = (bp.r1 - bm.r1) / (2 * h), a_fd = (bp.v1 - bm.v1) / (2 * h);
    worst = std::max(worst, double((v_fd - b.v1).norm() / b.v1.norm()));
    worst = std::max(worst, double((a_fd - b.a1).norm() / b.a1.norm()));
    worst = std::max(worst, double(std::abs(b.r1.norm() - 1)));
  }
  return worst;
}

/// Earth-relative velocity [m/s] in the local (east, north) frame: R (ṙ1 - U ẑ × r1).
template <class S>
std::pair<double, double> ground_velocity_en(const BaseSample<S>& b) {
  const S U = S(kEarth.rotation_rate), R = S(kEarth.radius);
  const Vector3<S> vrel = R * (b.v1 - U * Vector3<S>(-b.r1.y(), b.r1.x(), 0));
  const auto [e, n] = gyro::local_east_north<S>(b.r1);
  return {double(vrel.dot(e)), double(vrel.dot(n))};
}

}  // namespace

TEST_CASE("a base at rest follows the Earth's rotation in closed form", "[models][base]") {
  const double phi = deg(55), lam = deg(37);
  const auto rest = gyro::at_rest<double>(kEarth, {phi, lam});
  const double U = kEarth.rotation_rate;
  for (double t : {0.0, 3600.0, 86400.0}) {
    const auto b = rest.sample(t);
    const double L = lam + U * t;
    const Vector3<double> r1(std::cos(phi) * std::cos(L), std::cos(phi) * std::sin(L), std::sin(phi));
    const Vector3<double> v1 = U * Vector3<double>(-std::cos(phi) * std::sin(L), std::cos(phi) * std::cos(L), 0);
    const Vector3<double> a1 = -U * U * Vector3<double>(std::cos(phi) * std::cos(L), std::cos(phi) * std::sin(L), 0);
    // closed form vs the general path machinery: equal to double round-off of the rotation angle (~1e-15 rad)
    // (the former 2-norm bounds 1e-14, 1e-14 U, 1e-14 U²; entrywise 5e-15 < 1e-14/√3 is at least as strict)
    CHECK_THAT(b.r1, IsApprox(r1, 5e-15));
    CHECK_THAT(b.v1, IsApprox(v1, 5e-15 * U));
    CHECK_THAT(b.a1, IsApprox(a1, 5e-15 * U * U));
  }
}

TEST_CASE("every built-in trajectory's r1, ṙ1, r̈1 are consistent derivatives", "[models][base]") {
  constexpr double kTol = 1e-8;  // see derivative_mismatch: truncation < 1e-9, a wrong term would be O(1)
  const GeoPoint start{deg(60), deg(30)};
  CHECK(derivative_mismatch(gyro::at_rest<LD>(kEarth, start), 0, 86400, 24) < kTol);
  CHECK(derivative_mismatch(gyro::straight_run<LD>(kEarth, start, deg(40), 10, Route::rhumb_line), 0, 86400, 24) <
        kTol);
  CHECK(derivative_mismatch(gyro::straight_run<LD>(kEarth, start, deg(90), 10, Route::rhumb_line), 0, 86400, 24) <
        kTol);
  CHECK(derivative_mismatch(gyro::straight_run<LD>(kEarth, start, deg(40), 10, Route::great_circle), 0, 86400, 24) <
        kTol);
  CHECK(derivative_mismatch(gyro::speed_change<LD>(kEarth, start, deg(90), 5, 12, 600, 300), 550, 1000, 45) < kTol);
  CHECK(derivative_mismatch(gyro::turn<LD>(kEarth, start, deg(0), 10, 100, deg(90), deg(1)), 50, 300, 50) < kTol);
  CHECK(derivative_mismatch(gyro::turn<LD>(kEarth, start, deg(0), 10, 100, deg(-90), deg(1)), 50, 300, 50) < kTol);
  CHECK(derivative_mismatch(gyro::circulation<LD>(kEarth, start, deg(0), 10, deg(1)), 0, 1000, 40) < kTol);
}

TEST_CASE("a rhumb line keeps its course and speed", "[models][base]") {
  const auto run = gyro::straight_run<double>(kEarth, {deg(40), deg(-10)}, deg(35), 12, Route::rhumb_line);
  for (double t : {0.0, 20000.0, 86400.0}) {
    const auto [ve, vn] = ground_velocity_en(run.sample(t));
    CHECK_THAT(std::hypot(ve, vn), WithinRel(12, 1e-9));  // double round-off of R·(ṙ1 - U ẑ×r1)
    CHECK_THAT(std::atan2(ve, vn), WithinAbs(deg(35), 1e-9));
  }
  // the latitude grows linearly: φ(t) = φ0 + V cos χ t / R
  CHECK_THAT(run.position(86400).latitude, WithinAbs(deg(40) + 12 * std::cos(deg(35)) * 86400 / kEarth.radius, 1e-12));
}

TEST_CASE("a great circle keeps Clairaut's constant cos φ sin χ and its speed", "[models][base]") {
  const double chi0 = deg(50), phi0 = deg(30);
  const auto run = gyro::straight_run<double>(kEarth, {phi0, 0}, chi0, 15, Route::great_circle);
  const double clairaut = std::cos(phi0) * std::sin(chi0);
  double course_change = 0;
  for (double t : {0.0, 30000.0, 86400.0}) {
    const auto b = run.sample(t);
    const auto [ve, vn] = ground_velocity_en(b);
    const double phi = run.position(t).latitude, chi = std::atan2(ve, vn);
    CHECK_THAT(std::hypot(ve, vn), WithinRel(15, 1e-9));
    CHECK_THAT(std::cos(phi) * std::sin(chi), WithinAbs(clairaut, 1e-12));
    course_change = std::max(course_change, std::abs(chi - chi0));
  }
  CHECK(course_change > deg(1));  // a great circle is not a rhumb line (so the test can tell them apart)
}

TEST_CASE("a smooth speed change goes from V0 to V1 over its duration", "[models][base]") {
  const auto run = gyro::speed_change<double>(kEarth, {deg(45), 0}, deg(90), 5, 10, 1000, 200);
  const auto speed = [&](double t) {
    const auto [ve, vn] = ground_velocity_en(run.sample(t));
    return std::hypot(ve, vn);
  };
  CHECK_THAT(speed(999), WithinRel(5, 1e-9));
  CHECK_THAT(speed(1100), WithinRel(7.5, 1e-9));  // (1 - cos(π/2))/2 = 1/2 of the change
  CHECK_THAT(speed(1201), WithinRel(10, 1e-9));
  const auto bp = run.breakpoints();
  REQUIRE(bp.size() == 2);
  CHECK(bp[0] == 1000);
  CHECK(bp[1] == 1200);
}

TEST_CASE("a turn changes the course by its angle and a circulation closes its circle", "[models][base]") {
  const double V = 10, rate = deg(1);
  const auto tr = gyro::turn<double>(kEarth, {deg(50), 0}, deg(0), V, 100, deg(90), rate, Route::great_circle);
  const auto [ve, vn] = ground_velocity_en(tr.sample(100 + 90 + 10));
  // parallel-transported turn of 90° over a 573 m radius: the meridians converge by ~1e-4 rad over it
  CHECK_THAT(std::atan2(ve, vn), WithinAbs(deg(90), 2e-4));
  REQUIRE(tr.breakpoints().size() == 2);
  CHECK_THAT(tr.breakpoints()[0], WithinRel(100, 1e-10));
  CHECK_THAT(tr.breakpoints()[1], WithinRel(190, 1e-10));

  const auto circ = gyro::circulation<double>(kEarth, {deg(50), deg(20)}, deg(0), V, rate);
  // one lap on the small circle of angular radius β = atan(V/(R rate)): length 2π R sin β
  const double beta = std::atan(V / (kEarth.radius * rate));
  const double lap = 2 * std::numbers::pi * kEarth.radius * std::sin(beta) / V;
  const GeoPoint back = circ.position(lap), half = circ.position(lap / 2);
  CHECK_THAT(back.latitude, WithinAbs(deg(50), 1e-12));
  CHECK_THAT(back.longitude, WithinAbs(deg(20), 1e-12));
  // half a lap to starboard from a northward start: due east by the diameter 2 R β, i.e. along the great circle
  // of course 90° through the start, where sin φ = sin φ0 cos 2β (2e-8 rad south of φ0; the former check,
  // Approx(deg(50)).margin(1e-9), passed on Approx's default relative epsilon of 1.2e-5)
  CHECK_THAT(half.latitude, WithinAbs(std::asin(std::sin(deg(50)) * std::cos(2 * beta)), 1e-11));
  CHECK(deg(50) - half.latitude > 1e-8);
  CHECK_THAT((half.longitude - deg(20)) * std::cos(deg(50)) * kEarth.radius, WithinRel(2 * kEarth.radius * beta, 1e-4));
}

namespace {
/// A user trajectory: the base at rest on the equator, written out by hand.
struct EquatorRest {
  using Scalar = double;
  double U = 7.292115e-5;
  BaseSample<double> sample(double t) const {
    const double c = std::cos(U * t), s = std::sin(U * t);
    return {Vector3<double>(c, s, 0), U * Vector3<double>(-s, c, 0), -U * U * Vector3<double>(c, s, 0)};
  }
};
static_assert(gyro::BaseTrajectory<EquatorRest>);
static_assert(gyro::BaseTrajectory<ShipTrajectory<double>>);
static_assert(gyro::HasBreakpoints<ShipTrajectory<double>>);
}  // namespace

TEST_CASE("a user trajectory plugs in through AnyBaseTrajectory", "[models][base]") {
  const gyro::AnyBaseTrajectory<double> any = EquatorRest{};
  const auto ref = gyro::at_rest<double>(kEarth, {0, 0});
  CHECK_THAT(any.sample(5000).r1, IsApprox(ref.sample(5000).r1, 5e-16));  // (2-norm 1e-15 before: 5e-16 < 1e-15/√3)
  CHECK(any.breakpoints().empty());
}

TEST_CASE("a rhumb line's span check refuses times past the pole", "[models][base][errors]") {
  // a rhumb line northward reaches the pole: 30° of latitude at 10 m/s take ~3.3e5 s
  const auto north = gyro::straight_run<double>(kEarth, {deg(60), 0}, 0, 10);
  CHECK_NOTHROW(north.check_span(86400));
  CHECK_THROWS_WITH(north.check_span(4e5), Contains("t_end: expected a time before the rhumb line reaches a pole"));
}
