#include "gyro/analysis/potential_trajectory.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/analysis/level_curves.hpp"
#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/ode/dop853.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;
using gyro::PotentialSchedule;
using gyro::PotentialSign;
using gyro::PotentialTrajectory;
using Vec2 = Eigen::Vector2d;

namespace {

// ---------------------------------------------------------------- the error measurement

/// The approximations compared, in table order.
enum Approx : int {
  kKinematic,
  kHalfP,
  kFullP,
  kCosBeta,
  kPhaseMatched,
  kOppositeHalfP,
  kGuiding,
  kGuidingFromCentre,
  kApproxCount
};
constexpr std::array<const char*, kApproxCount> kApproxNames = {
    "kinematic (1.9)", "F=F0, cos b + mu p/2", "F=F0, cos b + mu p", "F=F0, cos b",
    "F=F0, phase-matched", "opposite: -mu Psi, cos b - mu p/2", "guiding centre (1st order)",
    "guiding centre from the nutation centre"};

struct Sample {
  double t, alpha, beta;
};

/// Max over the samples of max(|Δα|, |Δβ|) between `ref` and the approximation `model` started at (α0, β0).
template <class M>
double max_error(const M& model, Vec2 x0, const std::vector<Sample>& ref) {
  gyro::Dop853Options o;
  o.tolerances.rtol = 1e-13, o.tolerances.atol = 1e-13;  // far below the O(μ²) differences measured
  gyro::Dop853Integrator<M> in(model, o);
  in.reset(0.0, x0);
  in.set_stop_time(ref.back().t);
  double worst = 0;
  for (const auto& s : ref) {
    if (s.t <= 0) continue;
    const auto x = in.advance_to(s.t);
    worst = std::max({worst, std::abs(x[0] - s.alpha), std::abs(x[1] - s.beta)});
  }
  return worst;
}

/// Cubic (four-point Lagrange) interpolation in t of the samples (sorted by t, one per nutation cycle) at t;
/// NaN without two samples on each side. Its error is O(ε⁴), ε ≈ 8.5μ rad the drift per cycle: below 1e-4 of
/// the differences it is used to measure (a linear one, O(ε²) ≈ 6e-4 rad at μ = 1e-2, would dominate them).
Vec2 interpolate(const std::vector<Sample>& s, double t) {
  const auto it = std::lower_bound(s.begin(), s.end(), t, [](const Sample& a, double v) { return a.t < v; });
  const auto i = it - s.begin();
  if (i < 2 || i + 1 >= static_cast<long>(s.size())) return {NAN, NAN};
  Vec2 r(0, 0);
  for (long j = i - 2; j <= i + 1; ++j) {
    double w = 1;
    for (long k = i - 2; k <= i + 1; ++k)
      if (k != j) w *= (t - s[static_cast<std::size_t>(k)].t) / (s[static_cast<std::size_t>(j)].t - s[static_cast<std::size_t>(k)].t);
    r += w * Vec2(s[static_cast<std::size_t>(j)].alpha, s[static_cast<std::size_t>(j)].beta);
  }
  return r;
}

struct Measured {
  std::array<double, kApproxCount> err{};
  double averaged_vs_first_kind = NAN;  ///< the averaged driver's marked trajectory against the direct first-kind points
  double averaged_vs_mean = NAN;        ///< ... against the mean motion
  std::string fallback;
  std::size_t samples = 0;
  /// Compensating push: the track errors, max over the samples of the actual motion of |h − h0|/|∇h| for the
  /// lines h = Φ (kinematic), Φ + μΨ (F = F0), Φ − μΨ (the opposite reading), Φ + μ(Ψ + ½T) (guiding centre,
  /// T = f α′² + P β′² at the kinematic rates): the distance from the line, whatever the schedule on it.
  std::array<double, 4> track{};
};
constexpr std::array<const char*, 4> kTrackNames = {"Phi = Phi0 (kinematic)", "F = F0 (potential)",
                                                    "Phi - mu Psi = const (opposite)", "guiding-centre line"};

CardanParameters params(double a, double mu) {
  CardanParameters p;  // P 1.2, Q 1.5, R 1.1, S 0.2, φ 0.5
  p.a = a, p.omega = 1, p.Omega = 1 / mu;
  return p;
}

/// The errors of every approximation over one base revolution from (0.3, 0.2) (see docs/cardan.md, "How well").
/// Compensating push: against the actual motion, sampled 400 times (its nutation is O(μ²)). Released gyro:
/// against the mean motion, the midpoints of each first-kind marked point and the next second-kind one (the
/// two ends of a diameter of the nutation ellipse: the midpoint is its centre to O(μ²)).
Measured measure(double a, bool released, double mu, bool with_averaged = true) {
  const CardanParameters p = params(a, mu);
  const CardanGyro<double> g(p);
  const double a0 = 0.3, b0 = 0.2, t_end = 2 * std::numbers::pi;
  const CardanInitial ic = released ? CardanInitial::released(a0, b0) : CardanInitial::compensating(g, a0, b0);
  gyro::Dop853Options o;
  // the reference: after the compensating push it differs from a run at rtol = atol = 1e-12 by < 1e-12 rad at
  // every sample (μ = 1e-2 ... 1e-5, a = 0 and 0.3; docs/cardan.md), under the smallest error measured
  // (3e-11 rad). The released gyro's mean points are the nutation centres to O(μ²), which resolves the O(μ)
  // errors measured against them.
  o.tolerances.rtol = 1e-13, o.tolerances.atol = 1e-13;
  o.max_steps = 2'000'000'000;
  std::vector<Sample> ref, first, second;
  if (!released) {
    o.output = gyro::OutputSchedule::uniform(t_end / 400);
    gyro::integrate_dop853(g, 0.0, ic.state(g), t_end, [&](double t, const auto& x) { ref.push_back({t, x[0], x[1]}); },
                           o);
  } else {
    auto obs = gyro::observe([](double, const CardanGyro<double>::State&) {},
                             [&](const gyro::Event<double, 4>& e) {
                               const auto m = gyro::to_marked_point(g, e);
                               (m.kind == gyro::MarkKind::first ? first : second).push_back({m.t, m.alpha, m.beta});
                               return true;
                             });
    gyro::integrate_dop853(gyro::marked_point_events(g), 0.0, ic.state(g), t_end, obs, o);
    std::size_t j = 0;
    for (const auto& f : first) {
      while (j < second.size() && second[j].t < f.t) ++j;
      if (j == second.size()) break;
      const auto& s = second[j];
      ref.push_back({0.5 * (f.t + s.t), 0.5 * (f.alpha + s.alpha), 0.5 * (f.beta + s.beta)});
    }
  }
  Measured m;
  m.samples = ref.size();
  if (!released) {
    const gyro::GuidingCentreTrajectory<double> gc(p);
    const auto level = [&](int k, double al, double be) {
      switch (k) {
        case 0: return g.Phi(al, be);
        case 1: return g.Phi(al, be) + mu * g.Psi(al, be);
        case 2: return g.Phi(al, be) - mu * g.Psi(al, be);
        default: return gc.energy_level(Vec2(al, be));
      }
    };
    for (int k = 0; k < 4; ++k) {
      const double h0 = level(k, a0, b0), d = 1e-6;  // ∇h by central differences: relative error 1e-12
      double worst = 0;
      for (const auto& q : ref) {
        const double ga = (level(k, q.alpha + d, q.beta) - level(k, q.alpha - d, q.beta)) / (2 * d);
        const double gb = (level(k, q.alpha, q.beta + d) - level(k, q.alpha, q.beta - d)) / (2 * d);
        worst = std::max(worst, std::abs(level(k, q.alpha, q.beta) - h0) / std::hypot(ga, gb));
      }
      m.track[static_cast<std::size_t>(k)] = worst;
    }
  }
  const Vec2 x0(a0, b0);
  m.err[kKinematic] = max_error(gyro::KinematicTrajectory<double>(p), x0, ref);
  m.err[kHalfP] = max_error(PotentialTrajectory<double>(p, PotentialSchedule::half_p), x0, ref);
  m.err[kFullP] = max_error(PotentialTrajectory<double>(p, PotentialSchedule::full_p), x0, ref);
  m.err[kCosBeta] = max_error(PotentialTrajectory<double>(p, PotentialSchedule::cos_beta), x0, ref);
  m.err[kPhaseMatched] = max_error(PotentialTrajectory<double>(p, PotentialSchedule::phase_matched), x0, ref);
  m.err[kOppositeHalfP] =
      max_error(PotentialTrajectory<double>(p, PotentialSchedule::half_p, PotentialSign::opposite), x0, ref);
  m.err[kGuiding] = max_error(gyro::GuidingCentreTrajectory<double>(p), x0, ref);
  // the centre of the first nutation ellipse of (3.1), (α0 − ωM2/(A√f0), β0 + ωM1/(A√P)): (α0, β0) after the
  // compensating push (M = 0)
  const gyro::FirstOrderNutation<double> nut(g, ic);
  const Vec2 centre(a0 - nut.omega * nut.M2 / (nut.A * nut.sqrt_f0), b0 + nut.omega * nut.M1 / (nut.A * nut.sqrt_P));
  m.err[kGuidingFromCentre] = max_error(gyro::GuidingCentreTrajectory<double>(p), centre, ref);
  if (released && with_averaged) {
    const auto res = gyro::marked_point_average(g, ic, t_end);
    m.fallback = res.fallback;
    double w1 = 0, w2 = 0;
    for (const auto& q : res.macro_points) {
      const Vec2 f = interpolate(first, q.t), c = interpolate(ref, q.t);
      if (f.allFinite()) w1 = std::max({w1, std::abs(q.alpha - f[0]), std::abs(q.beta - f[1])});
      if (c.allFinite()) w2 = std::max({w2, std::abs(q.alpha - c[0]), std::abs(q.beta - c[1])});
    }
    m.averaged_vs_first_kind = w1, m.averaged_vs_mean = w2;
  }
  return m;
}

/// Least-squares slope of log(err) against log(μ), and the standard error of the slope.
struct Fit {
  double slope, stderr_;
};
Fit fit_slope(const std::vector<double>& mu, const std::vector<double>& err) {
  const double n = static_cast<double>(mu.size());
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < mu.size(); ++i) sx += std::log(mu[i]), sy += std::log(err[i]);
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < mu.size(); ++i) {
    const double dx = std::log(mu[i]) - mx;
    sxx += dx * dx, sxy += dx * (std::log(err[i]) - my);
  }
  const double b = sxy / sxx;
  double rss = 0;
  for (std::size_t i = 0; i < mu.size(); ++i) {
    const double r = std::log(err[i]) - my - b * (std::log(mu[i]) - mx);
    rss += r * r;
  }
  return {b, n > 2 ? std::sqrt(rss / (n - 2) / sxx) : 0.0};
}

void print_table(double a, bool released, const std::vector<double>& mus, const std::vector<Measured>& ms) {
  std::printf("\n### a = %g, %s\n\n| approximation |", a, released ? "released gyro (vs the mean motion)" : "compensating push");
  for (double mu : mus) std::printf(" mu = %.0e |", mu);
  std::printf(" slope |\n|---|");
  for (std::size_t i = 0; i < mus.size(); ++i) std::printf("---|");
  std::printf("---|\n");
  for (int k = 0; k < kApproxCount; ++k) {
    std::printf("| %s |", kApproxNames[static_cast<std::size_t>(k)]);
    std::vector<double> e;
    for (const auto& m : ms) std::printf(" %.2e |", m.err[static_cast<std::size_t>(k)]), e.push_back(m.err[static_cast<std::size_t>(k)]);
    const auto f = fit_slope(mus, e);
    std::printf(" %.2f ± %.2f |\n", f.slope, f.stderr_);
  }
  if (released) {
    std::vector<double> e1, e2;
    std::printf("| averaged driver vs direct first-kind points |");
    for (const auto& m : ms) std::printf(" %.2e |", m.averaged_vs_first_kind), e1.push_back(m.averaged_vs_first_kind);
    std::printf(" %.2f |\n| averaged driver vs the mean motion |", fit_slope(mus, e1).slope);
    for (const auto& m : ms) std::printf(" %.2e |", m.averaged_vs_mean), e2.push_back(m.averaged_vs_mean);
    std::printf(" %.2f |\n", fit_slope(mus, e2).slope);
    for (const auto& m : ms)
      if (!m.fallback.empty()) std::printf("(fallback: %s)\n", m.fallback.c_str());
  } else {
    std::printf("\ntrack errors (distance of the actual motion from the line, any schedule):\n\n| line |");
    for (double mu : mus) std::printf(" mu = %.0e |", mu);
    std::printf(" slope |\n|---|");
    for (std::size_t i = 0; i < mus.size(); ++i) std::printf("---|");
    std::printf("---|\n");
    for (std::size_t k = 0; k < 4; ++k) {
      std::vector<double> e;
      std::printf("| %s |", kTrackNames[k]);
      for (const auto& m : ms) std::printf(" %.2e |", m.track[k]), e.push_back(m.track[k]);
      std::printf(" %.2f |\n", fit_slope(mus, e).slope);
    }
  }
  std::fflush(stdout);
}

}  // namespace

// ---------------------------------------------------------------- the schedule's ingredients

TEST_CASE("the kinematic accelerations and inertial terms and the phase gradient agree with finite differences",
          "[analysis][cardan][potential]") {
  CardanParameters p = params(0.3, 1e-3);
  const CardanGyro<double> g(p);
  for (const Vec2& q : {Vec2(0.3, 0.2), Vec2(-1.1, 0.5), Vec2(2.4, -0.7)}) {
    const auto v = gyro::kinematic_rates(g, q[0], q[1]);
    // Central differences with h and 2h: the error of the h one is (d(2h) − d(h))/3 to O(h⁴) (Richardson);
    // the check allows twice that plus the round-off 1e-16/h.
    const auto fd_check = [](double exact, const auto& d) {
      const double h = 1e-4, dh = d(h), d2h = d(2 * h);
      CHECK_THAT(exact, WithinAbs(dh, 2 * std::abs(d2h - dh) / 3 + 1e-11));
    };
    // the acceleration is the derivative of the rates along the flow
    const auto acc = gyro::kinematic_accelerations(g, q[0], q[1]);
    for (int i : {0, 1})
      fd_check(acc[i], [&](double h) {
        return (gyro::kinematic_rates(g, q[0] + h * v[0], q[1] + h * v[1])[i] -
                gyro::kinematic_rates(g, q[0] - h * v[0], q[1] - h * v[1])[i]) /
               (2 * h);
      });
    const auto J = gyro::kinematic_inertial_terms(g, q[0], q[1]);
    CHECK_THAT(J[0], WithinAbs(g.P() * acc[1] - 0.5 * g.df(q[1]) * v[0] * v[0], 1e-14));
    CHECK_THAT(J[1], WithinAbs(g.f(q[1]) * acc[0] + g.df(q[1]) * v[0] * v[1], 1e-14));
    // ∇ψ against central differences of ψ, and ψ turns at ±Φ⁰ along the flow
    const auto gp = gyro::kinematic_phase_gradient(g, q[0], q[1]);
    fd_check(gp[0], [&](double h) {
      return (gyro::kinematic_phase(g, q[0] + h, q[1]) - gyro::kinematic_phase(g, q[0] - h, q[1])) / (2 * h);
    });
    fd_check(gp[1], [&](double h) {
      return (gyro::kinematic_phase(g, q[0], q[1] + h) - gyro::kinematic_phase(g, q[0], q[1] - h)) / (2 * h);
    });
    CHECK_THAT(std::abs(gp.dot(v)), WithinRel(g.Phi0_norm(), 1e-13));
  }
}

TEST_CASE("the potential trajectory stays on F = F0 while the opposite reading and (1.9) do not",
          "[analysis][cardan][potential]") {
  const double mu = 1e-3;
  const CardanParameters p = params(0.3, mu);
  const CardanGyro<double> g(p);
  const double a0 = 0.3, b0 = 0.2, T = 2 * std::numbers::pi;
  const double G0 = g.F(a0, b0) / g.Omega();
  gyro::Dop853Options o;
  o.tolerances.rtol = 1e-12, o.tolerances.atol = 1e-12;
  o.output = gyro::OutputSchedule::uniform(T / 500);
  const auto drift = [&](const auto& model, long& steps, double& grad) {
    double worst = 0;
    grad = 0;
    const auto r = gyro::integrate_dop853(
        model, 0.0, Vec2(a0, b0), T,
        [&](double, const Vec2& x) {
          worst = std::max(worst, std::abs(g.F(x[0], x[1]) / g.Omega() - G0));
          grad = std::max(grad, std::hypot(g.F_alpha(x[0], x[1]), g.F_beta(x[0], x[1])) / g.Omega());
        },
        o);
    steps = r.stats.steps;
    return worst;
  };
  for (auto s : {PotentialSchedule::half_p, PotentialSchedule::full_p, PotentialSchedule::cos_beta,
                 PotentialSchedule::phase_matched}) {
    CAPTURE(gyro::schedule_name(s));
    long steps = 0;
    double grad = 0;
    const double d = drift(PotentialTrajectory<double>(p, s), steps, grad);
    // The rates are tangent to the level lines of F, so F moves only by the integrator's error: each accepted
    // step's local error is kept below atol + rtol |x| per component (|x| < 1 here), which moves F by at most
    // |∇F/Ω| √2 (atol + rtol); summed over the steps that bounds the drift (the 500 outputs are dense-output
    // values, of the same order).
    const double bound = static_cast<double>(steps) * grad * std::sqrt(2.0) * (1e-12 + 1e-12);
    CHECK(d < bound);
  }
  long steps = 0;
  double grad = 0;
  // the other reading of ∓ keeps Φ − μΨ: F moves by 2μ ΔΨ, and (1.9) keeps Φ: F moves by μ ΔΨ (ΔΨ ~ 0.1 here)
  const double opp =
      drift(PotentialTrajectory<double>(p, PotentialSchedule::half_p, PotentialSign::opposite), steps, grad);
  const double kin = drift(gyro::KinematicTrajectory<double>(p), steps, grad);
  CHECK(opp > 1e-2 * mu);
  CHECK(kin > 1e-2 * mu);
}

TEST_CASE("for a = 0 and inertialess frames (P = Q = R and S = 0) the schedule is (1.9) and so is the motion",
          "[analysis][cardan][potential]") {
  CardanParameters p = params(0.0, 1e-2);
  // P = Q = R makes f = P cos²β vanish at β = ±π/2, which CardanParameters rejects: Q exceeds R by 1e-14,
  // which moves the rates by O(μ (Q − R)) = 1e-16, below the round-off checked
  p.P = p.R = 1.3, p.Q = 1.3 + 1e-14, p.S = 0;
  const gyro::KinematicTrajectory<double> kin(p);
  const PotentialTrajectory<double> half(p, PotentialSchedule::half_p), full(p, PotentialSchedule::full_p),
      matched(p, PotentialSchedule::phase_matched), opposite(p, PotentialSchedule::half_p, PotentialSign::opposite);
  const gyro::GuidingCentreTrajectory<double> gc(p);
  double full_dev = 0;
  for (double al = -3; al <= 3; al += 0.5)
    for (double be = -1.2; be <= 1.2; be += 0.3) {
      Vec2 vk, vh, vf, vm, vg, vo;
      kin.rhs(0, Vec2(al, be), vk), half.rhs(0, Vec2(al, be), vh), full.rhs(0, Vec2(al, be), vf);
      matched.rhs(0, Vec2(al, be), vm), gc.rhs(0, Vec2(al, be), vg), opposite.rhs(0, Vec2(al, be), vo);
      // (Φ_β + μRΦΦ_β)/(cos β + μRΦ cos β) = Φ_β/cos β identically: equal to round-off, ~10 ulp of |v| ≤ 3
      const double tol = 1e-14 * (1 + vk.norm());
      CHECK((vh - vk).norm() < tol);
      CHECK((vm - vk).norm() < tol);
      CHECK((vg - vk).norm() < tol);
      // the limit fixes r's sign relative to Ψ's, not the overall sign: the opposite reading reduces too (the
      // line F = F0 fixes that, see the F = F0 test)
      CHECK((vo - vk).norm() < tol);
      full_dev = std::max(full_dev, (vf - vk).norm());
    }
  // the "simplified" denominator cos β + μp does not reduce: it is off by ~μ|p|/2 |v| (μ = 1e-2, |p| up to 2.6)
  CHECK(full_dev > 1e-3);
  // away from the limit the paper's schedule is not (1.9): S ≠ 0 alone moves it by ~μ S
  CardanParameters q = p;
  q.S = 0.2;
  Vec2 vk, vh;
  gyro::KinematicTrajectory<double>(q).rhs(0, Vec2(0.3, 0.2), vk);
  PotentialTrajectory<double>(q, PotentialSchedule::half_p).rhs(0, Vec2(0.3, 0.2), vh);
  CHECK((vh - vk).norm() > 1e-5);
  // and the motion itself: the rotor axis stays fixed in inertial space after the compensating push, so the
  // full equations follow (1.9) to the integrator's error (rtol 1e-12 over 70 nutation cycles: < 1e-9)
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::compensating(g, 0.3, 0.2);
  std::vector<Sample> ref;
  gyro::Dop853Options o;
  o.tolerances.rtol = 1e-12, o.tolerances.atol = 1e-12;
  o.output = gyro::OutputSchedule::uniform(0.05);
  gyro::integrate_dop853(g, 0.0, ic.state(g), 2 * std::numbers::pi,
                         [&](double t, const auto& x) { ref.push_back({t, x[0], x[1]}); }, o);
  CHECK(max_error(kin, Vec2(0.3, 0.2), ref) < 1e-9);
  CHECK(max_error(half, Vec2(0.3, 0.2), ref) < 1e-9);
}

// ---------------------------------------------------------------- how well each approximates the motion

namespace {
/// Asserts the fitted slope: within three standard errors of the fit, plus the change of the local slope
/// across the range (the next order's share, measured), plus 0.02 for the reference's error (< 1e-12 rad
/// against errors ≥ 3e-9 here: < 1e-3 relative, a slope error below 1e-3; 0.02 also covers the O(μ²) share of
/// the released gyro's mean points).
void check_slope(const char* what, const std::vector<double>& mus, const std::vector<double>& err, double expected) {
  const auto f = fit_slope(mus, err);
  const std::size_t n = mus.size();
  const double s_hi = std::log(err[0] / err[1]) / std::log(mus[0] / mus[1]);
  const double s_lo = std::log(err[n - 2] / err[n - 1]) / std::log(mus[n - 2] / mus[n - 1]);
  const double band = 3 * f.stderr_ + std::abs(s_hi - s_lo) + 0.02;
  INFO(what << ": slope " << f.slope << " +- " << f.stderr_ << ", band " << band);
  CHECK(std::abs(f.slope - expected) < band);
}
std::vector<double> column(const std::vector<Measured>& ms, int k) {
  std::vector<double> e;
  for (const auto& m : ms) e.push_back(m.err[static_cast<std::size_t>(k)]);
  return e;
}
}  // namespace

TEST_CASE("compensating push: the guiding centre is O(mu^2) and every F = F0 schedule and (1.9) O(mu) and phase-matched wins on F = F0",
          "[analysis][cardan][potential]") {
  const std::vector<double> mus = {1e-3, 3e-4, 1e-4};
  for (double a : {0.0, 0.3}) {
    CAPTURE(a);
    std::vector<Measured> ms;
    for (double mu : mus) ms.push_back(measure(a, false, mu, false));
    check_slope("guiding centre", mus, column(ms, kGuiding), 2);
    // the lines themselves: F = F0 is O(μ) from the actual track, so no schedule on it does better than O(μ);
    // the guiding-centre line is O(μ²)
    std::vector<double> track_F, track_gc;
    for (const auto& m : ms) track_F.push_back(m.track[1]), track_gc.push_back(m.track[3]);
    check_slope("track of F = F0", mus, track_F, 1);
    check_slope("track of the guiding-centre line", mus, track_gc, 2);
    // and the phase-matched schedule adds nothing to its line's distance at O(μ): its error (max-norm, ≤ the
    // Euclidean distance) is within its O(μ²) phase error of the track error (5 % at μ ≤ 1e-3 allows a
    // coefficient up to 50 μ² / (μ · 1e-3 rad))
    for (const auto& m : ms) CHECK(m.err[kPhaseMatched] < 1.05 * m.track[1]);
    for (int k : {kKinematic, kHalfP, kFullP, kCosBeta, kPhaseMatched})
      check_slope(kApproxNames[static_cast<std::size_t>(k)], mus, column(ms, k), 1);
    for (const auto& m : ms) {
      // the winner overall, by two orders of magnitude at μ = 1e-3
      for (int k = 0; k < kApproxCount; ++k)
        if (k != kGuiding && k != kGuidingFromCentre) CHECK(m.err[kGuiding] < 0.05 * m.err[static_cast<std::size_t>(k)]);
      // the best schedule on F = F0, and better than (1.9)
      for (int k : {kKinematic, kHalfP, kFullP, kCosBeta}) CHECK(m.err[kPhaseMatched] < m.err[static_cast<std::size_t>(k)]);
    }
  }
}

TEST_CASE("the guiding-centre motion keeps its energy level to O(mu^2)", "[analysis][cardan][potential]") {
  // Φ + μ(Ψ + ½T) is the energy (1.4) with the kinematic rates; the first-order rates keep it up to their own
  // O(μ²) error, so its drift over one base revolution falls like μ²
  const std::vector<double> mus = {1e-2, 3e-3, 1e-3};
  for (double a : {0.0, 0.3}) {
    CAPTURE(a);
    std::vector<double> drift;
    for (double mu : mus) {
      const gyro::GuidingCentreTrajectory<double> gc(params(a, mu));
      const double E0 = gc.energy_level(Vec2(0.3, 0.2));
      double worst = 0;
      gyro::Dop853Options o;
      o.tolerances.rtol = 1e-13, o.tolerances.atol = 1e-13;  // its error ~1e-12, under the 1e-8 drifts measured
      o.output = gyro::OutputSchedule::uniform(0.01);
      gyro::integrate_dop853(gc, 0.0, Vec2(0.3, 0.2), 2 * std::numbers::pi,
                             [&](double, const Vec2& x) { worst = std::max(worst, std::abs(gc.energy_level(x) - E0)); }, o);
      drift.push_back(worst);
    }
    check_slope("energy level drift", mus, drift, 2);
  }
}

TEST_CASE("released gyro against the mean motion: every continuous approximation is O(mu) and the best is the "
          "guiding centre from the nutation centre while the averaged driver follows the first-kind points",
          "[analysis][cardan][potential]") {
  const std::vector<double> mus = {1e-3, 3e-4, 1e-4};
  for (double a : {0.0, 0.3}) {
    CAPTURE(a);
    std::vector<Measured> ms;
    for (double mu : mus) ms.push_back(measure(a, true, mu, true));
    for (int k : {kKinematic, kHalfP, kPhaseMatched, kGuiding, kGuidingFromCentre})
      check_slope(kApproxNames[static_cast<std::size_t>(k)], mus, column(ms, k), 1);
    for (const auto& m : ms) {
      CHECK(m.fallback.empty());
      for (int k = 0; k < kApproxCount; ++k)
        if (k != kGuidingFromCentre) CHECK(m.err[kGuidingFromCentre] < m.err[static_cast<std::size_t>(k)]);
      // the marked trajectory is the first-kind points (to the macro tolerance 1e-8 and the cubic
      // interpolation's O(ε⁴) ≈ 5e-9 at μ = 1e-3), which sit off the mean motion by the nutation's semi-axis, O(μ)
      CHECK(m.averaged_vs_first_kind < 1e-7);
      CHECK(m.averaged_vs_mean > 10 * m.averaged_vs_first_kind);
    }
    check_slope("averaged vs mean", mus, {ms[0].averaged_vs_mean, ms[1].averaged_vs_mean, ms[2].averaged_vs_mean}, 1);
  }
}

// The table of docs/cardan.md (μ = 1e-2 ... 1e-5), with the same assertions as the default cases over the wider
// range: `build/tests/test_potential_trajectory "[.slow]"`.
TEST_CASE("the error table of the kinematic and potential and guiding-centre trajectories (docs/cardan.md)",
          "[.slow][analysis][cardan][potential]") {
  const std::vector<double> mus = {1e-2, 1e-3, 1e-4, 1e-5};
  for (double a : {0.0, 0.3})
    for (bool released : {false, true}) {
      CAPTURE(a, released);
      std::vector<Measured> ms;
      for (double mu : mus) ms.push_back(measure(a, released, mu));
      print_table(a, released, mus, ms);
      if (!released) {
        check_slope("guiding centre", mus, column(ms, kGuiding), 2);
        for (int k : {kKinematic, kHalfP, kFullP, kCosBeta, kPhaseMatched, kOppositeHalfP})
          check_slope(kApproxNames[static_cast<std::size_t>(k)], mus, column(ms, k), 1);
        for (const auto& m : ms) CHECK(m.err[kPhaseMatched] < 1.1 * m.track[1]);  // 10 %: μ up to 1e-2
      } else {
        for (int k : {kKinematic, kHalfP, kPhaseMatched, kGuiding, kGuidingFromCentre})
          check_slope(kApproxNames[static_cast<std::size_t>(k)], mus, column(ms, k), 1);
        for (const auto& m : ms) {
          CHECK(m.fallback.empty());
          CHECK(m.averaged_vs_first_kind < 1e-4);  // 2.5e-5 at μ = 1e-2, where a cycle drifts 0.08 rad
        }
      }
    }
}

// ---------------------------------------------------------------- the library's curves for the CLI test

namespace {
void write_csv(const std::string& path, const char* header, const std::vector<std::vector<double>>& rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f);
  std::fprintf(f, "%s\n", header);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) std::fprintf(f, i ? ",%.17g" : "%.17g", r[i]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}
}  // namespace

// Run by tests/cli/cardan_curve_cli.cmake (the CLI's curves equal these); hidden from the default run.
TEST_CASE("the library's curves at the CLI's defaults written to GYRO_CURVE_DIR", "[.cli-curves]") {
  const char* dir = std::getenv("GYRO_CURVE_DIR");
  REQUIRE(dir);
  const CardanParameters p;  // the CLI's defaults
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::compensating(g, 0.3, 0.2);
  const double T = g.return_time();
  gyro::Dop853Options o;
  o.tolerances.rtol = 1e-10, o.tolerances.atol = 1e-12;
  o.max_steps = 1'000'000'000;
  o.output = gyro::OutputSchedule::uniform(T / 1000);
  const auto trace = [&](const auto& model) {
    std::vector<std::vector<double>> rows;
    gyro::integrate_dop853(model, 0.0, Vec2(0.3, 0.2), T,
                           [&](double t, const Vec2& x) { rows.push_back({t, x[0], x[1]}); }, o);
    return rows;
  };
  write_csv(std::string(dir) + "/kinematic.csv", "t,alpha,beta", trace(gyro::KinematicTrajectory<double>(p)));
  write_csv(std::string(dir) + "/potential.csv", "t,alpha,beta",
            trace(PotentialTrajectory<double>(p, PotentialSchedule::half_p)));
  gyro::LevelCurveOptions lo;
  lo.step = 2e-3, lo.max_points = 5000;
  std::vector<std::vector<double>> rows;
  for (const auto& q : gyro::energy_trajectory(g, ic, gyro::Point2(0.3, 0.2), 1e-2, lo)) rows.push_back({q[0], q[1]});
  write_csv(std::string(dir) + "/energy.csv", "alpha,beta", rows);
}
