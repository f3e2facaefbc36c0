// Wall times of the gyrohorizoncompass runs that the unit tests only check for correctness: a three-day run
// at one-minute output (tests/models/horizon_compass_test.cpp) and the imbalance estimator on an 8-day and a
// dense 2-day record (tests/analysis/imbalance_estimator_test.cpp). Prints the minimum of `repeats` runs.
// Opt-in: ctest -L bench -R horizon.    usage: horizon_timing [repeats]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/horizon_observables.hpp"

namespace {

template <class F>
double min_seconds(int repeats, F&& f) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

gyro::AzimuthRecord record(double lat, double delta, double t_end, double dt_out) {
  gyro::HorizonCompassParameters p;
  p.delta = delta;
  const gyro::HorizonCompass<double> c(p, gyro::at_rest<double>(gyro::EarthParameters{}, {lat, 0}));
  gyro::HorizonIntegrationOptions opt;
  opt.dt_out = dt_out;
  gyro::AzimuthRecord rec;
  gyro::integrate_horizon(
      c, 0, c.tilted_start(0, std::numbers::pi / (180 * 60), 0), t_end,
      [&](double t, const auto& x) {
        rec.t.push_back(t);
        rec.azimuth_error.push_back(gyro::horizon_observables(c.base().sample(t), x).azimuth_error);
      },
      opt);
  return rec;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const double day = 86400, lat = 55 * std::numbers::pi / 180;
  long outputs = 0;
  const double run3 = min_seconds(repeats, [&] {
    gyro::HorizonCompassParameters p;
    p.delta = 1e-4;
    const gyro::HorizonCompass<double> c(p, gyro::at_rest<double>(gyro::EarthParameters{}, {lat, 0}));
    gyro::HorizonIntegrationOptions opt;
    opt.rtol = 1e-10;
    outputs = gyro::integrate_horizon(c, 0, c.tilted_start(0, 1e-3, 0), 3 * day, [](double, const auto&) {}, opt);
  });
  std::printf("horizon: 3 days at 1 min output (rtol 1e-10): %ld outputs, %.3f s\n", outputs, run3);

  const auto rec8 = record(lat, 1e-4, 8 * day, 60), dense = record(lat, 1e-4, 2 * day, 1);
  double d8 = 0, dd = 0;
  const double e8 = min_seconds(repeats, [&] { d8 = gyro::estimate_imbalance(rec8, lat).delta; });
  const double ed = min_seconds(repeats, [&] { dd = gyro::estimate_imbalance(dense, lat).delta; });
  std::printf("estimator: 8-day record at 1 min (%zu samples): %.3f s, delta %.6e\n", rec8.t.size(), e8, d8);
  std::printf("estimator: 2-day record at 1 s (%zu samples): %.3f s, delta %.6e\n", dense.t.size(), ed, dd);
  return std::abs(d8 - 1e-4) < 1e-6 && std::abs(dd - 1e-4) < 1e-6 ? 0 : 1;
}
