// Floquet stability of the double-rotor gyrocompass of seed 001 with gyro::core alone (Eigen, DOP853).
// At the paper's example (p/ω = 2.5 lies in the main parametric resonance) the zero solution is unstable
// with a real multiplier pair; far from it (p/ω = 0.3) it is stable. Exits non-zero otherwise.
#include <cstdio>
#include <gyro/analysis/floquet.hpp>
#include <gyro/version.hpp>
#include <gyro/models/gyrocompass.hpp>

int main() {
  using gyro::Gyrocompass;
  auto q = Gyrocompass<double>::params_of(gyro::GyrocompassPhysical{});
  int failures = 0;
  for (const double ratio : {2.5, 0.3}) {
    q.p = ratio * q.omega;
    const auto r = gyro::floquet(Gyrocompass<double>(q));
    const bool stable = r.stability == gyro::Stability::stable;
    std::printf("gyro %s core: p/omega = %.1f  max |lambda| = %.6f  %s\n", gyro::kVersion, ratio,
                static_cast<double>(r.max_abs_multiplier), stable ? "stable" : "unstable");
    failures += (ratio == 2.5) == stable;
  }
  return failures;
}
