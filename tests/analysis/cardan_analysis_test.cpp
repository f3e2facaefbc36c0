#include "gyro/analysis/cardan_analysis.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/ode/dop853.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;
using State = CardanGyro<double>::State;

namespace {

gyro::Dop853Options tight(double tol = 1e-13) {
  gyro::Dop853Options o;
  o.tolerances.rtol = tol, o.tolerances.atol = tol;
  return o;
}

CardanParameters params(double a, double mu, double phi = 0.5) {
  CardanParameters p;
  p.a = a, p.phi = phi, p.omega = 1, p.Omega = 1 / mu;
  return p;
}

/// The Cardan model run backwards in time: y(s) = x(−s).
struct Reversed {
  using Scalar = double;
  static constexpr int kStateSize = 4;
  using State = ::State;
  const CardanGyro<double>& g;
  void rhs(double t, const State& x, State& dx) const {
    g.rhs(-t, x, dx);
    dx = -dx;
  }
};

}  // namespace

TEST_CASE("the kinematic trajectory returns after T = 2pi/(omega Phi0), open and closed, a = 0 and a != 0",
          "[analysis][cardan][kinematic]") {
  // (α0, β0, a): closed a = 0; closed a = 0.3; open a = 0.3 (|Φ0| < |κ|)
  struct Case {
    double alpha0, beta0, a;
    bool open;
  };
  for (const Case c : {Case{0.3, 0.2, 0.0, false}, Case{0.3, 0.2, 0.3, false}, Case{1.4, 1.2, 1.4, true}}) {
    const auto p = params(c.a, 1e-3);
    const gyro::KinematicTrajectory<double> kin(p);
    const auto& g = kin.gyro();
    const double Phi0 = g.Phi(c.alpha0, c.beta0);
    CHECK(gyro::level_line_is_open(g, Phi0) == c.open);
    const double T = g.return_time();
    const auto r = gyro::integrate_dop853(kin, 0.0, gyro::KinematicTrajectory<double>::State(c.alpha0, c.beta0), T,
                                          gyro::NoObserver{}, tight(1e-14));
    // a closed line comes back to α0; an open one comes back after one full turn of α
    const double dalpha = r.x[0] - c.alpha0, turns = std::round(dalpha / (2 * M_PI));
    CHECK(std::abs(turns) == (c.open ? 1.0 : 0.0));
    CHECK_THAT(dalpha, WithinAbs(2 * M_PI * turns, 1e-10 * 2 * M_PI));  // rtol 1e-14 over one period
    CHECK_THAT(r.x[1], WithinAbs(c.beta0, 1e-10));
    CHECK_THAT(kin.first_integral(T, r.x), WithinAbs(Phi0, 1e-12));
  }
}

TEST_CASE("the segment time of section 2 holds with the corrected numerator Phi0^2 sin(beta) - kappa Phi0",
          "[analysis][cardan][kinematic]") {
  const auto p = params(0.3, 1e-3);  // a != 0: the printed numerator Φ⁰ sin β would fail here
  const gyro::KinematicTrajectory<double> kin(p);
  const auto& g = kin.gyro();
  const double a0 = 0.3, b0 = 0.2, Phi0 = g.Phi(a0, b0), N = g.Phi0_norm(), k = g.kappa();
  const double t1 = 0.4;  // short enough that sin α keeps its sign
  std::vector<double> ts;
  const auto r = gyro::integrate_dop853(kin, 0.0, gyro::KinematicTrajectory<double>::State(a0, b0), t1,
                                        gyro::NoObserver{}, tight(1e-14));
  REQUIRE(std::sin(r.x[0]) * std::sin(a0) > 0);
  const int sgn = std::sin(a0) > 0 ? 1 : -1;
  const double t_formula = gyro::kinematic_segment_time(g, Phi0, b0, r.x[1], sgn);
  CHECK_THAT(t_formula, WithinRel(t1, 1e-10));
  // the printed numerator Φ⁰ sin β − κΦ0 is off when a != 0 (documented in docs/cardan.md)
  const double den = g.cos_phi() * std::sqrt(N * N - Phi0 * Phi0);
  const double printed =
      -sgn / N * (std::asin((N * std::sin(r.x[1]) - k * Phi0) / den) - std::asin((N * std::sin(b0) - k * Phi0) / den));
  CHECK(std::abs(printed - t1) > 1e-3);
}

TEST_CASE("the stationary points of Phi have the types section 2 gives", "[analysis][cardan][kinematic]") {
  const CardanGyro<double> g(params(0.3, 1e-3));
  for (const auto& s : gyro::stationary_points(g)) {
    CHECK_THAT(g.Phi(s.alpha, s.beta), WithinAbs(s.Phi, 1e-14));
    if (s.type == gyro::StationaryType::saddle) continue;  // at β = ±π/2 the chart degenerates
    CHECK_THAT(g.Phi_alpha(s.alpha, s.beta), WithinAbs(0, 1e-14));
    CHECK_THAT(g.Phi_beta(s.alpha, s.beta), WithinAbs(0, 1e-14));
    const double haa = g.Phi_alpha_alpha(s.alpha, s.beta), hbb = g.Phi_beta_beta(s.alpha, s.beta),
                 hab = g.Phi_alpha_beta(s.alpha, s.beta);
    CHECK(haa * hbb - hab * hab > 0);
    CHECK((s.type == gyro::StationaryType::minimum ? haa > 0 : haa < 0));
  }
}

TEST_CASE("the first-order solution (3.1) has an error that falls like omega^2", "[analysis][cardan][nutation]") {
  const auto max_error = [](double omega) {
    CardanParameters p;
    p.omega = omega, p.Omega = 100;
    const CardanGyro<double> g(p);
    const CardanInitial ic{0.3, 0.2, 0.7, -0.4};
    const gyro::FirstOrderNutation<double> fo(g, ic);
    auto o = tight(1e-13);
    o.output = gyro::OutputSchedule::uniform(0.01);
    double worst = 0;
    gyro::integrate_dop853(
        g, 0.0, ic.state(g), 1.0,
        [&](double t, const State& x) {
          worst = std::max({worst, std::abs(x[0] - fo.alpha(t)), std::abs(x[1] - fo.beta(t))});
        },
        o);
    return worst;
  };
  const double ratio = max_error(0.02) / max_error(0.01);
  CHECK(ratio > 3.6);  // 4 for a pure ω² error; the O(ω³) term moves it by a few per cent
  CHECK(ratio < 4.4);
}

TEST_CASE("the nutation ellipse of (3.1) has the corrected semi-axes", "[analysis][cardan][nutation]") {
  CardanParameters p;
  p.omega = 0.01, p.Omega = 100;
  const CardanGyro<double> g(p);
  const CardanInitial ic = CardanInitial::released(0.3, 0.2);
  const gyro::FirstOrderNutation<double> fo(g, ic);
  // remove the drift: the ellipse is traced by α − ωχ1* t, β − ωχ2* t over one period 2π/|A|
  double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
  for (int i = 0; i <= 4000; ++i) {
    const double t = i * 2 * M_PI / std::abs(fo.A) / 4000;
    const double a = fo.alpha(t) - p.omega * fo.chi1_star * t, b = fo.beta(t) - p.omega * fo.chi2_star * t;
    amin = std::min(amin, a), amax = std::max(amax, a), bmin = std::min(bmin, b), bmax = std::max(bmax, b);
  }
  CHECK_THAT((amax - amin) / 2, WithinRel(fo.semi_axis_alpha(), 1e-6));
  CHECK_THAT((bmax - bmin) / 2, WithinRel(fo.semi_axis_beta(), 1e-6));
  // the printed α semi-axis ω√(M1²+M2²)/(|A| f0) is not the ellipse's
  const double printed = p.omega * std::hypot(fo.M1, fo.M2) / (std::abs(fo.A) * g.f(0.2));
  CHECK(std::abs(printed - fo.semi_axis_alpha()) > 0.05 * fo.semi_axis_alpha());
}

TEST_CASE("the compensating push leaves O(mu^2) nutation, the released gyro O(mu)", "[analysis][cardan][nutation]") {
  // nutation measured as the largest deviation of the rates from the kinematic rates (1.9), over ω:
  // released: O(1) (the push is missing); compensating: O(μ)
  const auto nutation = [](double mu, bool compensating) {
    const CardanGyro<double> g(params(0, mu));
    const auto ic = compensating ? CardanInitial::compensating(g, 0.3, 0.2) : CardanInitial::released(0.3, 0.2);
    auto o = tight(1e-13);
    const double A = g.nutation_frequency(0.2);
    o.output = gyro::OutputSchedule::uniform(0.05 / A);
    double worst = 0;
    gyro::integrate_dop853(
        g, 0.0, ic.state(g), 50 * 2 * M_PI / A,
        [&](double, const State& x) {
          const double cb = std::cos(x[1]);
          const double da = x[2] - g.omega() * g.Phi_beta(x[0], x[1]) / cb,
                       db = x[3] + g.omega() * g.Phi_alpha(x[0], x[1]) / cb;
          worst = std::max(worst, std::hypot(da, db) / g.omega());
        },
        o);
    return worst;
  };
  const double c3 = nutation(1e-3, true), c4 = nutation(1e-4, true);
  const double r3 = nutation(1e-3, false), r4 = nutation(1e-4, false);
  INFO("compensating " << c3 << " " << c4 << ", released " << r3 << " " << r4);
  CHECK(c3 / c4 > 7);  // ∝ μ: a factor 10
  CHECK(c3 / c4 < 13);
  CHECK(r3 / r4 > 0.8);  // μ-independent
  CHECK(r3 / r4 < 1.25);
  CHECK(c3 < 10 * 1e-3 * r3);
}

namespace {
/// Samples of the kinematic trajectory from (0.3, 0.2) every 0.1 s up to t_end.
std::vector<gyro::KinematicTrajectory<double>::State> kinematic_samples(double mu, double t_end) {
  const gyro::KinematicTrajectory<double> kin(params(0, mu));
  auto o = tight(1e-14);
  o.output = gyro::OutputSchedule::uniform(0.1);
  std::vector<gyro::KinematicTrajectory<double>::State> out;
  gyro::integrate_dop853(
      kin, 0.0, gyro::KinematicTrajectory<double>::State(0.3, 0.2), t_end,
      [&](double, const auto& x) { out.push_back(x); }, o);
  return out;
}
}  // namespace

TEST_CASE("(1.10) equals the first-order estimate from (1.8) on the kinematic trajectory when a = 0",
          "[analysis][cardan][estimates]") {
  // The identity needs cos γ = cos γ0, true on the kinematic trajectory of a balanced gyro.
  const CardanGyro<double> g(params(0, 1e-3));
  const auto ic = CardanInitial::compensating(g, 0.3, 0.2);
  const double tol = 1e-14 * g.mu() + 1e-17;
  for (const auto& k : kinematic_samples(1e-3, 6.0))
    CHECK_THAT(gyro::cos_gamma_error_1_10(g, 0.3, 0.2, k[0], k[1]),
               WithinAbs(gyro::cos_gamma_error_estimate(g, ic, k[0], k[1]), tol));
}

TEST_CASE("(1.10) matches the computed cos(gamma0) - cos(gamma) up to O(mu^2)", "[analysis][cardan][estimates]") {
  const auto discrepancy = [](double mu) {
    CardanParameters p = params(0, mu);
    p.P = 1.0, p.Q = 2.5, p.R = 1.2, p.S = 0.8;  // heavy frames: (1.10) is O(μ), not O(0.01 μ)
    const CardanGyro<double> g(p);
    const auto ic = CardanInitial::compensating(g, 0.3, 0.2);
    const double t_end = 3.0;  // about half a base revolution
    const auto kin = kinematic_samples(mu, t_end);
    auto o = tight(1e-13);
    o.output = gyro::OutputSchedule::uniform(0.1);
    double worst = 0, largest = 0;
    std::size_t i = 0;
    gyro::integrate_dop853(
        g, 0.0, ic.state(g), t_end,
        [&](double, const State& x) {
          const double actual = g.cos_gamma(0.3, 0.2) - g.cos_gamma(x[0], x[1]);
          const double estimate = gyro::cos_gamma_error_1_10(g, 0.3, 0.2, kin[i][0], kin[i][1]);
          ++i;
          worst = std::max(worst, std::abs(actual - estimate));
          largest = std::max(largest, std::abs(estimate));
        },
        o);
    REQUIRE(largest > 0.02 * mu);  // the estimate itself is O(μ) and ≫ the O(μ²) discrepancy
    return worst;
  };
  const double d1 = discrepancy(1e-3), d2 = discrepancy(5e-4);
  INFO("discrepancies " << d1 << " " << d2);
  CHECK(d1 / d2 > 3.2);  // μ²: a factor 4
  CHECK(d1 / d2 < 4.8);
}

TEST_CASE("the released balanced gyro obeys the lower bound of section 1, case (a)", "[analysis][cardan][estimates]") {
  const CardanGyro<double> g(params(0, 1e-3));  // S = 0.2 > 0, α0 = 0
  const auto ic = CardanInitial::released(0.0, 0.3);
  auto o = tight(1e-12);
  o.output = gyro::OutputSchedule::uniform(1e-3);
  const double c0 = g.cos_gamma(0.0, 0.3);
  long violations = 0, samples = 0;
  gyro::integrate_dop853(
      g, 0.0, ic.state(g), 2.0,
      [&](double, const State& x) {
        const double c = g.cos_gamma(x[0], x[1]);
        // the bound neglects ½μR(cos²γ − cos²γ0) (second order); allow exactly that term
        const double neglected = 0.5 * std::abs(g.mu()) * g.R() * std::abs(c * c - c0 * c0);
        ++samples;
        if ((c - c0) < gyro::released_error_lower_bound(g, x[0], false) - neglected - 1e-12) ++violations;
      },
      o);
  CHECK(samples > 1000);
  CHECK(violations == 0);
}

TEST_CASE("marked points alternate, are minima and maxima of F, and follow the nutation frequency",
          "[analysis][cardan][marked]") {
  const double mu = 1e-3;
  const CardanGyro<double> g(params(0.2, mu));
  const auto ic = CardanInitial::released(0.3, 0.2);
  const auto model = gyro::marked_point_events(g);
  std::vector<gyro::MarkedPoint<double>> marks;
  long outside_well = 0;
  const double A = g.nutation_frequency(0.2), t_end = 500 * 2 * M_PI / std::abs(A);
  auto o = tight(1e-12);
  o.output = gyro::OutputSchedule::uniform(0.1 / A);
  gyro::integrate_dop853(model, 0.0, ic.state(g), t_end,
                         gyro::observe(
                             [&](double, const State& x) {
                               if (gyro::potential_well_margin(g, ic, x[0], x[1]) < -1e-9) ++outside_well;
                             },
                             [&](const gyro::Event<double, 4>& e) {
                               marks.push_back(gyro::to_marked_point(g, e));
                               const double d2 = gyro::d2F_dt2(g, e.x);
                               CHECK((marks.back().kind == gyro::MarkKind::first ? d2 > 0 : d2 < 0));
                               if (marks.back().kind == gyro::MarkKind::first) {
                                 // K = 2Pf d²F/dt² at a first-kind point (corrected bracket)
                                 const double K = gyro::energy_function_K(g, ic, e.x[0], e.x[1]);
                                 const double tol = 1e-6 * std::abs(K) + 1e-9;
                                 CHECK_THAT(K, WithinAbs(2 * g.P() * g.f(e.x[1]) * d2, tol));
                               }
                             }),
                         o);
  CHECK(outside_well == 0);
  REQUIRE(marks.size() > 900);
  for (std::size_t i = 1; i < marks.size(); ++i) CHECK(marks[i].kind != marks[i - 1].kind);
  const long first =
      std::count_if(marks.begin(), marks.end(), [](const auto& m) { return m.kind == gyro::MarkKind::first; });
  // one first-kind point per nutation cycle; the local frequency differs from A by O(ω) = O(μ A)
  const double measured = 2 * M_PI * static_cast<double>(first - 1) / (marks.back().t - marks.front().t);
  INFO("measured nutation frequency " << measured << " vs A = " << A);
  CHECK_THAT(measured, WithinRel(A, 20 * mu));
}

TEST_CASE("the motion is mirror-symmetric about alpha = j pi where beta_dot = 0 (section 5)", "[analysis][cardan]") {
  const CardanGyro<double> g(params(0.2, 1e-2));
  for (double j : {0.0, 1.0}) {
    const State x0(j * M_PI, 0.25, 0.37, 0.0);  // on α = jπ with β̇ = 0
    const auto fwd = gyro::integrate_dop853(g, 0.0, x0, 0.8, gyro::NoObserver{}, tight());
    const auto bwd = gyro::integrate_dop853(Reversed{g}, 0.0, x0, 0.8, gyro::NoObserver{}, tight());
    // x(−s) = (2jπ − α(s), β(s), α̇(s), −β̇(s))
    CHECK_THAT(bwd.x[0], WithinAbs(2 * j * M_PI - fwd.x[0], 1e-9));
    CHECK_THAT(bwd.x[1], WithinAbs(fwd.x[1], 1e-9));
    CHECK_THAT(bwd.x[2], WithinAbs(fwd.x[2], 1e-9 * g.Omega()));
    CHECK_THAT(bwd.x[3], WithinAbs(-fwd.x[3], 1e-9 * g.Omega()));
    // with β̇ ≠ 0 at the crossing (the printed "β = 0" condition) the mirror image is not the motion
    const State y0(j * M_PI, 0.0, 0.37, 0.5);
    const auto f2 = gyro::integrate_dop853(g, 0.0, y0, 0.8, gyro::NoObserver{}, tight());
    const auto b2 = gyro::integrate_dop853(Reversed{g}, 0.0, y0, 0.8, gyro::NoObserver{}, tight());
    CHECK(std::abs(b2.x[1] - f2.x[1]) > 1e-3);
  }
}

TEST_CASE("the released balanced gyro obeys the lower bound of section 1, case (b)", "[analysis][cardan][estimates]") {
  CardanParameters p = params(0, 1e-3);
  p.S = -0.3;  // case (b): S < 0, α0 = π/2
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::released(M_PI / 2, 0.3);
  auto o = tight(1e-12);
  o.output = gyro::OutputSchedule::uniform(1e-3);
  const double c0 = g.cos_gamma(M_PI / 2, 0.3);
  long violations = 0, samples = 0;
  double largest_bound = 0;
  gyro::integrate_dop853(
      g, 0.0, ic.state(g), 2.0,
      [&](double, const State& x) {
        const double c = g.cos_gamma(x[0], x[1]);
        const double neglected = 0.5 * std::abs(g.mu()) * g.R() * std::abs(c * c - c0 * c0);  // as in case (a)
        const double bound = gyro::released_error_lower_bound(g, x[0], true);
        largest_bound = std::max(largest_bound, bound);
        ++samples;
        if ((c - c0) < bound - neglected - 1e-12) ++violations;
      },
      o);
  CHECK(samples > 1000);
  CHECK(largest_bound > 1e-5);  // the bound is not vacuous along this trajectory
  CHECK(violations == 0);
}
