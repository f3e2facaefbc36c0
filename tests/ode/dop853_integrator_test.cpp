// Dop853Integrator: what only DOP853's resumable integrator does (agreement with integrate_dop853, save and
// restore); the promises all three integrators share are in integrator_conformance_test.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/solve.hpp"
#include "gyro/ode/dop853.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using gyro::testing::IsApprox;

namespace {

using Osc = gyro::testing::HarmonicOscillator<>;
using Gyro = gyro::CardanGyro<double>;

gyro::Dop853Options tight() {
  gyro::Dop853Options o;
  o.tolerances = {1e-10, 1e-12, {}};
  return o;
}

// the released Cardan gyro (fast nutation, slow precession) over a few hundred nutation cycles
const Gyro kGyro(gyro::CardanParameters{.omega = 1.0, .Omega = 1e3});
const Gyro::State kX0 = gyro::CardanInitial::released(0.3, 0.2).state(kGyro);

}  // namespace

TEST_CASE("many advance_to calls give the same numbers as one integrate_dop853 run", "[ode][dop853][integrator]") {
  // The output times only read the dense output, so the steps are those of one run to t_end: bit for bit.
  const double t_end = 2.0, dt = 0.01;
  gyro::Dop853Options o = tight();
  o.output = gyro::OutputSchedule::uniform(dt);
  std::vector<Gyro::State> expected;
  const auto ref = gyro::integrate_dop853(kGyro, 0.0, kX0, t_end, [&](double, const Gyro::State& x) { expected.push_back(x); }, o);

  gyro::Dop853Integrator<Gyro> in(kGyro, tight());
  in.reset(0.0, kX0);
  in.set_stop_time(t_end);
  std::vector<Gyro::State> got{in.state()};
  for (int k = 1; k * dt < t_end; ++k) got.push_back(in.advance_to(k * dt));
  got.push_back(in.advance_to(t_end));
  REQUIRE(got.size() == expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) REQUIRE(got[k] == expected[k]);
  CHECK(in.time() == t_end);
  CHECK(in.stats().steps == ref.stats.steps);
  CHECK(in.stats().rhs_evals > ref.stats.steps * 12);  // dense output counted too
}

TEST_CASE("save and restore continue bit for bit", "[ode][dop853][integrator]") {
  gyro::Dop853Integrator<Gyro> in(kGyro, tight());
  in.reset(0.0, kX0);
  in.set_stop_time(4.0);
  const auto x_mid = in.advance_to(1.234);
  const auto bytes = in.save();
  const auto straight = in.advance_to(4.0);
  const auto steps = in.stats().steps;

  gyro::Dop853Integrator<Gyro> other(kGyro, tight());
  other.reset(0.0, Gyro::State::Zero());
  other.restore(bytes);
  CHECK(other.dense(1.234) == x_mid);  // the last step's dense output came along
  CHECK(other.advance_to(4.0) == straight);
  CHECK(other.stats().steps == steps);

  auto bad = bytes;
  bad[0] = 'x';
  CHECK_THROWS_WITH(other.restore(bad), Contains("saved state"));
  bad = bytes;
  bad.pop_back();
  CHECK_THROWS_WITH(other.restore(bad), Contains("truncated"));
  gyro::Dop853Integrator<Osc> osc(Osc{}, tight());
  CHECK_THROWS_WITH(osc.restore(bytes), Contains("saved state"));
}

