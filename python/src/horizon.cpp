// The gyrohorizoncompass's library (seed 002); gyro.horizon(...) is the CLI's own subcommand (command.cpp).
// gyro.BaseTrajectory (the CLI's ship tracks, or a Python callable) and gyro.HorizonCompass, the model
// on it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include "common.hpp"
#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/heading.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/horizon_observables.hpp"

namespace gyro::py {
namespace {

struct HorizonOptions {
  double latitude_deg, longitude_deg, speed, course_deg;
  std::string route, manoeuvre;
  double manoeuvre_start, speed_final, manoeuvre_duration, turn_angle_deg, turn_rate_deg_s;
  double delta, detuning, tilt0_arcmin, tilt0_azimuth_deg;
  std::string start;
  double t_end, dt_out, rtol;
};

AnyBaseTrajectory<double> make_base(const HorizonOptions& o, const EarthParameters& E) {
  const GeoPoint start{deg(o.latitude_deg), deg(o.longitude_deg)};
  const auto route = o.route == "great-circle" ? Route::great_circle : Route::rhumb_line;
  const double course = deg(o.course_deg);
  if (o.manoeuvre == "none") {
    if (o.speed == 0) return at_rest<double>(E, start);
    return straight_run<double>(E, start, course, o.speed, route);
  }
  if (o.manoeuvre == "speed-change")
    return speed_change<double>(E, start, course, o.speed, o.speed_final, o.manoeuvre_start, o.manoeuvre_duration,
                                route);
  if (o.manoeuvre == "turn")
    return turn<double>(E, start, course, o.speed, o.manoeuvre_start, deg(o.turn_angle_deg), deg(o.turn_rate_deg_s),
                        route);
  if (o.manoeuvre == "circulation") return circulation<double>(E, start, course, o.speed, deg(o.turn_rate_deg_s));
  throw InvalidParameter("manoeuvre", "none, speed-change, turn or circulation", "'" + o.manoeuvre + "'");
}

using Compass = HorizonCompass<double>;
/// The runs' observer, type-erased: gyro.horizon and HorizonCompass.run share one instantiation of the driver.
using Observer = std::function<bool(double, const Compass::State&)>;

void validate_latitude_deg(double lat) {
  detail::require_finite("latitude-deg", lat);
  if (!(std::abs(lat) < 90)) throw InvalidParameter("latitude-deg", "|latitude-deg| < 90", detail::format_value(lat));
}

/// A base trajectory given by a Python callable f(t [s]) -> (r1, v1, a1), three 3-vectors in the inertial frame
/// (unit local vertical, its first and second time derivatives [1/s, 1/s^2]); called with the GIL, which a run
/// otherwise releases.
struct CallableBase {
  using Scalar = double;
  std::shared_ptr<nb::object> f;  // destroyed with the GIL held: the last owner is the Python object
  BaseSample<double> sample(double t) const {
    nb::gil_scoped_acquire gil;
    const nb::object out = (*f)(t);
    std::tuple<Eigen::Vector3d, Eigen::Vector3d, Eigen::Vector3d> v;
    if (!nb::try_cast(out, v))
      throw InvalidParameter("base", "f(t) returning (r1, v1, a1), three 3-vectors",
                             nb::cast<std::string>(nb::repr(out)) + " at t = " + detail::format_value(t));
    return {std::get<0>(v), std::get<1>(v), std::get<2>(v)};
  }
};

using Base = AnyBaseTrajectory<double>;

/// The compass's run from x0, as gyro.horizon's columns t, tilt_n, tilt_e, azimuth_error, norm_r_minus_1, h_dot_r.
nb::dict compass_run(const Compass& compass, const Compass::State& x0, double t_end, double dt_out, double rtol) {
  detail::require_positive("t-end", t_end);
  detail::require_positive("dt-out", dt_out);
  require_tolerance("rtol", rtol);
  HorizonIntegrationOptions hopt;
  hopt.dt_out = dt_out;
  hopt.rtol = rtol;
  Columns csv({"t", "tilt_n", "tilt_e", "azimuth_error", "norm_r_minus_1", "h_dot_r"});
  SignalPoll poll;
  const Polled<Compass> polled(compass, poll);
  run_released([&] {
    return integrate_horizon(polled, 0, x0, t_end, Observer([&](double t, const Compass::State& x) {
          require_finite_state(t, x);
          const auto ob = horizon_observables(compass.base().sample(t), x);
          const auto [m_norm, m_hr] = compass.monitors(x);
          csv.row({t, ob.tilt_n, ob.tilt_e, ob.azimuth_error, m_norm, m_hr});
          poll.poll();
          return true;
        }), hopt);
  });
  return csv.to_dict();
}

void bind_horizon_classes(nb::module_& m) {
  using namespace nb::literals;
  nb::class_<Base>(m, "BaseTrajectory",
                   "The base's motion: r1(t), the unit local vertical of the base point in the inertial frame (z the "
                   "Earth's axis), with its derivatives v1 [1/s] and a1 [1/s^2]. BaseTrajectory(f) takes a Python "
                   "callable f(t [s]) -> (r1, v1, a1); BaseTrajectory.ship(...) the CLI's ship tracks.")
      .def(
          "__init__",
          [](Base* b, nb::object f) {
            if (!PyCallable_Check(f.ptr()))
              throw InvalidParameter("base", "a callable f(t) -> (r1, v1, a1)", nb::cast<std::string>(nb::repr(f)));
            new (b) Base(CallableBase{std::make_shared<nb::object>(std::move(f))});
          },
          "f"_a)
      .def_static(
          "ship",
          [](double latitude_deg, double longitude_deg, double speed, double course_deg, const std::string& route,
             const std::string& manoeuvre, double manoeuvre_start, double speed_final, double manoeuvre_duration,
             double turn_angle_deg, double turn_rate_deg_s) {
            validate_latitude_deg(latitude_deg);
            detail::require_finite("longitude-deg", longitude_deg);
            detail::require_finite("course-deg", course_deg);
            detail::require_non_negative("speed", speed);
            if (route != "rhumb" && route != "great-circle")
              throw InvalidParameter("route", "rhumb or great-circle", "'" + route + "'");
            HorizonOptions o{latitude_deg, longitude_deg, speed, course_deg, route, manoeuvre, manoeuvre_start,
                             speed_final, manoeuvre_duration, turn_angle_deg, turn_rate_deg_s, 0, 0, 0, 0, "ideal",
                             1, 1, 1e-11};
            return make_base(o, EarthParameters{});
          },
          nb::kw_only(), "latitude_deg"_a = 60.0, "longitude_deg"_a = 0.0, "speed"_a = 0.0, "course_deg"_a = 0.0,
          "route"_a = "rhumb", "manoeuvre"_a = "none", "manoeuvre_start"_a = 3600.0, "speed_final"_a = 10.0,
          "manoeuvre_duration"_a = 600.0, "turn_angle_deg"_a = 90.0, "turn_rate_deg_s"_a = 1.0,
          "A ship's track as gyro.horizon takes it: start [deg], speed [m/s], course [deg], route 'rhumb' or "
          "'great-circle', manoeuvre 'none', 'speed-change', 'turn' or 'circulation' with its options")
      .def(
          "sample",
          [](const Base& b, double t) {
            const auto s = b.sample(t);
            return std::make_tuple(Eigen::Vector3d(s.r1), Eigen::Vector3d(s.v1), Eigen::Vector3d(s.a1));
          },
          "t"_a, "(r1, v1 [1/s], a1 [1/s^2]) at t [s]")
      .def("breakpoints", &Base::breakpoints, "the times [s] where the acceleration is not smooth");

  nb::class_<Compass>(m, "HorizonCompass",
                      "The gyrohorizoncompass (1.2) on a base trajectory: H' = a m R r x (a1 + (g/R) r1) (+ the "
                      "imbalance (6.1)), r' = H x r/(a m R); state x = (H [kg m^2/s], r [-]).")
      .def(
          "__init__",
          [](Compass* c, const Base& base, double delta, double detuning) {
            HorizonCompassParameters p;
            p.delta = delta;
            p.detuning = detuning;
            new (c) Compass(p, base);
          },
          "base"_a, nb::kw_only(), "delta"_a = 0.0, "detuning"_a = 0.0,
          "delta: generalized imbalance (6.3) [rad]; detuning: relative error of H/(a m R) [-]")
      .def_prop_ro("base", [](const Compass& c) { return c.base(); })
      .def(
          "rhs",
          [](const Compass& c, double t, const Compass::State& x) {
            Compass::State dx;
            c.rhs(t, x, dx);
            return dx;
          },
          "t"_a, "x"_a, "dx/dt at (t [s], x)")
      .def("ideal_start", &Compass::ideal_start, "t0"_a, "the ideal start (1.5): r = r1, H = a m R r1 x v1")
      .def("steady_start", &Compass::steady_start, "t0"_a,
           "the imbalanced compass's quasi-steady start on a steady course (first order in delta)")
      .def("tilted_start", &Compass::tilted_start, "t0"_a, "tilt_n"_a, "tilt_e"_a,
           "r tilted by (tilt_n, tilt_e) [rad] from r1 towards north/east, H = a m R r x v1")
      .def("monitors", &Compass::monitors, "x"_a, "(|r| - 1, H.r/|H|): both 0 on the compass's manifold")
      .def(
          "observables",
          [](const Compass& c, double t, const Compass::State& x) {
            const auto ob = horizon_observables(c.base().sample(t), x);
            return std::make_tuple(ob.tilt_n, ob.tilt_e, ob.azimuth_error);
          },
          "t"_a, "x"_a, "(tilt_n, tilt_e, azimuth_error) [rad] of state x at t")
      .def(
          "run",
          [](const Compass& c, const Compass::State& x0, double t_end, double dt_out, double rtol) {
            return compass_run(c, x0, t_end, dt_out, rtol);
          },
          "x0"_a, nb::kw_only(), "t_end"_a, "dt_out"_a = 60.0, "rtol"_a = 1e-11,
          "DOP853 from (0, x0) to t_end, outputs every dt_out [s] (integrate_horizon, as gyro.horizon): a dict "
          "t [s], tilt_n, tilt_e, azimuth_error [rad], norm_r_minus_1, h_dot_r [-]");
}

}  // namespace

void bind_horizon(nb::module_& m) {
  using namespace nb::literals;
  bind_horizon_classes(m);
}

}  // namespace gyro::py
