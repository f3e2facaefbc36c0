// gyro_horizon.fmu: the gyrohorizoncompass (Zhbanov 1962, seed 002) on a ship the master steers, FMI 2.0
// Co-Simulation. The inputs are the ship's speed over ground and course, held or ramped over `smoothing` seconds
// after each change (a Helm, include/gyro/models/helm.hpp); the ship's position is integrated with the compass
// (SteeredHorizonCompass). The parameters are `gyro horizon`'s options (`-` -> `_`), the outputs its CSV columns;
// the position columns are ship_latitude_deg and ship_longitude_deg, since latitude_deg and longitude_deg name
// the start (the CLI's options). With the inputs held, the FMU and `gyro horizon --speed V --course-deg C` give the
// same numbers (tests/fmu).

#include <numbers>

#include "fmu_entry_points.hpp"
#include "gyro/models/heading.hpp"
#include "gyro/models/horizon_observables.hpp"
#include "gyro/models/steered_horizon_compass.hpp"

namespace {

using gyro::fmu::real_input;
using gyro::fmu::real_output;
using gyro::fmu::real_parameter;

struct HorizonFmu {
  using Model = gyro::SteeredHorizonCompass<double>;
  using Integrator = gyro::Dop853Integrator<Model>;
  static constexpr std::string_view kModelIdentifier = "gyro_horizon";
  static constexpr std::string_view kModelName = "gyro.HorizonCompass";
  static constexpr std::string_view kDescription =
      "Gyrohorizoncompass (Zhbanov 1962) on a ship steered by its speed and course inputs, integrated by DOP853";

  enum Earth : int { kSphere = 1, kWgs84 = 2 };

  struct Data {
    int earth;
    double latitude_deg, longitude_deg, delta, detuning, tilt0_arcmin, tilt0_azimuth_deg, rtol, smoothing;
    double speed, course_deg;
    double tilt_n, tilt_e, azimuth_error, ship_latitude_deg, ship_longitude_deg, norm_r_minus_1, h_dot_r;
    double indicated_heading_deg, true_heading_deg, heading_error_deg, speed_error_deg;
  };

  // `gyro horizon`'s defaults: one day, outputs every minute
  static constexpr gyro::fmu::DefaultExperiment kDefaultExperiment{0, 86400, 60};

  static constexpr std::array<gyro::fmu::Unit, 6> kUnits{{
      {.name = "1"},
      {.name = "rad", .rad = 1},
      {.name = "deg", .rad = 1, .factor = std::numbers::pi / 180},
      {.name = "arcmin", .rad = 1, .factor = std::numbers::pi / 10800},
      {.name = "s", .s = 1},
      {.name = "m/s", .m = 1, .s = -1},
  }};
  static constexpr std::array<gyro::fmu::EnumType, 1> kEnumerations{{
      {"Earth",
       "the Earth model of the ship's motion and of the compass's Schuler tuning (gyro/models/earth.hpp)",
       {{{"sphere", kSphere, "the papers' sphere: R = 6371 km, g = 9.81 m/s^2 (the CLI's default)"},
         {"wgs84", kWgs84, "the WGS-84 ellipsoid with Somigliana's normal gravity (the CLI's --earth wgs84)"}}},
       2},
  }};

  static constexpr std::array<gyro::fmu::Variable<Data>, 22> kVariables{{
      real_parameter("latitude_deg", 1, "deg", "start latitude, |.| < 90", 60, &Data::latitude_deg),
      real_parameter("longitude_deg", 2, "deg", "start longitude", 0, &Data::longitude_deg),
      real_parameter("delta", 3, "rad", "generalized imbalance delta (6.3), |delta| < 0.1", 0, &Data::delta),
      real_parameter("detuning", 4, "1", "relative error of the rate H/(amR) about H, |.| < 1", 0, &Data::detuning),
      real_parameter("tilt0_arcmin", 5, "arcmin", "initial tilt of the compass vertical", 0, &Data::tilt0_arcmin),
      real_parameter("tilt0_azimuth_deg", 6, "deg", "direction of the initial tilt, from north", 0,
                     &Data::tilt0_azimuth_deg),
      real_parameter("rtol", 7, "1", "DOP853 relative tolerance (the CLI's --rtol)", 1e-11, &Data::rtol),
      real_parameter("smoothing", 8, "s",
                     "a change of speed or course is a linear ramp over this time (a step would be an impulse)", 60,
                     &Data::smoothing),
      {"earth", 9, gyro::fmu::Type::enumeration, gyro::fmu::Causality::parameter, gyro::fmu::Variability::fixed,
       gyro::fmu::Initial::exact, "", "the Earth model: sphere (the papers') or wgs84 (the ellipsoid)", kSphere,
       nullptr, &Data::earth, "Earth"},
      real_input("speed", 21, "m/s", "ship speed over ground, >= 0", 0, &Data::speed),
      real_input("course_deg", 22, "deg", "ship course, from north, clockwise (changes take the short way round)", 0,
                 &Data::course_deg),
      real_output("tilt_n", 101, "rad", "northward tilt of the compass vertical from the true vertical",
                  &Data::tilt_n),
      real_output("tilt_e", 102, "rad", "eastward tilt of the compass vertical", &Data::tilt_e),
      real_output("azimuth_error", 103, "rad", "azimuth error of the compass's east axis (positive counter-clockwise)",
                  &Data::azimuth_error),
      real_output("ship_latitude_deg", 104, "deg", "the ship's latitude", &Data::ship_latitude_deg),
      real_output("ship_longitude_deg", 105, "deg", "the ship's longitude, in (-180, 180]", &Data::ship_longitude_deg),
      real_output("norm_r_minus_1", 106, "1", "|r| - 1, zero on the compass's manifold (a monitor)",
                  &Data::norm_r_minus_1),
      real_output("h_dot_r", 107, "1", "H.r/|H|, zero on the compass's manifold (a monitor)", &Data::h_dot_r),
      // the navigation outputs (gyro/models/heading.hpp, docs/navigation.md), as gyro horizon's last CSV columns
      real_output("indicated_heading_deg", 108, "deg",
                  "heading read against the compass's north axis, clockwise from true north, in [0, 360)",
                  &Data::indicated_heading_deg),
      real_output("true_heading_deg", 109, "deg",
                  "the ship's course over ground (the course input while at rest), in [0, 360)",
                  &Data::true_heading_deg),
      real_output("heading_error_deg", 110, "deg",
                  "indicated - true heading in (-180, 180] (> 0: the compass reads high)", &Data::heading_error_deg),
      real_output("speed_error_deg", 111, "deg",
                  "closed-form speed error atan2(v cos C, R U cos(lat) + v sin C): the ideal compass's heading error",
                  &Data::speed_error_deg),
  }};

  static double rad(double degrees) { return degrees * std::numbers::pi / 180; }

  /// @throws gyro::InvalidParameter naming the parameter or input (HorizonCompassParameters, Helm, the start).
  static gyro::fmu::Setup<Model> setup(Data& d, double t0) {
    gyro::detail::require_finite("latitude_deg", d.latitude_deg);
    if (!(std::abs(d.latitude_deg) < 90))
      throw gyro::InvalidParameter("latitude_deg", "|latitude_deg| < 90", gyro::detail::format_value(d.latitude_deg));
    gyro::detail::require_finite("longitude_deg", d.longitude_deg);
    gyro::detail::require_finite("tilt0_arcmin", d.tilt0_arcmin);
    gyro::detail::require_finite("tilt0_azimuth_deg", d.tilt0_azimuth_deg);
    gyro::detail::require_positive("smoothing", d.smoothing);
    gyro::detail::require_finite("course_deg", d.course_deg);
    if (d.earth != kSphere && d.earth != kWgs84)
      throw gyro::InvalidParameter("earth", "1 (sphere) or 2 (wgs84)", std::to_string(d.earth));
    gyro::HorizonCompassParameters p;
    p.earth = d.earth == kWgs84 ? gyro::EarthParameters::wgs84() : gyro::EarthParameters::sphere();
    p.delta = d.delta;
    p.detuning = d.detuning;
    const Model m(p, gyro::Helm::steady(d.speed, rad(d.course_deg)));
    const double tilt = rad(d.tilt0_arcmin / 60), az = rad(d.tilt0_azimuth_deg);
    const auto x0 = m.tilted_start(t0, {rad(d.latitude_deg), rad(d.longitude_deg)}, tilt * std::cos(az),
                                   tilt * std::sin(az));
    // the tolerances from the parameters alone (the core rebuilds the integrator from them when it restores an
    // FMU state): H scaled by its size on a ship at rest at the start, a m R U cos(latitude)
    const auto at_rest = Model(p, gyro::Helm::steady(0, 0)).ideal_start(t0, {rad(d.latitude_deg), 0});
    return {m, x0, gyro::steered_compass_options(d.rtol, at_rest)};
  }

  /// A change of the inputs at the communication point t becomes the helm's new order (a ramp from t).
  static void on_step(Data& d, Integrator& in, double t, double, bool inputs_changed) {
    if (!inputs_changed) return;
    const gyro::Helm next = in.model().inputs().command(t, d.speed, rad(d.course_deg), d.smoothing);
    if (!(next == in.model().inputs())) in.set_inputs(next);
  }
  /// Exactly onto t_next, stopping on the ramp ends on the way (no step straddles a jump of r̈1).
  static Model::State advance(Integrator& in, double t_next) { return gyro::steer_to(in, t_next); }

  static void outputs(const Model& m, double t, const Model::State& x, Data& d) {
    const Eigen::Matrix<double, 6, 1> c = x.head<6>();
    const auto o = gyro::horizon_observables(m.base_sample(t, x), c);
    d.tilt_n = o.tilt_n, d.tilt_e = o.tilt_e, d.azimuth_error = o.azimuth_error;
    const gyro::GeoPoint where = Model::position(x);
    d.ship_latitude_deg = where.latitude * 180 / std::numbers::pi;
    d.ship_longitude_deg = where.longitude * 180 / std::numbers::pi;
    const Eigen::Vector3d H = c.head<3>(), r = c.tail<3>();
    d.norm_r_minus_1 = r.norm() - 1;
    d.h_dot_r = H.dot(r) / H.norm();
    // at rest the ship heads where the helm points it
    const auto hd = gyro::heading_observables_from<double>(m.parameters().earth, m.base_sample(t, x), H,
                                                           m.inputs().course(t));
    d.indicated_heading_deg = gyro::heading_deg(hd.indicated);
    d.true_heading_deg = gyro::heading_deg(hd.true_heading);
    d.heading_error_deg = gyro::signed_deg(hd.error);
    d.speed_error_deg = gyro::signed_deg(hd.speed_error);
  }
};

}  // namespace

GYRO_FMU(HorizonFmu)
