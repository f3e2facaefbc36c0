#include "gyro/models/horizon_compass.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "gyro/models/horizon_observables.hpp"

#include "support/matchers.hpp"

// The generic model checks (finite RHS, long double against double, |r|² conserved by the RHS, the
// capabilities, every member in both scalar types, bad parameters) are in tests/models/conformance_test.cpp.

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::AnyBaseTrajectory;
using gyro::deg;
using gyro::EarthParameters;
using gyro::HorizonCompass;
using gyro::HorizonCompassParameters;
using gyro::Route;

namespace {

const EarthParameters kEarth{};
constexpr double kDay = 86400;
constexpr double kArcsec = std::numbers::pi / (180 * 3600);

struct Extremes {
  double tilt = 0, azimuth = 0, norm_r = 0, h_dot_r = 0;
  long outputs = 0;
};

/// Runs a compass from `x0` over [0, t_end] and records the largest |tilt|, |azimuth error| and monitors.
template <class S, class Base>
Extremes run(const HorizonCompass<S, Base>& c, const typename HorizonCompass<S, Base>::State& x0, double t_end,
             double rtol = 1e-12) {
  Extremes ex;
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = rtol;
  opt.dt_out = 60;
  ex.outputs = gyro::integrate_horizon(
      c, 0, x0, t_end,
      [&](S t, const auto& x) {
        const auto o = gyro::horizon_observables(c.base().sample(t), x);
        ex.tilt = std::max(ex.tilt, double(std::hypot(o.tilt_n, o.tilt_e)));
        ex.azimuth = std::max(ex.azimuth, double(std::abs(o.azimuth_error)));
        const auto [m1, m2] = c.monitors(x);
        ex.norm_r = std::max(ex.norm_r, double(std::abs(m1)));
        ex.h_dot_r = std::max(ex.h_dot_r, double(std::abs(m2)));
      },
      opt);
  return ex;
}

template <class S = double>
HorizonCompass<S> ideal_on(AnyBaseTrajectory<S> base, HorizonCompassParameters p = {}) {
  return HorizonCompass<S>(p, std::move(base));
}

}  // namespace

TEST_CASE("the ideal compass started by (1.5) keeps r = r1 over a day on every manoeuvre", "[models][horizon]") {
  // The ideal property (1.6): with (1.5) the exact solution has zero tilt and azimuth error, so what is
  // measured is the integration error. DOP853 at rtol 1e-12 over ~17 Schuler periods (~5e3 steps) keeps the
  // state error ~1e-11; 1e-9 rad is the acceptance bound of issue 6.
  constexpr double kIdealTol = 1e-9;
  const gyro::GeoPoint start{deg(60), deg(30)};
  struct Case {
    const char* name;
    AnyBaseTrajectory<double> base;
  };
  const Case cases[] = {
      {"rest", gyro::at_rest<double>(kEarth, start)},
      {"rhumb line", gyro::straight_run<double>(kEarth, start, deg(45), 15, Route::rhumb_line)},
      {"great circle", gyro::straight_run<double>(kEarth, start, deg(60), 15, Route::great_circle)},
      {"speed change", gyro::speed_change<double>(kEarth, start, deg(90), 5, 15, 3600, 600)},
      {"turn", gyro::turn<double>(kEarth, start, deg(0), 10, 3600, deg(120), deg(1))},
      {"circulation", gyro::circulation<double>(kEarth, start, deg(0), 10, deg(0.5))},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const auto compass = ideal_on(c.base);
    const auto ex = run(compass, compass.ideal_start(0), kDay);
    CHECK(ex.outputs == 1441);
    CHECK(ex.tilt < kIdealTol);
    CHECK(ex.azimuth < kIdealTol);
    CHECK(ex.norm_r < 1e-13);   // |r| is a first integral; DOP853 keeps it to ~1e-14 per day
    CHECK(ex.h_dot_r < 1e-12);  // H·r = 0 is invariant
  }
}

namespace {
/// A simulator's own trajectory, written out by hand: the base moving east along the equator at 20 m/s
/// (inertial rate U + V/R about z), with a slow sinusoidal north-south sway of 2 km amplitude.
struct SwayingEquatorRun {
  using Scalar = double;
  double U = 7.292115e-5, R = 6.371e6, V = 20, amp = 2000.0 / 6.371e6, nu = 2 * std::numbers::pi / 3000;
  gyro::BaseSample<double> sample(double t) const {
    const double w = U + V / R, L = w * t, p = amp * std::sin(nu * t);
    const double dp = amp * nu * std::cos(nu * t), ddp = -amp * nu * nu * std::sin(nu * t);
    const double cp = std::cos(p), sp = std::sin(p), c = std::cos(L), s = std::sin(L);
    const gyro::Vector3<double> r1(cp * c, cp * s, sp);
    const gyro::Vector3<double> r_p(-sp * c, -sp * s, cp), r_L(-cp * s, cp * c, 0);
    const gyro::Vector3<double> r_pp = -r1, r_pL(sp * s, -sp * c, 0), r_LL(-cp * c, -cp * s, 0);
    return {r1, r_p * dp + r_L * w, r_pp * dp * dp + 2.0 * r_pL * dp * w + r_LL * w * w + r_p * ddp};
  }
};
}  // namespace

TEST_CASE("a compass on a simulator's own trajectory type keeps the ideal property", "[models][horizon]") {
  // The trajectory is the template argument itself (no type erasure); as for the built-in ones, 1e-9.
  const HorizonCompass<double, SwayingEquatorRun> c(HorizonCompassParameters{}, SwayingEquatorRun{});
  Extremes ex = run(c, c.ideal_start(0), kDay);
  CHECK(ex.tilt < 1e-9);
  CHECK(ex.azimuth < 1e-9);
  HorizonCompassParameters p;
  p.delta = 1e-3;  // and the sway does disturb an imbalanced compass (the test can fail)
  const HorizonCompass<double, SwayingEquatorRun> d(p, SwayingEquatorRun{});
  CHECK(run(d, d.ideal_start(0), kDay / 4).tilt > 1e-7);
}

TEST_CASE("a 1 % detuned compass loses the ideal property at the arcminute level", "[models][horizon]") {
  // Detuning ε gives ṙ(0) = (1 + ε) ṙ1 instead of (1.5): a Schuler oscillation of w amplitude ε|v1|, i.e. an
  // azimuth amplitude ~ε = 0.01 rad and a tilt ~ε|v1|/ω_s = 0.01·U cos φ/√(g/R) ≈ 3e-4 rad at 60°.
  HorizonCompassParameters p;
  p.detuning = 0.01;
  const auto compass = ideal_on<double>(gyro::at_rest<double>(kEarth, {deg(60), 0}), p);
  const auto ex = run(compass, compass.ideal_start(0), kDay / 4);
  CHECK(ex.tilt > 60 * kArcsec);
  CHECK(ex.azimuth > 60 * kArcsec);
  const double v1 = kEarth.rotation_rate * std::cos(deg(60));
  const double ws = std::sqrt(kEarth.gravity / kEarth.radius);
  // Linear theory: the oscillation ρ_osc = ε|v1|/ω_s about the static offset ρ_s = ε (R/g)|dv1/dt| =
  // ε (R/g) U² sin φ cos φ (u settles at v1/(1 + ε)); its plane turns at U sin φ (Foucault), so over 6 h
  // the largest |ρ| lies between ρ_osc and ρ_osc + 2ρ_s (1 % slack for the θv1 term and nonlinearity).
  const double rho_osc = 0.01 * v1 / ws;
  const double rho_s = 0.01 * kEarth.radius / kEarth.gravity * v1 * kEarth.rotation_rate * std::sin(deg(60));
  CHECK(ex.tilt > 0.99 * rho_osc);
  CHECK(ex.tilt < 1.01 * (rho_osc + 2 * rho_s));
  CHECK_THAT(ex.azimuth, WithinAbs(0.01, 0.1 * 0.01));  // w = ε v1 turns ⊥ v1 within 6 h: azimuth amplitude ε (10 %)
}

TEST_CASE("a variable metacentric height keeps the ideal property only with the moment (ȧ/a)H", "[models][horizon]") {
  HorizonCompassParameters p;
  p.height_variation = 0.2;  // a(t) = a (1 + 0.2 sin(2π t / 600 s))
  p.height_variation_period = 600;
  const auto base = gyro::straight_run<double>(kEarth, {deg(45), 0}, deg(30), 10);
  p.compensate_height_rate = true;
  const auto with = ideal_on<double>(base, p);
  const auto ex_with = run(with, with.ideal_start(0), kDay / 4);
  CHECK(ex_with.tilt < 1e-9);  // as the ideal compass, 6 h
  CHECK(ex_with.azimuth < 1e-9);
  p.compensate_height_rate = false;
  const auto without = ideal_on<double>(base, p);
  const auto ex_without = run(without, without.ideal_start(0), kDay / 4);
  CHECK(ex_without.azimuth > 10 * kArcsec);  // H no longer follows amR r × ṙ1: the vertical wanders
}

TEST_CASE("the imbalanced compass keeps |r| = 1 and H·r = 0", "[models][horizon]") {
  HorizonCompassParameters p;
  p.delta = 1e-3;
  const auto compass = ideal_on<double>(gyro::speed_change<double>(kEarth, {deg(50), 0}, deg(90), 2, 12, 600, 300), p);
  const auto ex = run(compass, compass.tilted_start(0, 1e-3, -5e-4), kDay / 2);
  // sampled every 60 s from DOP853's 7th-order dense output, whose error is of the order of the tolerance
  // (rtol 1e-12) on each component: |r| - 1 and H·r/|H| are that small (measured 1.2e-12 for H·r at
  // interpolated times, 7.5e-17 at step ends), where a model that breaks either invariant drifts linearly to
  // ~1e-6 over half a day
  CHECK(ex.norm_r < 1e-11);
  CHECK(ex.h_dot_r < 1e-11);
  CHECK(ex.azimuth > 1e-5);  // it is disturbed (the test is not vacuous)
}

TEST_CASE("the quasi-steady start of an imbalanced compass excites no oscillation of order δ", "[models][horizon]") {
  // With (1.5) the imbalanced compass starts off its forced state w = δ tan φ v1 (fixed base): a Schuler
  // oscillation of azimuth amplitude ~δ tan φ appears once the pulsation turns it ⊥ v1. steady_start puts
  // w and the small tilt ρ = -(R/g) dw/dt there (without ρ a sin φ/17 = 5 % remainder is left); what is left
  // is of relative order (U/ω_s)² sin² φ = 2.6e-3 at 60° (measured 2.6e-3; it scales with δ).
  HorizonCompassParameters p;
  p.delta = 1e-3;
  const auto compass = ideal_on<double>(gyro::at_rest<double>(kEarth, {deg(60), 0}), p);
  const auto from_15 = run(compass, compass.ideal_start(0), kDay / 2);
  const auto from_steady = run(compass, compass.steady_start(0), kDay / 2);
  CHECK(from_15.azimuth > 0.3 * 1e-3 * std::tan(deg(60)));
  CHECK(from_steady.azimuth < 4e-3 * from_15.azimuth);
}

TEST_CASE("the compass integrates in long double and agrees with double", "[models][horizon][long double]") {
  const auto base_d = gyro::straight_run<double>(kEarth, {deg(40), 0}, deg(20), 10);
  const auto base_l = gyro::straight_run<long double>(kEarth, {deg(40), 0}, deg(20), 10);
  HorizonCompassParameters p;
  p.delta = 5e-4;
  const HorizonCompass<double> cd(p, base_d);
  const HorizonCompass<long double> cl(p, base_l);
  double az_d = 0;
  long double az_l = 0;
  gyro::HorizonIntegrationOptions opt;
  opt.dt_out = 3600;
  gyro::integrate_horizon(
      cd, 0, cd.tilted_start(0, 1e-3, 0), 7200,
      [&](double t, const auto& x) { az_d = gyro::horizon_observables(cd.base().sample(t), x).azimuth_error; }, opt);
  opt.rtol = 1e-15;
  gyro::integrate_horizon(
      cl, 0, cl.tilted_start(0, 1e-3L, 0), 7200,
      [&](long double t, const auto& x) { az_l = gyro::horizon_observables(cl.base().sample(t), x).azimuth_error; },
      opt);
  CHECK_THAT(az_d, WithinAbs(double(az_l), 1e-10));  // double at rtol 1e-12 over 1.4 Schuler periods
  CHECK(std::abs(az_d) > 1e-5);
}

TEST_CASE("a multi-day run at one-minute output reports every minute", "[models][horizon]") {
  // (Its run time is measured in bench/, not asserted here.)
  HorizonCompassParameters p;
  p.delta = 1e-4;
  const auto compass = ideal_on<double>(gyro::at_rest<double>(kEarth, {deg(55), 0}), p);
  const auto ex = run(compass, compass.tilted_start(0, 1e-3, 0), 3 * kDay, 1e-10);
  CHECK(ex.outputs == 3 * 1440 + 1);
}

namespace {
/// (3.2) in the variables (v, r): v̇ = f - r [v² ± r·f], ṙ = v; sign +1 is the corrected bracket.
struct Eq32 {
  using Scalar = double;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<double, 6, 1>;
  gyro::ShipTrajectory<double> base;
  double sign;
  void rhs(double t, const State& x, State& dx) const {
    const auto b = base.sample(t);
    const gyro::Vector3<double> v = x.head<3>(), r = x.tail<3>();
    const gyro::Vector3<double> f = b.a1 + kEarth.gravity / kEarth.radius * b.r1;
    dx.head<3>() = f - r * (v.squaredNorm() + sign * r.dot(f));
    dx.tail<3>() = v;
  }
};
}  // namespace

TEST_CASE("(3.2) keeps |r| = 1 only with the bracket [v² + r·f] (the printed minus is a slip)",
          "[models][horizon][slip]") {
  // d(r·v)/dt = v² + r·v̇ = (1 - |r|²) v² + r·f (1 ∓ |r|²): zero with the + sign on |r| = 1, 2 r·f ≈ 2g/R
  // with the printed minus, so |r| leaves 1 at once. The corrected form also reproduces (1.2): r(t) of both
  // agree to the integration error (rtol 1e-12, one hour).
  const auto base = gyro::straight_run<double>(kEarth, {deg(50), 0}, deg(30), 10);
  const auto b0 = base.sample(0);
  const auto [e, n] = gyro::local_east_north<double>(b0.r1);
  Eq32::State x0;
  const gyro::Vector3<double> r0 = (b0.r1 + 1e-4 * n).normalized();
  x0 << b0.v1 - r0 * r0.dot(b0.v1), r0;  // v ⊥ r
  gyro::Dop853Options opt;
  opt.tolerances.rtol = 1e-12;
  opt.tolerances.atol = 1e-16;
  const auto good = gyro::integrate_dop853(Eq32{base, +1}, 0.0, x0, 3600.0, gyro::NoObserver{}, opt);
  const auto bad = gyro::integrate_dop853(Eq32{base, -1}, 0.0, x0, 3600.0, gyro::NoObserver{}, opt);
  CHECK_THAT(good.x.tail<3>().norm(), WithinAbs(1, 1e-12));
  CHECK(std::abs(bad.x.tail<3>().norm() - 1) > 1e-3);
  const HorizonCompass<double> c(HorizonCompassParameters{}, base);
  const auto amR = c.parameters().amR();
  HorizonCompass<double>::State y0;
  y0 << amR * r0.cross(x0.head<3>()), r0;  // H = amR r × v (1.3)
  const auto ref = gyro::integrate_dop853(c, 0.0, y0, 3600.0, gyro::NoObserver{}, opt);
  // |Δr| < 1e-10 in the 2-norm: entrywise 5e-11 (< 1e-10/√3) is at least as strict
  CHECK_THAT(Eigen::Vector3d(ref.x.tail<3>()), gyro::testing::IsApprox(Eigen::Vector3d(good.x.tail<3>()), 5e-11));
}

TEST_CASE("(3.3) holds with θ = -u·ρ/k (the printed sign is a slip)", "[models][horizon][slip]") {
  // v ⊥ r with r = ρ + k r1, v = u + θ r1 gives ρ·u + kθ = 0. Checked on a disturbed compass state.
  HorizonCompassParameters p;
  p.delta = 1e-3;
  const auto base = gyro::straight_run<double>(kEarth, {deg(50), 0}, deg(30), 10);
  const HorizonCompass<double> c(p, base);
  gyro::HorizonIntegrationOptions opt;
  double worst = 0, worst_printed = 0, theta_max = 0;
  gyro::integrate_horizon(
      c, 0, c.tilted_start(0, 3e-3, -2e-3), 7200,
      [&](double t, const auto& x) {
        const auto b = base.sample(t);
        const gyro::Vector3<double> H = x.template head<3>(), r = x.template tail<3>();
        const gyro::Vector3<double> v = H.cross(r) / p.amR();
        const double k = r.dot(b.r1), theta = v.dot(b.r1);
        const gyro::Vector3<double> rho = r - k * b.r1, u = v - theta * b.r1;
        const double scale = u.norm() * rho.norm();  // |θ| ≤ |u||ρ|/k
        worst = std::max(worst, std::abs(theta + u.dot(rho) / k) / scale);
        worst_printed = std::max(worst_printed, std::abs(theta - u.dot(rho) / k) / scale);
        theta_max = std::max(theta_max, std::abs(theta));
      },
      opt);
  CHECK(worst < 1e-9);         // H·r = 0 holds to ~1e-15, relative to |u||ρ| ~ 1e-7
  CHECK(worst_printed > 0.5);  // +u·ρ/k is wrong by 2|θ|
  CHECK(theta_max > 1e-8);     // θ is not trivially zero
}

TEST_CASE("integrate_horizon refuses bad spans and reports its outputs", "[models][horizon][errors]") {
  const auto base = gyro::at_rest<double>(kEarth, {deg(45), 0});
  const auto c = ideal_on<double>(base);
  const auto noop = [](double, const auto&) {};
  CHECK_THROWS_WITH(gyro::integrate_horizon(c, 0, c.ideal_start(0), -10, noop),
                    Contains("t_end: expected t_end >= t0"));
  gyro::HorizonIntegrationOptions bad;
  bad.dt_out = 0;
  CHECK_THROWS_WITH(gyro::integrate_horizon(c, 0, c.ideal_start(0), 10, noop, bad), Contains("dt_out"));
  CHECK_THROWS_WITH(gyro::integrate_horizon(c, 0, c.ideal_start(0), std::nan(""), noop), Contains("t_end"));
  long calls = 0;
  CHECK(gyro::integrate_horizon(c, 5, c.ideal_start(5), 5, [&](double, const auto&) { ++calls; }) == 1);
  CHECK(calls == 1);  // an empty span reports its start once
  calls = 0;
  gyro::HorizonIntegrationOptions opt;
  opt.dt_out = 60;
  CHECK(gyro::integrate_horizon(
            c, 0, c.ideal_start(0), 150, [&](double, const auto&) { ++calls; }, opt) == 4);
  CHECK(calls == 4);  // 0, 60, 120 and t_end = 150
}
