#include "gyro/analysis/imbalance_estimator.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "gyro/models/horizon_observables.hpp"
#include "gyro/models/horizon_compass.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using gyro::AzimuthRecord;
using gyro::deg;
using gyro::EarthParameters;

namespace {

const EarthParameters kEarth{};
constexpr double kDay = 86400;
const double kArcmin = deg(1.0 / 60);

/// Standard normal deviates from mt19937_64 by Box–Muller, written out so that the sequence is the same
/// on every standard library (std::normal_distribution is implementation-defined).
class Gauss {
 public:
  explicit Gauss(std::uint64_t seed) : gen_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(gen_() >> 11) + 0.5) * 0x1p-53;
    const double u2 = static_cast<double>(gen_() >> 11) * 0x1p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 gen_;
};

/// The azimuth record of the nonlinear compass (6.1) on a fixed base, tilted 1' north, sampled every minute.
AzimuthRecord simulated_record(double latitude, double delta, double duration) {
  gyro::HorizonCompassParameters p;
  p.delta = delta;
  const gyro::HorizonCompass<double> c(p, gyro::at_rest<double>(kEarth, {latitude, 0}));
  AzimuthRecord rec;
  gyro::HorizonIntegrationOptions opt;
  opt.rtol = 1e-11;
  gyro::integrate_horizon(
      c, 0, c.tilted_start(0, kArcmin, 0), duration,
      [&](double t, const auto& x) {
        rec.t.push_back(t);
        rec.azimuth_error.push_back(gyro::horizon_observables(c.base().sample(t), x).azimuth_error);
      },
      opt);
  return rec;
}

AzimuthRecord with_noise(AzimuthRecord rec, double sigma, std::uint64_t seed) {
  Gauss g(seed);
  for (double& a : rec.azimuth_error) a += sigma * g();
  return rec;
}

}  // namespace

TEST_CASE("the estimator recovers δ from a noiseless 2-day record to the first-order theory's accuracy",
          "[analysis][estimator]") {
  // Without noise what is left is the model error: (6.6) with the θv1 refinement is first order in δ; the
  // nonlinear compass departs from it by ~1e-3 of the δ effect on Ω, i.e. |Δδ| ≲ 3e-3 |δ| (and the fit's
  // O(α²) residual, ~1e-7 in δ at a 1' tilt).
  for (double lat : {30.0, 45.0, 60.0, 75.0, -50.0})  // and the southern hemisphere (sin φ < 0 branch)
    for (double delta : {1e-5, 1e-4, -3e-4}) {
      INFO("latitude " << lat << ", delta " << delta);
      const auto est = gyro::estimate_imbalance(simulated_record(deg(lat), delta, 2 * kDay), deg(lat));
      const double model_error = 2e-7 + 3e-3 * std::abs(delta);
      CHECK_THAT(est.delta, WithinAbs(delta, model_error));
      CHECK_THAT(est.pulsation_period / gyro::imbalance_pulsation_period(kEarth, deg(lat), delta), WithinAbs(1, 2e-3));
      CHECK(est.node_spacing == est.pulsation_period / 2);
    }
}

TEST_CASE("the estimator recovers δ from a noisy 2-day record within its stated uncertainty", "[analysis][estimator]") {
  // White noise of 10" (5e-5 rad) on an azimuth oscillation of ~20' amplitude, fixed seeds. The stated
  // standard error comes from the fit's covariance; the estimate must lie within 3 standard errors
  // (a 0.3 % chance to fail for a correct σ; the seeds are fixed, so the outcome is deterministic).
  struct Case {
    double lat, delta;
    std::uint64_t seed;
  };
  for (const Case c : {Case{60, 2e-4, 1}, Case{45, -5e-4, 2}, Case{70, 1e-4, 3}}) {
    INFO("latitude " << c.lat << ", delta " << c.delta);
    const auto rec = with_noise(simulated_record(deg(c.lat), c.delta, 2 * kDay), 5e-5, c.seed);
    const auto est = gyro::estimate_imbalance(rec, deg(c.lat));
    CAPTURE(est.delta, est.delta_std_error, est.delta_fit_std_error, est.delta_model_error);
    const double three_se = 3 * est.delta_std_error;
    CHECK_THAT(est.delta, WithinAbs(c.delta, three_se));
    CHECK(est.delta_fit_std_error > 0);
    CHECK(est.delta_std_error == std::hypot(est.delta_fit_std_error, est.delta_model_error));
    CHECK(est.delta_std_error < 3e-6);  // the measurement is useful: 1e-5 (the rounded-constant bias) is resolved
    // the residual is the noise plus, in quadrature, the O(α²) misfit of the two-line model (2e-5 at 60°,
    // 5e-5 at 70° for a 1' tilt)
    CHECK(est.rms_residual > 0.95 * 5e-5);
    CHECK(est.rms_residual < 1.5 * 5e-5);
  }
}

TEST_CASE("the estimator handles long and densely sampled records", "[analysis][estimator]") {
  // The grid search runs on the first 3 days, decimated; LM then widens the span. An 8-day record at 1 min
  // and a 2-day record at 1 s must give the answer of the first test (model error 2e-7 + 3e-3 |δ|) and the
  // longer record a smaller standard error (σ ∝ duration^-3/2 for a frequency). Their run time is measured
  // in bench/horizon_timing.cpp, not here.
  const double lat = deg(60), delta = 1e-4;
  const auto long_rec = with_noise(simulated_record(lat, delta, 8 * kDay), 5e-5, 7);
  const auto est8 = gyro::estimate_imbalance(long_rec, lat);
  const auto est2 = gyro::estimate_imbalance(with_noise(simulated_record(lat, delta, 2 * kDay), 5e-5, 7), lat);
  const double model_error = 2e-7 + 3e-3 * delta, tol8 = model_error + 3 * est8.delta_std_error;
  CHECK_THAT(est8.delta, WithinAbs(delta, tol8));
  CHECK(est8.delta_fit_std_error < est2.delta_fit_std_error / 4);  // (8/2)^1.5 = 8 for a pure frequency
  gyro::HorizonCompassParameters p;
  p.delta = delta;
  const gyro::HorizonCompass<double> c(p, gyro::at_rest<double>(kEarth, {lat, 0}));
  AzimuthRecord dense;
  gyro::HorizonIntegrationOptions opt;
  opt.dt_out = 1;
  gyro::integrate_horizon(
      c, 0, c.tilted_start(0, kArcmin, 0), 2 * kDay,
      [&](double t, const auto& x) {
        dense.t.push_back(t);
        dense.azimuth_error.push_back(gyro::horizon_observables(c.base().sample(t), x).azimuth_error);
      },
      opt);
  const auto estd = gyro::estimate_imbalance(dense, lat);
  CHECK_THAT(estd.delta, WithinAbs(delta, model_error));
  CHECK(estd.samples == 172801);
}

TEST_CASE("the estimator's standard error matches the scatter of estimates over noise draws",
          "[analysis][estimator][.slow]") {
  // 40 draws: the sample standard deviation of δ̂ estimates σ_δ to ±11 % (1/√(2·40)); accept 0.7..1.4.
  const double lat = deg(60), delta = 2e-4;
  const auto clean = simulated_record(lat, delta, 2 * kDay);
  std::vector<double> d, se;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const auto est = gyro::estimate_imbalance(with_noise(clean, 5e-5, seed), lat);
    d.push_back(est.delta);
    se.push_back(est.delta_fit_std_error);  // the white-noise part, which the scatter over draws measures
  }
  double mean = 0, var = 0, mean_se = 0;
  for (double x : d) mean += x / static_cast<double>(d.size());
  for (double x : d) var += (x - mean) * (x - mean) / static_cast<double>(d.size() - 1);
  for (double s : se) mean_se += s / static_cast<double>(se.size());
  CHECK(std::sqrt(var) / mean_se > 0.7);
  CHECK(std::sqrt(var) / mean_se < 1.4);
}

TEST_CASE("the estimator refuses a record shorter than a node spacing", "[analysis][estimator][errors]") {
  // At 60° the node spacing at δ = 0 is π/(U sin 60°) = 13.8 h; a 6 h record cannot separate the two lines.
  const auto rec = simulated_record(deg(60), 1e-4, 6 * 3600);
  CHECK_THROWS_WITH(
      gyro::estimate_imbalance(rec, deg(60)),
      Contains("record duration: expected at least one node spacing") && Contains("13.82 h") && Contains("got 6 h"));
}

TEST_CASE("the estimator refuses bad latitudes, malformed and sparse records", "[analysis][estimator][errors]") {
  AzimuthRecord rec;
  for (int i = 0; i < 3000; ++i) {
    rec.t.push_back(60.0 * i);
    rec.azimuth_error.push_back(1e-3 * std::sin(1.24e-3 * 60 * i));
  }
  CHECK_THROWS_WITH(gyro::estimate_imbalance(rec, deg(90)), Contains("latitude: expected |latitude| < pi/2"));
  CHECK_THROWS_WITH(gyro::estimate_imbalance(rec, std::nan("")), Contains("latitude: expected a finite value"));
  CHECK_THROWS_WITH(gyro::estimate_imbalance(rec, 0), Contains("latitude: expected a latitude off the equator"));
  auto bad = rec;
  bad.azimuth_error[7] = std::nan("");
  CHECK_THROWS_WITH(gyro::estimate_imbalance(bad, deg(60)),
                    Contains("record sample 7 azimuth_error: expected a finite value"));
  bad = rec;
  bad.t[9] = bad.t[8];
  CHECK_THROWS_WITH(gyro::estimate_imbalance(bad, deg(60)), Contains("record sample 9 t: expected t > 480"));
  bad = rec;
  bad.azimuth_error.pop_back();
  CHECK_THROWS_WITH(gyro::estimate_imbalance(bad, deg(60)),
                    Contains("record: expected as many times as azimuth errors"));
  AzimuthRecord tiny{{0, 1, 2}, {0, 0, 0}, {}, {}};
  CHECK_THROWS_WITH(gyro::estimate_imbalance(tiny, deg(60)), Contains("record: expected at least 16 samples, got 3"));
  AzimuthRecord sparse;
  for (int i = 0; i < 40; ++i) sparse.t.push_back(3600.0 * i), sparse.azimuth_error.push_back(0);
  CHECK_THROWS_WITH(gyro::estimate_imbalance(sparse, deg(60)),
                    Contains("record sampling: expected samples at most T_schuler/4"));
}

TEST_CASE("the stated uncertainty covers the true δ: within 2σ in at least 90 % of seeded records",
          "[analysis][estimator]") {
  // 5 latitudes (both hemispheres) x 4 values of δ x 2 noise draws of 10" (5e-5 rad), 2-day records at 1 min.
  // σ = the fit's standard error and the first-order theory's bound in quadrature. With the model bias b at most
  // its bound, |b + N(0, σ_fit)| < 2√(σ_fit² + b²) has a probability >= 0.95 for every ratio b/σ_fit, so >= 36 of
  // 40 inside 2σ is what a correct σ gives (the seeds are fixed: the outcome is deterministic). The fit's σ
  // alone, without the model error, would leave out the bias that dominates at large |δ|.
  int inside = 0, inside_fit_only = 0, cases = 0;
  for (double lat : {30.0, 45.0, 60.0, 75.0, -50.0})
    for (double delta : {1e-5, 1e-4, -3e-4, 5e-4}) {
      const auto clean = simulated_record(deg(lat), delta, 2 * kDay);
      for (std::uint64_t seed : {11u, 12u}) {
        const auto est = gyro::estimate_imbalance(with_noise(clean, 5e-5, seed * 1000 + cases), deg(lat));
        const double err = std::abs(est.delta - delta);
        inside += err <= 2 * est.delta_std_error;
        inside_fit_only += err <= 2 * est.delta_fit_std_error;
        ++cases;
      }
    }
  CAPTURE(inside, inside_fit_only, cases);
  CHECK(cases == 40);
  CHECK(inside >= 36);
}

TEST_CASE("the estimator refuses a record without a significant pulsation", "[analysis][estimator][errors]") {
  // Pure white noise: the fit always finds two "lines", and before the detection test it reported a δ with a
  // small standard error. Each draw is refused unless z >= ln(M/1e-3) by chance (probability 1e-3 per draw).
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    AzimuthRecord noise;
    Gauss g(seed);
    for (int i = 0; i <= 2 * 1440; ++i) noise.t.push_back(60.0 * i), noise.azimuth_error.push_back(5e-5 * g());
    INFO("seed " << seed);
    CHECK_THROWS_WITH(gyro::estimate_imbalance(noise, deg(60)),
                      Contains("record: expected a significant pulsation") && Contains("got z = "));
  }
  // a real pulsation 30 times the noise is detected: z far above the threshold
  const auto rec = with_noise(simulated_record(deg(60), 1e-4, 2 * kDay), 5e-5, 5);
  const auto est = gyro::estimate_imbalance(rec, deg(60));
  CHECK(est.detection_z > 10 * est.detection_threshold);
  CHECK(est.detection_threshold > std::log(1e3));  // M > 1 frequencies searched
}

TEST_CASE("the estimator refuses a moving base and a latitude other than the record's",
          "[analysis][estimator][errors]") {
  auto rec = simulated_record(deg(60), 1e-4, 2 * kDay);
  rec.latitude.assign(rec.t.size(), deg(60));
  rec.longitude.assign(rec.t.size(), deg(179.99999999));
  // a fixed base: the same answer with or without the positions, across the ±180° seam too
  rec.longitude.back() = deg(-179.99999999);
  const auto with_pos = gyro::estimate_imbalance(rec, deg(60));
  REQUIRE(gyro::record_latitude(rec).value() == deg(60));
  // its own latitude read as 30°: δ would be ~12 times too large; refused
  CHECK_THROWS_WITH(gyro::estimate_imbalance(rec, deg(30)),
                    Contains("latitude: expected the record's own latitude 60") && Contains("got 30 deg"));
  // a ship that moves 10 m/s north for the record: refused, naming where it moved
  auto moving = rec;
  for (std::size_t i = 0; i < moving.t.size(); ++i) moving.latitude[i] = deg(60) + 10 * moving.t[i] / kEarth.radius;
  CHECK_THROWS_WITH(gyro::estimate_imbalance(moving, deg(60)),
                    Contains("record: expected a fixed base (the latitude constant") && Contains("at t = 60 s"));
  auto bad = rec;
  bad.longitude.pop_back();
  CHECK_THROWS_WITH(gyro::estimate_imbalance(bad, deg(60)), Contains("a longitude per sample or none"));
  rec.latitude.clear(), rec.longitude.clear();
  CHECK(gyro::estimate_imbalance(rec, deg(60)).delta == with_pos.delta);
}
