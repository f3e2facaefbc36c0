#include "gyro/analysis/horizon_analysis.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/ode/dop853.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::deg;
using gyro::EarthParameters;
using gyro::HorizonCompass;
using gyro::HorizonCompassParameters;

static_assert(gyro::OdeModel<gyro::LinearHorizonCompass<double>>);
static_assert(gyro::OdeModel<gyro::ImbalanceEllipseModel<double>>);
template class gyro::LinearHorizonCompass<long double, gyro::ShipTrajectory<long double>>;  // every member compiles
template class gyro::ImbalanceEllipseModel<long double, gyro::ShipTrajectory<long double>>;

namespace {

const EarthParameters kEarth{};
constexpr double kDay = 86400;
constexpr double kPi = std::numbers::pi;
const double kArcmin = deg(1.0 / 60);

struct Record {
  std::vector<double> t, tilt_n, tilt_e, az;
};

/// The nonlinear compass on `base` from a tilted start (or the quasi-steady start), sampled every dt.
template <class Base>
Record simulate(const Base& base, double delta, double tilt_n, double tilt_e, double t_end, double dt = 60,
                bool steady = false) {
  HorizonCompassParameters p;
  p.delta = delta;
  const HorizonCompass<double, Base> c(p, base);
  Record rec;
  gyro::HorizonIntegrationOptions opt;
  opt.dt_out = dt;
  opt.rtol = 1e-11;
  const auto x0 = steady ? c.steady_start(0) : c.tilted_start(0, tilt_n, tilt_e);
  gyro::integrate_horizon(
      c, 0, x0, t_end,
      [&](double t, const auto& x) {
        const auto o = gyro::horizon_observables(c.base().sample(t), x);
        rec.t.push_back(t);
        rec.tilt_n.push_back(o.tilt_n);
        rec.tilt_e.push_back(o.tilt_e);
        rec.az.push_back(o.azimuth_error);
      },
      opt);
  return rec;
}

/// Mean period from the upward zero crossings of y(t) (linear interpolation: at a crossing of a sinusoid the
/// curvature vanishes, so the interpolation error is O(dt³) — ~1e-3 s at dt = 10 s).
double period_from_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> up;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (y[i - 1] < 0 && y[i] >= 0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]));
  REQUIRE(up.size() >= 3);
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

gyro::TwoToneFit fit_pulsation(const Record& r, double latitude) {
  const double ws = std::sqrt(kEarth.gravity / kEarth.radius), Us = kEarth.rotation_rate * std::sin(latitude);
  return gyro::fit_two_tone(r.t, r.az, ws, 0.02, 0.05 * Us, 3 * Us);
}

}  // namespace

TEST_CASE("the constants of (6.6) and (6.7) are 2π/U = 23.934 h, g/(2RU²) = 144.8 and √(g/R)/U = 17.0",
          "[analysis][horizon]") {
  const double U = kEarth.rotation_rate, R = kEarth.radius, g = kEarth.gravity;
  CHECK_THAT(2 * kPi / U / 3600, WithinAbs(23.934, 5e-4));
  CHECK_THAT(g / (2 * R * U * U), WithinAbs(144.8, 0.05));
  CHECK_THAT(std::sqrt(g / R) / U, WithinAbs(17.02, 0.005));
  // (6.6) in hours with the exact constants is the printed formula with 23.934 and 144.8
  const double phi = deg(60), delta = 3e-4;
  const double formula_h = 2 * kPi / U / 3600 / std::abs(std::sin(phi) + g / (2 * R * U * U) * delta / std::cos(phi));
  CHECK_THAT(gyro::imbalance_pulsation_period(kEarth, phi, delta) / 3600, WithinRel(formula_h, 1e-14));
  CHECK(gyro::pulsation_node_spacing(kEarth, phi, delta) == gyro::imbalance_pulsation_period(kEarth, phi, delta) / 2);
}

TEST_CASE("inverting (6.6) with the printed 24 h and 144 biases δ by about 1e-5", "[analysis][horizon][slip]") {
  // Physics notes §3: the rounded constants bias an inverted δ by ~1e-5. The exact T inverted with the
  // printed formula: 24/T_h = sin φ + 144 δ'/cos φ.
  for (double lat : {45.0, 60.0}) {
    const double phi = deg(lat), delta = 1e-4;
    const double T_h = gyro::imbalance_pulsation_period(kEarth, phi, delta) / 3600;
    const double delta_printed = (24 / T_h - std::sin(phi)) * std::cos(phi) / 144;
    const double delta_exact = gyro::delta_from_pulsation_period(kEarth, phi, T_h * 3600);
    CHECK_THAT(delta_exact, WithinRel(delta, 1e-12));  // the exact inversion is the inverse
    CHECK(delta_printed - delta > 5e-6);
    CHECK(delta_printed - delta < 2e-5);
  }
}

TEST_CASE("on a fixed base at the equator the tilt oscillates at 2π√(R/g) across v1 and 2π/√(g/R - v1²) along it",
          "[analysis][horizon][schuler]") {
  // At the equator the horizontal axes do not turn about r1 (U sin φ = 0), so a tilt north (⊥ v1) and a
  // tilt east (∥ v1) are separate modes. Tolerance 1e-7: crossings are timed to ~1e-3 s over ~10 periods
  // (2e-8) and the amplitude 1e-4 rad shifts the frequency by O(1e-8) (measured: 7e-10); the θv1 term lengthens the
  // east one by 1/√(1 - U²R/g) - 1 = 1.73e-3 (the 0.17 % of the physics notes; 0.17 % cos² φ elsewhere).
  constexpr double kPeriodTol = 1e-7;
  const auto base = gyro::at_rest<double>(kEarth, {0, 0});
  const double Ts = gyro::schuler_period(kEarth);
  const double Ts_along = gyro::schuler_period_along_v1(kEarth, kEarth.rotation_rate);
  const Record north = simulate(base, 0, 1e-4, 0, 10 * Ts, 10);
  const Record east = simulate(base, 0, 0, 1e-4, 10 * Ts, 10);
  CHECK_THAT(Ts / 60, WithinAbs(84.39, 0.01));
  CHECK_THAT(period_from_crossings(north.t, north.tilt_n) / Ts, WithinAbs(1, kPeriodTol));
  CHECK_THAT(period_from_crossings(east.t, east.tilt_e) / Ts_along, WithinAbs(1, kPeriodTol));
  CHECK(period_from_crossings(east.t, east.tilt_e) / Ts - 1 > 1.6e-3);  // the refinement is needed
}

TEST_CASE("on a fixed base the azimuth pulsates with period 2π/(U sin φ) around the refined Schuler frequency",
          "[analysis][horizon][pulsation]") {
  // The azimuth record of a tilted start is two lines at ω̄ ± Ω. Acceptance (issue 6): T within 1e-3 of
  // 2π/(U sin φ) and the Schuler period within 1e-3 of 2π√(R/g). With the θv1 term both are sharper:
  // ω̄ = (√(g/R) + √(g/R - v1²))/2 and the half split √((U sin φ)² + κ²); a 3-day noiseless record fixes the
  // frequencies to ~1e-5 relative (fit standard error 1.5e-5 of Ω, from the O(α²) residual).
  for (double lat : {30.0, 45.0, 60.0, 75.0}) {
    INFO("latitude " << lat);
    const double phi = deg(lat);
    const Record r = simulate(gyro::at_rest<double>(kEarth, {phi, 0}), 0, kArcmin, 0, 3 * kDay);
    const auto f = fit_pulsation(r, phi);
    const double T = 2 * kPi / f.half_difference;
    CHECK_THAT(T / gyro::fixed_base_pulsation_period(kEarth, phi), WithinAbs(1, 1e-3));
    CHECK_THAT(f.half_difference / gyro::refined_pulsation_rate(kEarth, phi, 0), WithinAbs(1, 3e-5));
    const auto modes = gyro::schuler_modes(kEarth, kEarth.rotation_rate * std::cos(phi));
    CHECK_THAT((2 * kPi / f.mean) / gyro::schuler_period(kEarth), WithinAbs(1, 1e-3));
    CHECK_THAT(f.mean / modes.mean(), WithinAbs(1, 2e-6));
  }
}

TEST_CASE("with imbalance the pulsation period follows (6.6) over 30-75 deg and |δ| from 1e-5 to 1e-3",
          "[analysis][horizon][pulsation]") {
  // (6.6) is first order in δ; the nonlinear model (6.1) departs from it by O(δ) relative (worst seen:
  // 4e-3 at 75°, δ = -1e-3). Acceptance (issue 6): 1e-2 relative.
  constexpr double kFormulaTol = 1e-2;
  double worst = 0;
  for (double lat : {30.0, 45.0, 60.0, 75.0})
    for (double delta : {1e-5, -1e-5, 1e-4, -1e-4, 1e-3, -1e-3}) {
      INFO("latitude " << lat << ", delta " << delta);
      const double phi = deg(lat);
      const Record r = simulate(gyro::at_rest<double>(kEarth, {phi, 0}), delta, kArcmin, 0, 3 * kDay);
      const double T = 2 * kPi / fit_pulsation(r, phi).half_difference;
      const double T66 = gyro::imbalance_pulsation_period(kEarth, phi, delta);
      CHECK_THAT(T / T66, WithinAbs(1, kFormulaTol));
      worst = std::max(worst, std::abs(T / T66 - 1));
      if (std::abs(delta) == 1e-3)  // and the imbalance is seen: T moves by > 10 % from the δ = 0 period
        CHECK(std::abs(T / gyro::fixed_base_pulsation_period(kEarth, phi) - 1) > 0.1);
    }
  CHECK(worst < 5e-3);
}

TEST_CASE("nodes of the azimuth pulsation recur every T/2", "[analysis][horizon][pulsation]") {
  // The envelope |Σ w_j α_j exp(-i ω_s t_j)| (complex demodulation at the Schuler frequency with a Hann window
  // of two Schuler periods, slid by 5 min; the window suppresses the image at 2ω_s by ~60 dB) is
  // |A1 e^{-iΩt} + A2 e^{iΩt}|: it dips to |A1 - A2| at the nodes. Their spacing is T/2 of (6.6), not T.
  // Each node is located by a parabola through three envelope samples: resolution ~ 5 min of T/2 ~ 14 h,
  // and the record's O(α²) distortion: ~4e-4 seen; tolerance 0.5 % per spacing.
  const double phi = deg(60), delta = 2e-4;
  const Record r = simulate(gyro::at_rest<double>(kEarth, {phi, 0}), delta, kArcmin, 0, 4 * kDay);
  const double Ts = gyro::schuler_period(kEarth), ws = 2 * kPi / Ts;
  const std::size_t win = static_cast<std::size_t>(2 * Ts / 60), slide = 5;
  std::vector<double> tc, env;
  for (std::size_t i = 0; i + win < r.t.size(); i += slide) {
    double re = 0, im = 0;
    for (std::size_t j = 0; j < win; ++j) {
      const double w = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(j) / static_cast<double>(win));
      re += w * r.az[i + j] * std::cos(ws * r.t[i + j]);
      im -= w * r.az[i + j] * std::sin(ws * r.t[i + j]);
    }
    tc.push_back(r.t[i + win / 2]);
    env.push_back(std::hypot(re, im));
  }
  const double top = *std::max_element(env.begin(), env.end());
  const double half_T = gyro::pulsation_node_spacing(kEarth, phi, delta);
  std::vector<double> nodes;
  for (std::size_t k = 1; k + 1 < env.size(); ++k)
    if (env[k] < env[k - 1] && env[k] <= env[k + 1] && env[k] < 0.3 * top) {
      const double a = env[k - 1], b = env[k], c = env[k + 1], h = tc[k + 1] - tc[k];
      const double tn = tc[k] + h * (a - c) / (2 * (a - 2 * b + c));
      nodes.push_back(tn);
    }
  REQUIRE(nodes.size() >= 5);
  for (std::size_t k = 1; k < nodes.size(); ++k) CHECK_THAT((nodes[k] - nodes[k - 1]) / half_T, WithinAbs(1, 0.005));
}

TEST_CASE("after a speed change on an east-west course the antinode drift follows (6.7) within 10 %",
          "[analysis][horizon][manoeuvre]") {
  // The drift is the difference of two runs, with and without the change, both from the quasi-steady
  // start (the start (1.5) leaves an oscillation of order δ tan φ whose azimuth scales with 1/|v1| and so
  // would not cancel: a bias of sin φ/17, 5 % at 60°). Right after the change ρ = (δ/u) r1 × Δv is ⊥ v1, so
  // the azimuth is at an antinode for the next Schuler period.
  // (6.7) is first order in Δv/v1 and takes u = v1 = U cos φ; the ship's own speed (≤ 4 % of U R cos φ
  // here) is the error budget within the 10 % of issue 6. With u and v1 the ship's actual ones,
  // ω_s δ Δv/(ū v1_after), the drift is matched to 0.3 %: the finite 300 s ramp, whose spectrum at ω_s is
  // cos(ω_s τ/2)/(1 - (ω_s τ/π)²) = 0.9967. Tolerance 1 %.
  constexpr double kDriftTol = 0.10, kRefinedTol = 0.01;
  const double delta = 1e-4, V0 = 5, V1 = 10, t_man = 6 * 3600, tau = 300;
  const double Ts = gyro::schuler_period(kEarth);
  for (double lat : {30.0, 45.0, 60.0})
    for (double course : {90.0, 270.0}) {
      INFO("latitude " << lat << ", course " << course);
      const double phi = deg(lat);
      const auto steady = gyro::straight_run<double>(kEarth, {phi, 0}, deg(course), V0);
      const auto change = gyro::speed_change<double>(kEarth, {phi, 0}, deg(course), V0, V1, t_man, tau);
      const Record a = simulate(steady, delta, 0, 0, t_man + 1.5 * Ts, 60, true);
      const Record b = simulate(change, delta, 0, 0, t_man + 1.5 * Ts, 60, true);
      double drift = 0;
      for (std::size_t i = 0; i < a.t.size(); ++i)
        if (a.t[i] > t_man + tau) drift = std::max(drift, std::abs(b.az[i] - a.az[i]));
      const double sign = course == 90 ? 1 : -1, R = kEarth.radius;
      const double v1_before = kEarth.rotation_rate * std::cos(phi) + sign * V0 / R;
      const double v1_after = kEarth.rotation_rate * std::cos(phi) + sign * V1 / R;
      const double expected = gyro::antinode_drift(kEarth, phi, delta, (V1 - V0) / R / v1_before);
      CHECK_THAT(drift / expected, WithinAbs(1, kDriftTol));
      const double refined =
          std::sqrt(kEarth.gravity / R) * delta * (V1 - V0) / R / ((v1_before + v1_after) / 2 * v1_after);
      CHECK_THAT(drift / refined, WithinAbs(1, kRefinedTol));
    }
}

namespace {

/// The (6.5) as printed: w'' + (g/R) w + (δ/u) r1 × w' = -(δ/u) r1 × v̇1 (the δ terms lack g/R).
struct Printed65 {
  using Scalar = double;
  static constexpr int kStateSize = 6;
  using State = Eigen::Matrix<double, 6, 1>;
  gyro::ShipTrajectory<double> base;
  double delta;
  void rhs(double t, const State& x, State& dx) const {
    const auto b = base.sample(t);
    const gyro::Vector3<double> w = x.head<3>(), wp = x.tail<3>();
    const double gR = kEarth.gravity / kEarth.radius, k = delta / b.v1.norm();
    const gyro::Vector3<double> wpp = -gR * w - k * b.r1.cross(wp) - k * b.r1.cross(gyro::horizontal_acceleration(b));
    dx.head<3>() = wp - b.r1 * b.v1.dot(w);
    dx.tail<3>() = wpp - b.r1 * b.v1.dot(wp);
  }
};

}  // namespace

TEST_CASE("the corrected (6.5) is (6.4) eliminated, and the printed (6.5) is not", "[analysis][horizon][slip]") {
  // (6.5) follows from (6.4) exactly (d/dt of r1 × x is r1 × dx/dt in the frame not rotating about r1), so
  // both integrated at rtol 1e-12 agree to ~1e-10 of |w|. The printed form rotates the ellipse at δ/(2u)
  // instead of δ g/(2uR): wrong by a factor R/g ~ 6.5e5.
  const double phi = deg(60), delta = 2e-4;
  const auto base = gyro::at_rest<double>(kEarth, {phi, 0});
  const gyro::LinearHorizonCompass<double, gyro::ShipTrajectory<double>> lin(kEarth, base, {delta, false});
  const gyro::ImbalanceEllipseModel<double, gyro::ShipTrajectory<double>> ell(kEarth, base, delta);
  const Printed65 printed{base, delta};
  gyro::LinearHorizonCompass<double, gyro::ShipTrajectory<double>>::State x0;
  const auto b0 = base.sample(0);
  const auto [e, n] = gyro::local_east_north<double>(b0.r1);
  x0 << 1e-4 * n, b0.v1;  // ρ = 1e-4 north, u = v1
  gyro::Dop853Options opt;
  opt.tolerances.rtol = 1e-12;
  opt.tolerances.atol = 1e-18;
  opt.output = gyro::OutputSchedule::uniform(600);
  std::vector<gyro::Vector3<double>> w_lin, w_ell, w_pr;
  gyro::integrate_dop853(
      lin, 0.0, x0, kDay, [&](double t, const auto& x) { w_lin.push_back(x.template tail<3>() - base.sample(t).v1); },
      opt);
  gyro::integrate_dop853(
      ell, 0.0, ell.from_linear(0, x0), kDay, [&](double, const auto& x) { w_ell.push_back(x.template head<3>()); },
      opt);
  gyro::integrate_dop853(
      printed, 0.0, ell.from_linear(0, x0), kDay, [&](double, const auto& x) { w_pr.push_back(x.template head<3>()); },
      opt);
  REQUIRE(w_lin.size() == w_ell.size());
  double scale = 0, d_ell = 0, d_pr = 0;
  for (std::size_t i = 0; i < w_lin.size(); ++i) {
    scale = std::max(scale, w_lin[i].norm());
    d_ell = std::max(d_ell, (w_ell[i] - w_lin[i]).norm());
    d_pr = std::max(d_pr, (w_pr[i] - w_lin[i]).norm());
  }
  CHECK(d_ell < 1e-8 * scale);
  CHECK(d_pr > 0.5 * scale);
}

TEST_CASE("the linearised models follow the nonlinear compass, and the θv1 term makes them closer",
          "[analysis][horizon][linear]") {
  // One day at 60° (fixed base and a 15 m/s rhumb line), azimuth records of the nonlinear and the linear
  // models from the same start, relative to the largest |azimuth|:
  //  - δ = 0: without θv1, (3.7) misses the along-v1 frequency shift v1²/(2 g/R) = 4.3e-4, ~17 cycles slip
  //    ~2 % of the amplitude; with θv1 what is left is O(α), 4e-6 at a 1' tilt (it scales with the tilt).
  //  - δ = 1e-4: (6.4) is first order in δ; beyond it the nonlinear model differs by ~1e-3 of the δ effect
  //    (0.4-0.6 % of the amplitude after a day, independent of the tilt, i.e. not an amplitude effect).
  const double phi = deg(60);
  const auto compare = [&](const gyro::AnyBaseTrajectory<double>& base, double delta, double tilt) {
    HorizonCompassParameters p;
    p.delta = delta;
    const HorizonCompass<double> c(p, base);
    std::vector<double> az_nl;
    gyro::HorizonIntegrationOptions hopt;
    hopt.dt_out = 300;
    const auto x0 = c.tilted_start(0, tilt, 0);
    gyro::integrate_horizon(
        c, 0, x0, kDay,
        [&](double t, const auto& x) { az_nl.push_back(gyro::horizon_observables(base.sample(t), x).azimuth_error); },
        hopt);
    std::array<double, 2> worst{0, 0};
    double scale = 0;
    for (int with_theta = 0; with_theta < 2; ++with_theta) {
      const gyro::LinearHorizonCompass<double> lin(kEarth, base, {delta, with_theta == 1});
      gyro::Dop853Options opt;
      opt.tolerances.rtol = 1e-11;
      opt.tolerances.atol = 1e-16;
      opt.output = gyro::OutputSchedule::uniform(300);
      std::size_t i = 0;
      gyro::integrate_dop853(
          lin, 0.0, lin.state_from_compass(0, x0, p.amR()), kDay,
          [&](double t, const auto& x) {
            const double az = lin.observables(t, x).azimuth_error;
            scale = std::max(scale, std::abs(az_nl[i]));
            worst[static_cast<std::size_t>(with_theta)] =
                std::max(worst[static_cast<std::size_t>(with_theta)], std::abs(az - az_nl[i]));
            ++i;
          },
          opt);
    }
    return std::array<double, 2>{worst[0] / scale, worst[1] / scale};
  };
  for (const auto& base :
       {gyro::AnyBaseTrajectory<double>(gyro::at_rest<double>(kEarth, {phi, 0})),
        gyro::AnyBaseTrajectory<double>(gyro::straight_run<double>(kEarth, {phi, 0}, deg(45), 15))}) {
    const auto ideal = compare(base, 0, kArcmin), ideal_small = compare(base, 0, kArcmin / 10);
    CAPTURE(ideal[0], ideal[1], ideal_small[1]);
    CHECK(ideal[0] > 0.01);
    CHECK(ideal[0] < 0.03);
    CHECK(ideal[1] < 1e-5);
    // 20 % of the expected value (WithinRel would take 20 % of the larger of the two)
    const double tenth = ideal[1] / 10, tenth_tol = 0.2 * tenth;
    CHECK_THAT(ideal_small[1], WithinAbs(tenth, tenth_tol));  // O(α): a tenth of the tilt, a tenth of it
    const auto imb = compare(base, 1e-4, kArcmin), imb_small = compare(base, 1e-4, kArcmin / 10);
    CAPTURE(imb[0], imb[1], imb_small[1]);
    CHECK(imb[0] < 0.03);
    CHECK(imb[1] < 0.01);
    const double imb_tol = 0.1 * imb[1];  // 10 % of the expected value, as above
    CHECK_THAT(imb_small[1], WithinAbs(imb[1], imb_tol));  // not an amplitude effect
  }
}

TEST_CASE("analysis functions refuse bad latitudes and values", "[analysis][horizon][errors]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(gyro::fixed_base_pulsation_period(kEarth, deg(90)),
                    Contains("latitude: expected |latitude| < pi/2"));
  CHECK_THROWS_WITH(gyro::imbalance_pulsation_period(kEarth, deg(-95), 0), Contains("latitude"));
  CHECK_THROWS_WITH(gyro::imbalance_pulsation_period(kEarth, deg(45), std::nan("")),
                    Contains("delta: expected a finite value"));
  CHECK_THROWS_WITH(gyro::delta_from_pulsation_period(kEarth, deg(45), -1), Contains("pulsation period"));
  CHECK_THROWS_WITH(gyro::delta_from_pulsation_period(kEarth, 0, 1e5), Contains("off the equator"));
  CHECK_THROWS_WITH(gyro::schuler_period_along_v1(kEarth, 1.0), Contains("v1: expected v1² < g/R"));
}
