// A ship simulator with its own 1 Hz loop: a zig-zag autopilot (±20° about 90° every 5 minutes) and a speed
// change (6 -> 12 m/s at 1 h) steer the ship; gyro's gyrohorizoncompass is stepped one tick at a time with the
// orders as inputs. It checks what a user relies on and exits non-zero if either fails:
//   - the ideal compass (started by (1.5)) stays ideal on the manoeuvre: tilt and azimuth error <= 1e-9 rad;
//   - the loop gives what the route API gives for the same orders known in advance (CommandedRoute and
//     integrate_horizon), to 1e-9 rad.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <gyro/models/helm.hpp>
#include <gyro/models/horizon_observables.hpp>
#include <gyro/models/steered_horizon_compass.hpp>
#include <vector>

namespace {

constexpr double kDt = 1, kDuration = 4 * 3600, kSmoothing = 30, kTolerance = 1e-9;

/// The autopilot's orders at t: course 90° ± 20°, alternating every 5 minutes; 6 m/s, 12 m/s from 1 h.
gyro::HelmCommand orders(double t) {
  const bool port = static_cast<long>(t / 300) % 2 == 1;
  return {t, t < 3600 ? 6.0 : 12.0, gyro::deg(port ? 70 : 110)};
}

}  // namespace

int main() {
  const gyro::GeoPoint start{gyro::deg(57.7), gyro::deg(11.9)};
  const gyro::HorizonCompassParameters compass;  // m = 10 kg, a = 0.95 mm, no imbalance
  const auto first = orders(0);
  const gyro::Helm helm = gyro::Helm::steady(first.speed, first.course);
  const gyro::SteeredHorizonCompass<double> steered(compass, helm);
  const auto x0 = steered.ideal_start(0, start);
  gyro::Dop853Integrator in(steered, gyro::steered_compass_options(1e-11, x0));
  in.reset(0, x0);

  std::vector<gyro::HelmCommand> log;  // the orders that changed the helm, for the route API below
  double max_tilt = 0, max_azimuth = 0;
  for (double t = kDt; t <= kDuration; t += kDt) {
    const auto& x = gyro::steer_to(in, t);  // the compass, exactly at the simulator's time
    const auto seen = gyro::horizon_observables(in.model().base_sample(t, x), x.head<6>().eval());
    max_tilt = std::max(max_tilt, std::hypot(seen.tilt_n, seen.tilt_e));
    max_azimuth = std::max(max_azimuth, std::abs(seen.azimuth_error));
    const auto o = orders(t);
    const gyro::Helm next = in.model().inputs().command(t, o.speed, o.course, kSmoothing);
    if (!(next == in.model().inputs())) {
      in.set_inputs(next);
      log.push_back(o);
    }
  }

  // the same voyage through the route API
  const gyro::CommandedRoute<double> route(compass.earth, start, helm, log, kSmoothing, kDuration);
  const gyro::HorizonCompass<double, gyro::CommandedRoute<double>> on_route(compass, route);
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = 1e-11;
  opt.dt_out = kDuration;
  Eigen::Matrix<double, 6, 1> x_route;
  gyro::integrate_horizon(on_route, 0, on_route.ideal_start(0), kDuration, [&](double, const auto& x) { x_route = x; },
                          opt);
  const auto a = gyro::horizon_observables(in.model().base_sample(kDuration, in.state()), in.state().head<6>().eval());
  const auto b = gyro::horizon_observables(route.sample(kDuration), x_route);
  const double loop_vs_route = std::max({std::abs(a.tilt_n - b.tilt_n), std::abs(a.tilt_e - b.tilt_e),
                                         std::abs(a.azimuth_error - b.azimuth_error)});
  const auto end = gyro::SteeredHorizonCompass<double>::position(in.state());

  std::printf("ship simulator: %zu orders over %.0f h at 1 Hz, %ld steps, ends at %.4f N %.4f E\n", log.size(),
              kDuration / 3600, in.stats().steps, end.latitude * 180 / std::numbers::pi, end.longitude * 180 / std::numbers::pi);
  std::printf("  ideal compass: max tilt %.2e rad, max azimuth error %.2e rad (bound %.0e)\n", max_tilt, max_azimuth,
              kTolerance);
  std::printf("  loop vs route API: %.2e rad (bound %.0e)\n", loop_vs_route, kTolerance);
  const bool ok = max_tilt <= kTolerance && max_azimuth <= kTolerance && loop_vs_route <= kTolerance;
  std::printf("%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
