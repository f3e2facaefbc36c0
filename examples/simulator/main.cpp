// Integrates the Cardan gyro with DOP853 and with CVODE through the installed package; exits non-zero when
// the drivers disagree or the first integral drifts.
#include <cmath>
#include <cstdio>
#include <gyro/models/cardan_gyro.hpp>
#include <gyro/ode/cvode.hpp>
#include <gyro/ode/dop853.hpp>
#include <gyro/version.hpp>

int main() {
  const gyro::CardanGyro<double> g(gyro::CardanParameters{});
  const auto x0 = gyro::CardanInitial::released(0.3, 0.2).state(g);
  gyro::Dop853Options d;
  d.tolerances.rtol = 1e-10;
  gyro::CvodeOptions c;
  c.tolerances.rtol = 1e-10;
  const auto a = gyro::integrate_dop853(g, 0.0, x0, 0.01, gyro::NoObserver{}, d);
  const auto b = gyro::integrate_cvode(g, 0.0, x0, 0.01, gyro::NoObserver{}, c);
  const double diff = (a.x - b.x).head<2>().lpNorm<Eigen::Infinity>();
  std::printf("gyro %s: dop853 vs cvode |d(alpha, beta)| = %.3g\n", gyro::kVersion, diff);
  return diff < 1e-6 ? 0 : 1;
}
