// The Earth scenario of `gyro cardan --scenario earth` (released push), integrated directly for
// [seconds] (default one sidereal day, ~9.3e7 nutation cycles: minutes) and with the averaged driver;
// prints both final first-kind marked points and their distance. Opt-in: ctest -L bench -R earth.
//   usage: earth_day [seconds]

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gyro/analysis/marked_point_averaging.hpp"

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::atof(argv[1]) : 86164.0905;
  const gyro::CardanGyro<double> g(gyro::CardanInertias::earth_instrument().parameters());
  const auto ic = gyro::CardanInitial::released(0.3, 0.2);

  gyro::Dop853Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-13;
  o.max_steps = 100'000'000'000L;
  gyro::MarkedPoint<double> last{};
  long n = 0;
  const auto r = gyro::integrate_dop853(gyro::marked_point_events(g), 0.0, ic.state(g), t_end,
                                        gyro::observe([](double, const auto&) {},
                                                      [&](const gyro::Event<double, 4>& e) {
                                                        const auto m = gyro::to_marked_point(g, e);
                                                        if (m.kind == gyro::MarkKind::first) last = m, ++n;
                                                      }),
                                        o);
  std::printf("direct:   %ld first-kind points, last t = %.6f s, alpha = %.12f, beta = %.12f; %ld steps, %.1f s\n", n,
              last.t, last.alpha, last.beta, r.stats.steps, r.stats.wall_seconds);
  const auto a = gyro::marked_point_average(g, ic, t_end);
  std::printf(
      "averaged: last t = %.6f s, alpha = %.12f, beta = %.12f; %ld macro steps, %ld cycles integrated, %.3f s\n",
      a.final_point.t, a.final_point.alpha, a.final_point.beta, a.macro_steps, a.micro_cycles, a.wall_seconds);
  const double d = std::hypot(a.final_point.alpha - last.alpha, a.final_point.beta - last.beta);
  std::printf("distance %.3g rad, time difference %.3g s, speed-up %.0f\n", d, a.final_point.t - last.t,
              r.stats.wall_seconds / a.wall_seconds);
  return d < 1e-4 ? 0 : 1;
}
