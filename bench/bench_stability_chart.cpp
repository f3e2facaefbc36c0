// Benchmark: the gyrocompass stability chart over a 150 × 155 (ω, μ) grid (23 250 points) on all cores, and
// the single-core rate on a 3 000-point subset. Prints points per second per core; fails (exit 1) if the full
// chart takes more than a minute ("seconds, not minutes").
//
//   bench_stability_chart [threads]

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "gyro/analysis/resonance.hpp"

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
  const auto all = gyro::stability_chart(base, {0.2, 2.0, 150}, {0.0, 0.3, 155}, threads);
  const double sa = seconds(t0);
  long unstable = 0;
  for (const auto& p : all) unstable += p.stability != gyro::Stability::stable;
  std::printf("%u threads: %zu points in %.3f s = %.0f points/s, %.0f points/s/core; %ld unstable\n", threads,
              all.size(), sa, double(all.size()) / sa, double(all.size()) / sa / threads, unstable);
  return sa < 60 ? 0 : 1;
}
