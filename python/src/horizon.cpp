// gyro.horizon(...): the gyrohorizoncompass on a manoeuvring ship (seed 002) as `gyro horizon` runs it
// (apps/commands/horizon.cpp): the same options, defaults, validation, library calls, columns and summary keys.
// gyro.estimate_delta(t, azimuth_error, latitude_deg=...): `gyro horizon --estimate-delta FILE` on arrays instead
// of the file; gyro.BaseTrajectory (the CLI's ship tracks, or a Python callable) and gyro.HorizonCompass, the model
// on it. Not bound: --nmea.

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

Result horizon(const HorizonOptions& o) {
  validate_latitude_deg(o.latitude_deg);
  if (o.route != "rhumb" && o.route != "great-circle")
    throw InvalidParameter("route", "rhumb or great-circle", "'" + o.route + "'");
  detail::require_finite("longitude-deg", o.longitude_deg);
  detail::require_finite("course-deg", o.course_deg);
  detail::require_non_negative("speed", o.speed);
  detail::require_positive("t-end", o.t_end);
  detail::require_positive("dt-out", o.dt_out);
  require_tolerance("rtol", o.rtol);
  detail::require_finite("tilt0-arcmin", o.tilt0_arcmin);
  detail::require_finite("tilt0-azimuth-deg", o.tilt0_azimuth_deg);
  if (o.start != "ideal" && o.start != "steady")
    throw InvalidParameter("start", "ideal (1.5) or steady (the imbalanced compass's quasi-steady state)",
                           "'" + o.start + "'");
  if (o.start == "steady" && o.tilt0_arcmin != 0)
    throw InvalidParameter("tilt0-arcmin", "0 with --start steady", detail::format_value(o.tilt0_arcmin));

  const EarthParameters E;
  HorizonCompassParameters p;
  p.earth = E;
  p.delta = o.delta;
  p.detuning = o.detuning;
  const Compass compass(p, make_base(o, E));
  const double tilt = deg(o.tilt0_arcmin / 60), az0 = deg(o.tilt0_azimuth_deg);
  const auto x0 = o.start == "steady" ? compass.steady_start(0)
                                      : compass.tilted_start(0, tilt * std::cos(az0), tilt * std::sin(az0));

  Columns csv({"t", "tilt_n", "tilt_e", "azimuth_error", "latitude_deg", "longitude_deg", "norm_r_minus_1", "h_dot_r",
               "indicated_heading_deg", "true_heading_deg", "heading_error_deg", "speed_error_deg"});
  double max_tilt = 0, max_az = 0, max_norm = 0, max_hr = 0, t_last = 0;
  const double heading_at_rest = deg(o.course_deg);
  double max_heading_error = 0, max_corrected = 0;
  HeadingObservables<double> last_heading{};
  HorizonIntegrationOptions hopt;
  hopt.dt_out = o.dt_out;
  hopt.rtol = o.rtol;
  SignalPoll poll;
  const Polled<Compass> polled(compass, poll);
  const auto wall0 = std::chrono::steady_clock::now();
  run_released([&] {
    return integrate_horizon(polled, 0, x0, o.t_end, Observer([&](double t, const Compass::State& x) {
          require_finite_state(t, x,
                               "the state is not finite at this output (tolerances too loose, or the parameters "
                               "beyond the model's range)");
          t_last = t;
          const auto b = compass.base().sample(t);
          const auto hd = heading_observables(E, b, x, heading_at_rest);
          const auto ob = horizon_observables(b, x);
          const auto [m_norm, m_hr] = compass.monitors(x);
          const GeoPoint where = geographic_position(E, t, b.r1);
          const double lat = where.latitude * 180 / std::numbers::pi, lon = where.longitude * 180 / std::numbers::pi;
          csv.row({t, ob.tilt_n, ob.tilt_e, ob.azimuth_error, lat, lon, m_norm, m_hr, heading_deg(hd.indicated),
                   heading_deg(hd.true_heading), signed_deg(hd.error), signed_deg(hd.speed_error)});
          max_heading_error = std::max(max_heading_error, std::abs(hd.error));
          max_corrected = std::max(max_corrected, std::abs(wrap_pi(hd.error - hd.speed_error)));
          last_heading = hd;
          max_tilt = std::max(max_tilt, std::hypot(ob.tilt_n, ob.tilt_e));
          max_az = std::max(max_az, std::abs(ob.azimuth_error));
          max_norm = std::max(max_norm, std::abs(m_norm));
          max_hr = std::max(max_hr, std::abs(m_hr));
          poll.poll();
          return true;
        }), hopt);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const double phi = deg(o.latitude_deg);
  Summary s;
  s.add("model", "gyrohorizoncompass (seed 002, eqs. 1.2, 4.1, 6.1)");
  s.add("route", o.route);
  s.add("manoeuvre", o.manoeuvre);
  s.add("delta [rad]", o.delta);
  s.add("start", o.tilt0_arcmin != 0 ? std::string("tilted") : o.start);
  s.add("t_end [s]", t_last);
  s.add("max |tilt| [rad]", max_tilt);
  s.add("max |azimuth error| [rad]", max_az);
  s.add("indicated heading at end [deg]", heading_deg(last_heading.indicated));
  s.add("true heading at end [deg]", heading_deg(last_heading.true_heading));
  s.add("heading error at end [deg]", signed_deg(last_heading.error));
  s.add("speed error at end [deg]", signed_deg(last_heading.speed_error));
  s.add("max |heading error| [deg]", signed_deg(max_heading_error));
  s.add("max |heading error - speed error| [deg]", signed_deg(max_corrected));
  s.add("max ||r| - 1|", max_norm);
  s.add("max |H.r|/|H|", max_hr);
  s.add("schuler period [min]", schuler_period(E) / 60);
  if (std::sin(phi) != 0) s.add("pulsation period (6.6) at start [h]", imbalance_pulsation_period(E, phi, o.delta) / 3600);
  s.add("rows written", csv.rows());
  s.add("wall time [s]", wall);
  s.add("status", "completed");
  return Result{csv.to_dict(), s.to_dict()};
}

/// `gyro horizon --estimate-delta FILE --latitude-deg LAT`: the same estimator on the record (t, azimuth_error);
/// the summary is the CLI's, no columns.
Result estimate_delta(std::vector<double> t, std::vector<double> azimuth_error, double latitude_deg) {
  validate_latitude_deg(latitude_deg);
  const AzimuthRecord rec{std::move(t), std::move(azimuth_error)};
  SignalPoll poll;
  const auto est = run_released([&] { return estimate_imbalance(rec, deg(latitude_deg)); });
  Summary s;
  s.add("delta [rad]", est.delta);
  s.add("delta standard error [rad]", est.delta_std_error);
  s.add("delta fit standard error [rad]", est.delta_fit_std_error);
  s.add("delta model error [rad]", est.delta_model_error);
  s.add("detection z = A^2 N/(4 sigma^2)", est.detection_z);
  s.add("detection threshold (false alarm 1e-3)", est.detection_threshold);
  s.add("pulsation period T [h]", est.pulsation_period / 3600);
  s.add("pulsation period standard error [h]", est.pulsation_period_std_error / 3600);
  s.add("node spacing T/2 [h]", est.node_spacing / 3600);
  s.add("schuler period [min]", est.schuler_period / 60);
  s.add("fit rms residual [rad]", est.rms_residual);
  s.add("samples", est.samples);
  s.add("record duration [h]", est.duration / 3600);
  s.add("latitude [deg]", latitude_deg);
  s.add("latitude from", "--latitude-deg");
  return Result{nb::dict(), s.to_dict()};
}

constexpr const char* kEstimateDoc = R"(The generalized imbalance delta from a fixed-base azimuth record, as
`gyro horizon --estimate-delta FILE --latitude-deg LAT` (Zhbanov 1962, inverting (6.6)).

  t [s]              sample times, strictly increasing, at most a quarter Schuler period apart
  azimuth_error [rad] the compass's azimuth error at those times (damping off), longer than a node spacing T/2
  latitude_deg [deg] the base's latitude, 0 < |latitude_deg| < 90

Returns a Result whose .summary is the CLI's: delta [rad] and its uncertainty (the fit's standard error and the
first-order theory's model error in quadrature, both also given), the detection test's z and threshold, the
pulsation period T [h], the node spacing T/2 [h], the Schuler period [min], the fit's rms residual [rad];
.columns is empty. Raises ValueError naming the bad sample or option, and for a record without a significant
pulsation (docs/horizon-compass.md).)";

constexpr const char* kHorizonDoc = R"(The gyrohorizoncompass on a manoeuvring ship (seed 002), as `gyro horizon`.

Keyword arguments are the CLI's long options with '-' -> '_' and the same defaults:
  latitude_deg, longitude_deg  start position [deg], |latitude| < 90
  speed [m/s] (0: at rest), course_deg [deg from north, clockwise], route 'rhumb' or 'great-circle'
  manoeuvre    'none', 'speed-change', 'turn' or 'circulation'; manoeuvre_start [s], speed_final [m/s],
               manoeuvre_duration [s], turn_angle_deg [deg] (> 0 starboard), turn_rate_deg_s [deg/s]
  delta        generalized imbalance (6.3) [rad];  detuning: relative error of H/(a m R) [-]
  tilt0_arcmin [arcmin], tilt0_azimuth_deg [deg];  start 'ideal' (1.5) or 'steady'
  t_end [s], dt_out [s], rtol (DOP853)

Returns a Result: .columns t [s], tilt_n, tilt_e, azimuth_error [rad], latitude_deg, longitude_deg [deg],
norm_r_minus_1, h_dot_r [-], indicated_heading_deg, true_heading_deg, heading_error_deg, speed_error_deg [deg];
.summary the CLI's summary.)";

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
          require_finite_state(t, x, "the state is not finite at this output");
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
  m.def(
      "horizon",
      [](double latitude_deg, double longitude_deg, double speed, double course_deg, const std::string& route,
         const std::string& manoeuvre, double manoeuvre_start, double speed_final, double manoeuvre_duration,
         double turn_angle_deg, double turn_rate_deg_s, double delta, double detuning, double tilt0_arcmin,
         double tilt0_azimuth_deg, const std::string& start, double t_end, double dt_out, double rtol) {
        return horizon({latitude_deg, longitude_deg, speed, course_deg, route, manoeuvre, manoeuvre_start, speed_final,
                        manoeuvre_duration, turn_angle_deg, turn_rate_deg_s, delta, detuning, tilt0_arcmin,
                        tilt0_azimuth_deg, start, t_end, dt_out, rtol});
      },
      nb::kw_only(), "latitude_deg"_a = 60.0, "longitude_deg"_a = 0.0, "speed"_a = 0.0, "course_deg"_a = 0.0,
      "route"_a = "rhumb", "manoeuvre"_a = "none", "manoeuvre_start"_a = 3600.0, "speed_final"_a = 10.0,
      "manoeuvre_duration"_a = 600.0, "turn_angle_deg"_a = 90.0, "turn_rate_deg_s"_a = 1.0, "delta"_a = 0.0,
      "detuning"_a = 0.0, "tilt0_arcmin"_a = 0.0, "tilt0_azimuth_deg"_a = 0.0, "start"_a = "ideal",
      "t_end"_a = 86400.0, "dt_out"_a = 60.0, "rtol"_a = 1e-11, kHorizonDoc);
  bind_horizon_classes(m);
  m.def("estimate_delta", &estimate_delta, "t"_a, "azimuth_error"_a, nb::kw_only(), "latitude_deg"_a,
        kEstimateDoc);
}

}  // namespace gyro::py
