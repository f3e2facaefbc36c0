#include "gyro/analysis/level_curves.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/ode/dop853.hpp"
#include "support/matchers.hpp"

using Catch::Matchers::WithinAbs;
using gyro::testing::IsApprox;

using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;

namespace {
/// The distance from q to the closed polygon through pts (the last point joined to the first).
double distance_to_closed_polygon(const std::vector<gyro::Point2>& pts, const gyro::Point2& q) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const gyro::Point2 a = pts[i], b = pts[(i + 1) % pts.size()], ab = b - a;
    const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + s * ab - q).norm());
  }
  return best;
}
}  // namespace

TEST_CASE("a traced level curve of Phi is the kinematic trajectory, closed, with T from its length",
          "[analysis][cardan][level]") {
  CardanParameters p;
  p.omega = 2, p.Omega = 2e3;  // μ = 1e-3 as before; ω != 1, so a time that drops a factor of ω shows
  const CardanGyro<double> g(p);
  const double Phi0 = g.Phi(0.3, 0.2);
  gyro::LevelCurveOptions opt;
  opt.step = 5e-3;
  const auto pts = gyro::trace_level_curve([&](double a, double b) { return g.Phi(a, b) - Phi0; }, {0.3, 0.2}, opt);
  REQUIRE(pts.size() > 50);
  // a level curve of Φ: the tracer's Newton correction leaves |Φ − Φ0| ≤ 1e-12 |∇Φ|, |∇Φ| ≤ √(κ² + cos²φ) < 1.2
  for (const auto& q : pts) CHECK_THAT(g.Phi(q[0], q[1]), WithinAbs(Phi0, 1e-11));
  // The kinematic trajectory (1.9), integrated independently of the tracer (DOP853, rtol 1e-12): it is closed,
  // back at its start after the return time T = 2π/(ωΦ⁰), and it is the traced curve all the way round: each of
  // its points lies on the traced polygon, within the chord's sagitta step² κ/8 (κ ≲ 5 rad⁻¹ here: 1.6e-5).
  const gyro::KinematicTrajectory<double> kin(p);
  const double T = g.return_time();
  gyro::Dop853Options o;
  o.tolerances.rtol = 1e-12, o.tolerances.atol = 1e-14;
  o.output = gyro::OutputSchedule::uniform(T / 2000);
  std::vector<gyro::Point2> flow;
  const auto end = gyro::integrate_dop853(kin, 0.0, gyro::KinematicTrajectory<double>::State(0.3, 0.2), T,
                                          [&](double, const auto& x) { flow.emplace_back(x[0], x[1]); }, o);
  REQUIRE(flow.size() > 1000);
  CHECK_THAT(end.x, IsApprox(gyro::KinematicTrajectory<double>::State(0.3, 0.2), 1e-9));  // closed after T
  double worst = 0;
  for (const auto& q : flow) worst = std::max(worst, distance_to_closed_polygon(pts, q));
  CHECK(worst < 1.6e-5);
  // and the time along the traced curve, ∫ ds / |v_kin| with |v_kin| = ω |∇Φ| / cos β, is T
  double t_len = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const gyro::Point2 a = pts[i], b = pts[(i + 1) % pts.size()];  // the last segment closes the polygon
    const gyro::Point2 m = 0.5 * (a + b);
    const double speed = g.omega() * std::hypot(g.Phi_beta(m[0], m[1]), g.Phi_alpha(m[0], m[1])) / std::cos(m[1]);
    t_len += (b - a).norm() / speed;
  }
  // midpoint rule on a polygon with steps 5e-3: relative error ~ step² ~ 3e-5
  CHECK_THAT(t_len / T, WithinAbs(1, 1e-4));
}

TEST_CASE("the potential trajectory F = F0 passes through the start and stays in the well",
          "[analysis][cardan][level]") {
  CardanParameters p;
  p.omega = 1, p.Omega = 1e3;
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::released(0.3, 0.2);
  const auto pts = gyro::potential_trajectory(g, ic);
  REQUIRE(pts.size() > 20);
  CHECK_THAT(pts.front(), IsApprox(gyro::Point2(0.3, 0.2), 7e-10));  // (2-norm 1e-9 before: 7e-10 < 1e-9/√2)
  for (const auto& q : pts) CHECK_THAT(gyro::potential_well_margin(g, ic, q[0], q[1]), WithinAbs(0, 1e-6));
}

TEST_CASE("the energy trajectory K = 0 runs beside the first-kind marked points, inside the well",
          "[analysis][cardan][level]") {
  CardanParameters p;
  p.omega = 1, p.Omega = 1e3;
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::released(0.3, 0.2);
  // a first-kind marked point from a direct run
  std::optional<gyro::MarkedPoint<double>> first;
  gyro::Dop853Options o;
  o.tolerances.rtol = o.tolerances.atol = 1e-13;
  gyro::integrate_dop853(gyro::marked_point_events(g), 0.0, ic.state(g), 0.05,
                         gyro::observe([](double, const auto&) {},
                                       [&](const gyro::Event<double, 4>& e) {
                                         const auto m = gyro::to_marked_point(g, e);
                                         if (m.kind == gyro::MarkKind::first && !first) first = m;
                                       }),
                         o);
  REQUIRE(first);
  REQUIRE(gyro::energy_function_K(g, ic, first->alpha, first->beta) > 0);
  gyro::LevelCurveOptions opt;
  opt.step = 2e-3;
  opt.max_points = 50;
  const auto pts = gyro::energy_trajectory(g, ic, {first->alpha, first->beta}, 1e-2, opt);
  REQUIRE(pts.size() > 10);
  // the curve is close to the marked point (within the strip) and inside the well
  CHECK_THAT(pts.front(), IsApprox(gyro::Point2(first->alpha, first->beta), 7e-3));  // (2-norm 1e-2 before)
  for (const auto& q : pts) {
    CHECK(gyro::potential_well_margin(g, ic, q[0], q[1]) > 0);
    const double K = gyro::energy_function_K(g, ic, q[0], q[1]);
    // K ~ Ω³ in size; the corrected point has |K| below the tolerance times |∇K| ~ 1e-12·Ω³/rad
    CHECK_THAT(K, WithinAbs(0, 1e-3));
  }
}
