// Benchmark: the gyrocompass stability chart over a 150 × 155 (ω, μ) grid (23 250 points) on all cores, and
// the single-core rate on a 3 000-point subset, with DOP853 (the default) and with the Taylor driver (issue 13:
// the generated kernel of the fundamental-matrix ODE), whose verdicts must agree. Prints points per second per
// core; fails (exit 1) if the full chart takes more than a minute ("seconds, not minutes").
//
//   bench_stability_chart [threads]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "gyro/analysis/resonance.hpp"
#include "gyro/generated/taylor_kernels.hpp"
#include "gyro/ode/taylor.hpp"

int main(int argc, char** argv) {
  const unsigned threads = argc > 1 ? unsigned(std::atoi(argv[1])) : std::max(1u, std::thread::hardware_concurrency());
  const gyro::GyrocompassParams<double> base{1.0, 0.3, 0.8, 0.0, 1.0};  // nondimensional (g = 1)
  const auto seconds = [](auto t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };

  auto t0 = std::chrono::steady_clock::now();
  const auto one = gyro::stability_chart(base, {0.2, 2.0, 150}, {0.0, 0.3, 20}, 1);
  const double s1 = seconds(t0);
  std::printf("single core: %zu points in %.3f s = %.0f points/s/core\n", one.size(), s1, double(one.size()) / s1);
  t0 = std::chrono::steady_clock::now();
  const auto taylor = gyro::stability_chart(base, {0.2, 2.0, 150}, {0.0, 0.3, 20}, 1,
                                            gyro::BasicFloquetOptions<gyro::TaylorOptions>{});
  const double st = seconds(t0);
  long differ = 0;
  for (std::size_t i = 0; i < one.size(); ++i) differ += taylor[i].stability != one[i].stability;
  std::printf("single core, Taylor driver: %.3f s = %.0f points/s/core (%.2f x DOP853's); %ld verdicts differ\n", st,
              double(taylor.size()) / st, s1 / st, differ);

  t0 = std::chrono::steady_clock::now();
  const auto all = gyro::stability_chart(base, {0.2, 2.0, 150}, {0.0, 0.3, 155}, threads);
  const double sa = seconds(t0);
  long unstable = 0;
  for (const auto& p : all) unstable += p.stability != gyro::Stability::stable;
  std::printf("%u threads: %zu points in %.3f s = %.0f points/s, %.0f points/s/core; %ld unstable\n", threads,
              all.size(), sa, double(all.size()) / sa, double(all.size()) / sa / threads, unstable);
  return sa < 60 ? 0 : 1;
}
