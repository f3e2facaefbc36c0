#include "gyro/models/steered_horizon_compass.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "gyro/models/horizon_observables.hpp"

using Catch::Matchers::Contains;
using gyro::deg;
using gyro::GeoPoint;
using gyro::Helm;
using gyro::HelmCommand;
using gyro::HorizonCompassParameters;
using gyro::SteeredHorizonCompass;

namespace {

const gyro::EarthParameters kEarth{};
constexpr double kArcmin = std::numbers::pi / (180 * 60);

using Steered = SteeredHorizonCompass<double>;
using Integrator = gyro::Dop853Integrator<Steered>;

gyro::HorizonObservables<double> observe(const Integrator& in) {
  const auto& x = in.state();
  return gyro::horizon_observables(in.model().base_sample(in.time(), x), Eigen::Matrix<double, 6, 1>(x.head<6>()));
}

/// A zig-zag autopilot: ±20° about 45° every 10 minutes, and a speed change 8 -> 14 m/s at 1 h.
HelmCommand autopilot(double t) {
  const int leg = static_cast<int>(t / 600);
  return {t, t < 3600 ? 8.0 : 14.0, deg(45) + (leg % 2 ? deg(20) : deg(-20))};
}

}  // namespace

// A held helm is a rhumb line: the steered compass (position integrated with it) and HorizonCompass over the
// closed-form rhumb route must show the same tilt and azimuth error. Both run DOP853 at rtol 1e-12 from the
// same start tilted by 1 arcmin (a Schuler oscillation of amplitude 3e-4 rad); each has a global error of
// order rtol times the ~17 Schuler periods of a day times the amplitude, ~1e-14 rad: 1e-10 leaves a margin for
// different step sequences and still catches any formula difference (relative O(1) of 3e-4 rad).
TEST_CASE("steered horizon compass: a held helm reproduces the compass on the rhumb route over a day", "[steered]") {
  const GeoPoint start{deg(60), deg(5)};
  const double speed = 10, course = deg(30);
  HorizonCompassParameters p;
  const gyro::HorizonCompass<double> on_route(p, gyro::straight_run<double>(kEarth, start, course, speed));
  const Steered steered(p, Helm::steady(speed, course));
  const double tn = 1 * kArcmin * 0.6, te = 1 * kArcmin * 0.8;
  const auto xs = steered.tilted_start(0, start, tn, te);
  Integrator in(steered, gyro::steered_compass_options(1e-12, xs));
  in.reset(0, xs);
  const auto x0 = on_route.tilted_start(0, tn, te);
  CHECK((in.state().head<6>() - x0).norm() <= 1e-14 * x0.norm());  // same start from the same base sample

  std::vector<gyro::HorizonObservables<double>> ref;
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = 1e-12;
  opt.dt_out = 1800;
  gyro::integrate_horizon(
      on_route, 0, x0, 86400,
      [&](double t, const auto& x) { ref.push_back(gyro::horizon_observables(on_route.base().sample(t), x)); }, opt);
  REQUIRE(ref.size() == 49);
  double max_tilt = 0;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    gyro::steer_to(in, 1800.0 * double(k));
    const auto o = observe(in);
    max_tilt = std::max(max_tilt, std::hypot(o.tilt_n, o.tilt_e));
    INFO("t = " << in.time());
    CHECK(std::abs(o.tilt_n - ref[k].tilt_n) <= 1e-10);
    CHECK(std::abs(o.tilt_e - ref[k].tilt_e) <= 1e-10);
    CHECK(std::abs(o.azimuth_error - ref[k].azimuth_error) <= 1e-10);
    // the position: the rhumb line in closed form against φ, λ integrated at rtol 1e-12 (~1e-14 rad)
    const auto b = on_route.base().sample(in.time());
    CHECK((in.model().base_sample(in.time(), in.state()).r1 - b.r1).norm() <= 1e-11);
  }
  CHECK(max_tilt > 1e-4);  // the oscillation is there to compare
}

// A simulator's loop at 1 Hz with a zig-zag autopilot and a speed change (smoothing 60 s) against the same
// orders given in advance to the route API (CommandedRoute + integrate_horizon). The ideal compass stays
// ideal: its tilt and azimuth error are round-off and the integrator's error, rtol 1e-11 relative to the
// compass's O(1) vectors accumulated over ~10⁴ steps, ~1e-12: the bound 1e-9 is the property's (the issue's),
// with room. The two runs integrate different forms of the same motion (position jointly, or tabulated and
// interpolated) with different step sequences: both are within ~1e-12 of the truth, so 1e-9 between them.
TEST_CASE("steered horizon compass: a 1 Hz zig-zag loop stays ideal and equals the route API", "[steered]") {
  const GeoPoint start{deg(50), deg(-20)};
  const double smoothing = 60, t_end = 3 * 3600;
  HorizonCompassParameters p;
  const auto first = autopilot(0);
  const Steered steered(p, Helm::steady(first.speed, first.course));
  const auto xs = steered.ideal_start(0, start);
  Integrator in(steered, gyro::steered_compass_options(1e-11, xs));
  in.reset(0, xs);
  std::vector<HelmCommand> orders;
  double max_tilt = 0, max_az = 0;
  long restarts = 0;
  for (int k = 1; k <= static_cast<int>(t_end); ++k) {
    const double t = k;
    gyro::steer_to(in, t);
    const auto o = observe(in);
    max_tilt = std::max(max_tilt, std::hypot(o.tilt_n, o.tilt_e));
    max_az = std::max(max_az, std::abs(o.azimuth_error));
    const HelmCommand c = autopilot(t);
    const Helm next = in.model().inputs().command(t, c.speed, c.course, smoothing);
    if (!(next == in.model().inputs())) {
      in.set_inputs(next);
      orders.push_back(c);
      ++restarts;
    }
  }
  CHECK(restarts == 18);  // 17 course changes and the speed change
  CHECK(max_tilt <= 1e-9);
  CHECK(max_az <= 1e-9);

  const gyro::CommandedRoute<double> route(kEarth, start, Helm::steady(first.speed, first.course), orders, smoothing,
                                           t_end);
  const gyro::HorizonCompass<double, gyro::CommandedRoute<double>> on_route(p, route);
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = 1e-11;
  opt.dt_out = t_end;
  Eigen::Matrix<double, 6, 1> x_route;
  gyro::integrate_horizon(on_route, 0, on_route.ideal_start(0), t_end, [&](double, const auto& x) { x_route = x; },
                          opt);
  const auto a = observe(in);
  const auto b = gyro::horizon_observables(route.sample(t_end), x_route);
  CHECK(std::abs(a.tilt_n - b.tilt_n) <= 1e-9);
  CHECK(std::abs(a.tilt_e - b.tilt_e) <= 1e-9);
  CHECK(std::abs(a.azimuth_error - b.azimuth_error) <= 1e-9);
  // the position: both integrate φ̇, λ̇ at rtol <= 1e-11 over 3 h (|φ̇| ~ 2e-6 rad/s): ~1e-13 rad apart
  const GeoPoint pa = Steered::position(in.state()), pb = route.position(t_end);
  CHECK(std::abs(pa.latitude - pb.latitude) <= 1e-11);
  CHECK(std::abs(std::remainder(pa.longitude - pb.longitude, 2 * std::numbers::pi)) <= 1e-11);
  CHECK(std::abs(pa.latitude - start.latitude) > deg(0.5));  // it went somewhere
}

TEST_CASE("steered horizon compass: save and restore mid-ramp continue bit for bit, inputs included", "[steered]") {
  HorizonCompassParameters p;
  p.delta = 1e-4;  // an imbalanced compass: tilt and azimuth move
  const Steered steered(p, Helm::steady(10, 0));
  const auto xs = steered.ideal_start(0, {deg(45), 0});
  Integrator in(steered, gyro::steered_compass_options(1e-11, xs));
  in.reset(0, xs);
  gyro::steer_to(in, 100);
  in.set_inputs(in.model().inputs().command(100, 12, deg(90), 120));
  gyro::steer_to(in, 150);  // mid-ramp
  const auto bytes = in.save();
  Integrator copy(Steered(p, Helm::steady(3, 1)), gyro::steered_compass_options(1e-11, xs));  // other inputs
  copy.restore(bytes);
  CHECK(copy.model().inputs() == in.model().inputs());
  gyro::steer_to(in, 4000);
  gyro::steer_to(copy, 4000);
  CHECK(copy.state() == in.state());
  CHECK(copy.stats().steps == in.stats().steps);
}

TEST_CASE("steered horizon compass: bad positions and times are refused, naming the value", "[steered]") {
  HorizonCompassParameters p;
  const Steered m(p, Helm::steady(10, 0));
  try {
    (void)m.ideal_start(0, {deg(95), 0});
    FAIL("no InvalidParameter");
  } catch (const gyro::InvalidParameter& e) {
    CHECK_THAT(std::string(e.what()), Contains("latitude"));
  }
  p.mass = -1;
  CHECK_THROWS_WITH(Steered(p, Helm::steady(10, 0)), Contains("mass"));
  CHECK_THROWS_WITH(gyro::steered_compass_options(0, m.ideal_start(0, {0.5, 0})), Contains("rtol"));
  CHECK_THROWS_WITH(gyro::steered_compass_options(1e-11, Steered::State::Zero().eval()), Contains("H = 0"));
}
