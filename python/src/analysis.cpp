// The library's analyses as Python functions and classes: the Cardan gyro's initial conditions, stationary points,
// potential well, K and the rates (4.1) at a marked point (include/gyro/analysis/cardan_analysis.hpp); the closed
// forms of Zhbanov (analysis/horizon_analysis.hpp); and the fluid-filled top's classes (gyro.fluid_top(...) is
// the CLI's own subcommand, command.cpp). Thin wrappers over the library functions of the same names; one
// translation unit for all of them, as each one's own would parse nanobind and Eigen again.
// (Floquet is bound with the gyrocompass, gyrocompass.cpp, whose driver options it shares.)

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string_view.h>
#include <nanobind/stl/vector.h>

#include <complex>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common.hpp"
#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/models/fluid_top.hpp"

namespace gyro::py {
namespace {

using G = CardanGyro<double>;

const char* stationary_name(StationaryType t) {
  switch (t) {
    case StationaryType::minimum: return "minimum";
    case StationaryType::maximum: return "maximum";
    case StationaryType::saddle: return "saddle";
  }
  return "?";
}

double rad(double deg_) { return deg_ * std::numbers::pi / 180; }

}  // namespace

void bind_analysis(nb::module_& m) {
  using namespace nb::literals;

  // ------------------------------------------------------------------ the Cardan gyro (Smolitsky 1967)
  nb::class_<CardanInitial>(m, "CardanInitial",
                            "Initial conditions (1.3): alpha(0) = alpha0, beta(0) = beta0 [rad], alpha_dot(0) = "
                            "omega chi1, beta_dot(0) = omega chi2 [-]")
      .def(
          "__init__",
          [](CardanInitial* c, double alpha0, double beta0, double chi1, double chi2) {
            new (c) CardanInitial{alpha0, beta0, chi1, chi2};
            c->validate();
          },
          nb::kw_only(), "alpha0"_a = 0.3, "beta0"_a = 0.2, "chi1"_a = 0.0, "chi2"_a = 0.0)
      .def_rw("alpha0", &CardanInitial::alpha0, "[rad]")
      .def_rw("beta0", &CardanInitial::beta0, "[rad], |beta0| < pi/2")
      .def_rw("chi1", &CardanInitial::chi1, "alpha_dot(0)/omega [-]")
      .def_rw("chi2", &CardanInitial::chi2, "beta_dot(0)/omega [-]")
      .def_static("released", &CardanInitial::released, "alpha0"_a, "beta0"_a, "the released gyro: chi = 0")
      .def_static("compensating", &CardanInitial::compensating<double>, "gyro"_a, "alpha0"_a, "beta0"_a,
                  "the compensating push chi = chi*, the right side of (1.9) at (alpha0, beta0)")
      .def("state", &CardanInitial::state<double>, "gyro"_a, "x(0) = (alpha0, beta0, omega chi1, omega chi2)");

  m.def(
      "stationary_points",
      [](const G& g) {
        nb::list out;
        for (const auto& s : stationary_points(g)) {
          nb::dict d;
          d["alpha"] = s.alpha, d["beta"] = s.beta, d["Phi"] = s.Phi, d["type"] = stationary_name(s.type);
          out.append(d);
        }
        return out;
      },
      "gyro"_a,
      "The stationary points of Phi (section 2) in |beta| <= pi/2: dicts alpha, beta [rad], Phi [-], type "
      "('minimum' at (0, -atan(kappa/cos phi)), 'maximum', 'saddle'); needs cos(phi) > 0");
  m.def("level_line_is_open", &level_line_is_open<double>, "gyro"_a, "Phi0"_a,
        "Phi = Phi0 is open if |Phi0| < |kappa|, closed otherwise (section 2)");
  m.def("potential_well_margin", &potential_well_margin<double>, "gyro"_a, "initial"_a, "alpha"_a, "beta"_a,
        "F0 - F + omega (f0 chi1^2 + P chi2^2)/2 [rad/s] from (1.4): >= 0 inside the potential well G_omega");
  m.def("energy_function_K", &energy_function_K<double>, "gyro"_a, "initial"_a, "alpha"_a, "beta"_a,
        "K(alpha, beta) = 2 P f d2F/dt2 at a first-kind marked point with the rates (4.1) (section 4); K = 0 is "
        "the energy trajectory, K > 0 where first-kind points can lie");
  m.def("marked_point_rates", &marked_point_rates<double>, "gyro"_a, "initial"_a, "alpha"_a, "beta"_a,
        "(alpha_dot, beta_dot) [rad/s] at a first-kind marked point at (alpha, beta): the rates (4.1)");
  m.def("d2F_dt2", &d2F_dt2<double>, "gyro"_a, "x"_a, "d2F/dt2 [rad/s^3] along the real trajectory at state x");

  // ------------------------------------------------------------------ the gyrohorizoncompass (Zhbanov 1962)
  const EarthParameters E;
  m.def("schuler_period", [E] { return schuler_period(E); }, "2 pi sqrt(R/g) [s] (3.8), R = 6.371e6 m, g = 9.81");
  m.def(
      "pulsation_period", [E](double latitude_deg, double delta) {
        return imbalance_pulsation_period(E, rad(latitude_deg), delta);
      },
      "latitude_deg"_a, "delta"_a = 0.0,
      "(6.6): T = 2 pi/|U sin phi + delta g/(2 u R)| [s], u = U cos phi: the fixed-base azimuth pulsation period");
  m.def(
      "pulsation_node_spacing",
      [E](double latitude_deg, double delta) { return pulsation_node_spacing(E, rad(latitude_deg), delta); },
      "latitude_deg"_a, "delta"_a = 0.0, "T/2 [s]: the spacing of the pulsation's nodes and antinodes");
  m.def(
      "antinode_drift",
      [E](double latitude_deg, double delta, double dv_over_v1) {
        return antinode_drift(E, rad(latitude_deg), delta, dv_over_v1);
      },
      "latitude_deg"_a, "delta"_a, "dv_over_v1"_a,
      "(6.7): the antinode azimuth drift (sqrt(g/R)/U) delta (dv/v1)/cos phi [rad] after a change dv of the "
      "absolute velocity v1");
  m.def(
      "delta_from_pulsation_period",
      [E](double latitude_deg, double period) { return delta_from_pulsation_period(E, rad(latitude_deg), period); },
      "latitude_deg"_a, "period"_a, "inverts (6.6): delta [rad] from the pulsation period T [s]");
}

void bind_fluid_top(nb::module_& m) {
  using namespace nb::literals;
  const FluidTopParams d;
  nb::class_<FluidTopParams>(m, "FluidTopParams", "Parameters of the fluid-filled top (seed 002 fragment)")
      .def(
          "__init__",
          [](FluidTopParams* p, double A, double C, double A2, double C2, double mu, double R, double omega) {
            new (p) FluidTopParams{A, C, A2, C2, mu, R, omega};
          },
          nb::kw_only(), "A"_a = d.A, "C"_a = d.C, "A2"_a = d.A2, "C2"_a = d.C2, "mu"_a = d.mu, "R"_a = d.R,
          "omega"_a = d.omega)
      .def_rw("A", &FluidTopParams::A, "equatorial moment of the shell [kg m^2] (> 0)")
      .def_rw("C", &FluidTopParams::C, "polar moment of the shell [kg m^2] (> 0)")
      .def_rw("A2", &FluidTopParams::A2, "equatorial moment of the fluid [kg m^2] (>= 0)")
      .def_rw("C2", &FluidTopParams::C2, "polar moment of the fluid [kg m^2] (>= 0)")
      .def_rw("mu", &FluidTopParams::mu, "cavity parameter [-] (>= 0)")
      .def_rw("R", &FluidTopParams::R, "gravity-moment parameter [N m]")
      .def_rw("omega", &FluidTopParams::omega, "spin rate [rad/s] (> 0)");

  nb::class_<FluidTop>(m, "FluidTop",
                       "The sleeping fluid-filled top linearised: z' = i B z, z = (P, Omega, Gamma); solutions\n"
                       "exp(i lambda t) with lambda/omega the roots of the cubic; stable iff all three are real.")
      .def(nb::init<const FluidTopParams&>(), "params"_a, "raises ValueError for bad parameters")
      .def_prop_ro("params", &FluidTop::params)
      .def_prop_ro("B", [](const FluidTop& t) -> Eigen::Matrix3d { return t.B(); }, "B [1/s] of z' = i B z")
      .def("cubic", [](const FluidTop& t) -> Eigen::Vector4d { return t.cubic(); },
           "the cubic's coefficients (c3, c2, c1, c0) in lambda1 = lambda/omega")
      .def("discriminant", &FluidTop::discriminant, "the cubic's discriminant (>= 0: three real roots)")
      .def("cubic_roots", [](const FluidTop& t) -> Eigen::Vector3cd { return t.cubic_roots(); },
           "the roots lambda/omega [-] of the cubic, sorted by real then imaginary part")
      .def("eigen_roots", [](const FluidTop& t) -> Eigen::Vector3cd { return t.eigen_roots(); },
           "lambda/omega from the eigenvalues of B/omega (the independent route)")
      .def("stable", &FluidTop::stable, "all roots real")
      .def("sleeping_top_margin", &FluidTop::sleeping_top_margin, "(C + C2)^2 omega^2 - 4 A R (mu = 0: stable iff >= 0)");
}

}  // namespace gyro::py
