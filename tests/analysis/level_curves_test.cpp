#include "gyro/analysis/level_curves.hpp"

#include <catch2/catch.hpp>
#include <optional>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/ode/dop853.hpp"

using gyro::CardanGyro;
using gyro::CardanInitial;
using gyro::CardanParameters;

TEST_CASE("a traced level curve of Phi is the kinematic trajectory, closed, with T from its length",
          "[analysis][cardan][level]") {
  CardanParameters p;
  p.omega = 1, p.Omega = 1e3;
  const CardanGyro<double> g(p);
  const double Phi0 = g.Phi(0.3, 0.2);
  gyro::LevelCurveOptions opt;
  opt.step = 5e-3;
  const auto pts = gyro::trace_level_curve([&](double a, double b) { return g.Phi(a, b) - Phi0; }, {0.3, 0.2}, opt);
  REQUIRE(pts.size() > 50);
  CHECK((pts.back() - pts.front()).norm() < opt.step);  // closed (|Φ0| > |κ|)
  for (const auto& q : pts) CHECK(std::abs(g.Phi(q[0], q[1]) - Phi0) < 1e-11);
  // independent check: the time along the traced curve, ∫ ds / |v_kin|, is the return time T
  double T = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const gyro::Point2 m = 0.5 * (pts[i] + pts[i + 1]);
    const double cb = std::cos(m[1]);
    const double speed = std::hypot(g.Phi_beta(m[0], m[1]) / cb, g.Phi_alpha(m[0], m[1]) / cb) * g.omega();
    T += (pts[i + 1] - pts[i]).norm() / speed;
  }
  T += (pts.front() - pts.back()).norm() / (std::hypot(g.Phi_beta(0.3, 0.2), g.Phi_alpha(0.3, 0.2)) / std::cos(0.2));
  // midpoint rule on a polygon with steps 5e-3: relative error ~ step² ~ 1e-5
  CHECK(std::abs(T / g.return_time() - 1) < 1e-3);
}

TEST_CASE("the potential trajectory F = F0 passes through the start and stays in the well",
          "[analysis][cardan][level]") {
  CardanParameters p;
  p.omega = 1, p.Omega = 1e3;
  const CardanGyro<double> g(p);
  const auto ic = CardanInitial::released(0.3, 0.2);
  const auto pts = gyro::potential_trajectory(g, ic);
  REQUIRE(pts.size() > 20);
  CHECK((pts.front() - gyro::Point2(0.3, 0.2)).norm() < 1e-9);
  for (const auto& q : pts) CHECK(std::abs(gyro::potential_well_margin(g, ic, q[0], q[1]) - 0) < 1e-6);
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
  CHECK((pts.front() - gyro::Point2(first->alpha, first->beta)).norm() < 1e-2);
  for (const auto& q : pts) {
    CHECK(gyro::potential_well_margin(g, ic, q[0], q[1]) > 0);
    const double K = gyro::energy_function_K(g, ic, q[0], q[1]);
    // K ~ Ω³ in size; the corrected point has |K| below the tolerance times |∇K| ~ 1e-12·Ω³/rad
    CHECK(std::abs(K) < 1e-3);
  }
}
