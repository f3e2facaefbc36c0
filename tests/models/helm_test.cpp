#include "gyro/models/helm.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::deg;
using gyro::GeoPoint;
using gyro::Helm;
using gyro::HelmCommand;

namespace {

const gyro::EarthParameters kEarth{};
constexpr double kPi = std::numbers::pi;

std::string message_of(auto&& f) {
  try {
    f();
  } catch (const gyro::InvalidParameter& e) {
    return e.what();
  }
  return "no InvalidParameter";
}

}  // namespace

TEST_CASE("helm: a command is a linear ramp over the smoothing time, the short way round", "[helm]") {
  const Helm h0 = Helm::steady(10, deg(350));
  CHECK(!h0.ramping());
  CHECK(h0.speed(123.0) == 10);
  const Helm h = h0.command(100, 14, deg(10), 40);
  REQUIRE(h.ramping());
  CHECK(h.ramp_end() == 140);
  // halfway: speed 12, course 350 + 10 = 360 deg (the short way: +20 deg, not -340)
  CHECK_THAT(h.speed(120.0), WithinAbs(12, 1e-14));
  CHECK_THAT(h.course(120.0), WithinAbs(deg(360), 1e-14));
  // the short way is the 2π remainder of -340 deg, exact to the round-off of 6 rad (1e-15), spread over 40 s
  CHECK_THAT(h.course_rate(), WithinAbs(deg(20) / 40, 1e-16));
  CHECK_THAT(h.speed_rate(), WithinAbs(0.1, 1e-16));
  const Helm s = h.settled();
  CHECK(!s.ramping());
  CHECK(s.speed(500.0) == 14);
  CHECK_THAT(std::remainder(s.course(500.0) - deg(10), 2 * kPi), WithinAbs(0, 1e-15));
  // the order in force, re-issued mid-ramp (an autopilot repeats it every tick), continues the ramp
  CHECK(h.command(110, 14, deg(10) + 2 * kPi, 40) == h);
  CHECK(s.command(600, 14, deg(10), 40) == s);
  // a new order mid-ramp ramps from where the old ramp has got to
  const Helm h2 = h.command(120, 8, deg(350), 30);
  CHECK_THAT(h2.speed(120.0), WithinAbs(12, 1e-14));
  CHECK_THAT(h2.course(150.0), WithinAbs(deg(350), 1e-14));
  CHECK(h2.ramp_end() == 150);
}

TEST_CASE("helm: bad commands are refused, naming the value", "[helm]") {
  const Helm h = Helm::steady(5, 0);
  CHECK_THAT(message_of([] { (void)Helm::steady(-1, 0); }), Contains("speed") && Contains("-1"));
  CHECK_THAT(message_of([&] { (void)h.command(10, 5, NAN, 60); }), Contains("course"));
  CHECK_THAT(message_of([&] { (void)h.command(10, 5, 1, 0); }), Contains("smoothing") && Contains("0"));
  const Helm r = h.command(10, 6, 0, 60);
  CHECK_THAT(message_of([&] { (void)r.command(5, 5, 0, 60); }), Contains("command time") && Contains("5"));
}

// Held course and speed: the kinematics integrated numerically must reproduce the closed-form rhumb line of
// ShipTrajectory (models/base_motion.hpp), position and r1, ṙ1, r̈1. DOP853 at rtol 1e-14 on (φ, λ) leaves a
// global error of a few 1e-14 rad over 6 h of smooth motion; r1 inherits it, ṙ1 and r̈1 depend smoothly on the
// position (relative changes of order tan φ per radian): 1e-11 absolute on r1 and 1e-9 relative on the rates
// leave a margin of 100 and more without letting any formula error (relative O(1)) through.
TEST_CASE("helm: held course and speed reproduce the closed-form rhumb line", "[helm]") {
  const GeoPoint start{deg(55), deg(12)};
  const double course = deg(63), speed = 12;
  const auto rhumb = gyro::straight_run<double>(kEarth, start, course, speed, gyro::Route::rhumb_line);
  gyro::Dop853Options opt;
  opt.tolerances.rtol = 1e-14;
  opt.tolerances.atol = 1e-16;
  gyro::Dop853Integrator in(gyro::HelmKinematics<double>(kEarth, Helm::steady(speed, course)), opt);
  in.reset(0, Eigen::Vector2d(start.latitude, start.longitude));
  for (double t = 1800; t <= 6 * 3600; t += 1800) {
    const Eigen::Vector2d x = gyro::steer_to(in, t);
    const GeoPoint p = rhumb.position(t);
    CHECK_THAT(x[0], WithinAbs(p.latitude, 1e-11));
    CHECK_THAT(std::remainder(x[1] - p.longitude, 2 * kPi), WithinAbs(0, 1e-11));
    const auto a = gyro::steered_motion<double>(kEarth, in.model().inputs(), t, x[0], x[1]).base;
    const auto b = rhumb.sample(t);
    CHECK((a.r1 - b.r1).norm() <= 1e-11);
    CHECK((a.v1 - b.v1).norm() <= 1e-9 * b.v1.norm());
    CHECK((a.a1 - b.a1).norm() <= 1e-9 * b.a1.norm());
  }
  // the tabulated route of the same orders: its Hermite interpolation between knots (here at a third of the
  // knot spacing) adds ~1e-15 rad (CommandedRoute's comment), inside the same bounds
  const gyro::CommandedRoute<double> route(kEarth, start, Helm::steady(speed, course), {}, 60, 6 * 3600);
  for (double t = 3.3; t <= 6 * 3600; t += 997) {
    const auto a = route.sample(t), b = rhumb.sample(t);
    CHECK((a.r1 - b.r1).norm() <= 1e-11);
    CHECK((a.v1 - b.v1).norm() <= 1e-9 * b.v1.norm());
    CHECK((a.a1 - b.a1).norm() <= 1e-9 * b.a1.norm());
  }
}

// ṙ1 and r̈1 of a manoeuvring route are the derivatives of r1 and ṙ1: central differences with h = 0.05 s inside
// a phase (away from the breakpoints by more than h) have truncation error h²|x'''|/6, largest in the turns:
// |r1'''| ~ (V/R) χ̇² ~ 6e-11 /s³ and |r1''''| ~ (V/R) χ̇³ ~ 4e-13 /s⁴ in a 40° turn over 2 min, 5e-10 of |ṙ1|
// and 1e-8 of |r̈1|; round-off ε|ṙ1|/h is 2e-11 of |r̈1|. 1e-6 relative leaves a margin of 100 and catches any
// wrong term (the smallest, λ̇ φ̇ tan φ in λ̈, is 2e-4 of |r̈1| here).
TEST_CASE("helm: a commanded route's rates are the derivatives of its position", "[helm]") {
  const std::vector<HelmCommand> orders{{600, 12, deg(30)}, {1200, 12, deg(-10)}, {1500, 6, deg(-10)}};
  const gyro::CommandedRoute<double> route(kEarth, {deg(40), deg(-70)}, Helm::steady(10, 0), orders, 120, 3600);
  const auto bps = route.breakpoints();
  CHECK(bps == std::vector<double>{600, 720, 1200, 1320, 1500, 1620});
  const double h = 0.05;
  for (double t : {300.0, 650.0, 700.0, 1000.0, 1250.0, 1560.0, 3000.0}) {
    const auto m = route.sample(t - h), c = route.sample(t), p = route.sample(t + h);
    const Eigen::Vector3d v_fd = (p.r1 - m.r1) / (2 * h), a_fd = (p.v1 - m.v1) / (2 * h);
    INFO("t = " << t);
    CHECK((v_fd - c.v1).norm() <= 1e-6 * c.v1.norm());
    CHECK((a_fd - c.a1).norm() <= 1e-6 * c.a1.norm());
    CHECK(std::abs(c.r1.norm() - 1) <= 1e-15);
  }
  // the course after the second order: -10 deg; the ship now heads north-north-west at 6 m/s
  const auto b = route.sample(3000.0);
  const auto [e, n] = gyro::local_east_north<double>(b.r1);
  const Eigen::Vector3d v_rel = b.v1 - kEarth.rotation_rate * Eigen::Vector3d(-b.r1.y(), b.r1.x(), 0);
  CHECK_THAT(std::atan2(v_rel.dot(e), v_rel.dot(n)), WithinAbs(deg(-10), 1e-12));
  CHECK_THAT(v_rel.norm() * kEarth.radius, WithinAbs(6, 1e-9));
}

TEST_CASE("helm: steer_to stops on each ramp end and settles the helm there", "[helm]") {
  gyro::Dop853Integrator in(gyro::HelmKinematics<double>(kEarth, Helm::steady(10, 0)));
  in.reset(0, Eigen::Vector2d(deg(30), 0));
  gyro::steer_to(in, 100);
  in.set_inputs(in.model().inputs().command(100, 10, deg(90), 60));
  // one call across the ramp end at 160 s: the integrator stops on it (a step straddling it would leave the
  // helm ramping), settles, and lands on 1000 s
  gyro::steer_to(in, 1000);
  CHECK(in.time() == 1000);
  CHECK(!in.model().inputs().ramping());
  CHECK(in.model().inputs().course(1000.0) == deg(90));
  // the same by hand: advance exactly to the ramp end, settle, go on — the same numbers
  gyro::Dop853Integrator ref(gyro::HelmKinematics<double>(kEarth, Helm::steady(10, 0)));
  ref.reset(0, Eigen::Vector2d(deg(30), 0));
  gyro::steer_to(ref, 100);
  ref.set_inputs(ref.model().inputs().command(100, 10, deg(90), 60));
  ref.set_stop_time(160);
  ref.advance_to(160);
  ref.set_inputs(ref.model().inputs().settled());
  ref.set_stop_time(1000);
  ref.advance_to(1000);
  CHECK(ref.state() == in.state());
  CHECK_THAT(message_of([&] { gyro::steer_to(in, 999); }), Contains("999"));
}

TEST_CASE("helm: a commanded route refuses bad schedules, naming the value", "[helm]") {
  const Helm h = Helm::steady(10, 0);
  CHECK_THAT(message_of([&] {
               gyro::CommandedRoute<double>(kEarth, {0.5, 0}, h, {{600, 5, 0}, {300, 5, 1}}, 60, 3600);
             }),
             Contains("command time") && Contains("300"));
  CHECK_THAT(message_of([&] { gyro::CommandedRoute<double>(kEarth, {0.5, 0}, h, {{600, -5, 0}}, 60, 3600); }),
             Contains("speed") && Contains("-5"));
  CHECK_THAT(message_of([&] { gyro::CommandedRoute<double>(kEarth, {deg(91), 0}, h, {}, 60, 3600); }),
             Contains("latitude"));
  // heading north at 1000 km/h from 89 deg: the pole is reached within the hour
  CHECK_THAT(message_of([&] { gyro::CommandedRoute<double>(kEarth, {deg(89), 0}, Helm::steady(300, 0), {}, 60, 3600); }),
             Contains("latitude"));
  const gyro::CommandedRoute<double> r(kEarth, {0.5, 0}, h, {}, 60, 3600);
  CHECK_THAT(message_of([&] { r.check_span(4000); }), Contains("4000"));
}
