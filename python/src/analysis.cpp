// The library's analyses as Python functions and classes: the Cardan gyro's initial conditions, stationary points,
// potential well, K and the rates (4.1) at a marked point (include/gyro/analysis/cardan_analysis.hpp); Floquet
// analysis of the gyrocompass (analysis/floquet.hpp); the closed forms of Zhbanov (analysis/horizon_analysis.hpp).
// Thin wrappers: each calls the library function of the same name.

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string_view.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common.hpp"
#include "gyro/analysis/cardan_analysis.hpp"
#include "gyro/analysis/floquet.hpp"
#include "gyro/analysis/horizon_analysis.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/models/gyrocompass.hpp"

namespace gyro::py {
namespace {

using G = CardanGyro<double>;
using Gc = Gyrocompass<double>;
using Floquet = FloquetResult<double, 4>;

const char* stationary_name(StationaryType t) {
  switch (t) {
    case StationaryType::minimum: return "minimum";
    case StationaryType::maximum: return "maximum";
    case StationaryType::saddle: return "saddle";
  }
  return "?";
}

/// Floquet analysis of one gyrocompass point, DOP853 at rtol (atol rtol/100, as `gyro gyrocompass`), the GIL released.
Floquet floquet_of(const Gc& model, double rtol, bool half_period) {
  require_tolerance("rtol", rtol);
  SignalPoll poll;
  BasicFloquetOptions<PolledDop853Options> opt;
  opt.driver.tolerances.rtol = rtol;
  opt.driver.tolerances.atol = rtol * 1e-2;
  opt.driver.poll = &poll;
  opt.use_half_period_symmetry = half_period;
  return run_released([&] { return floquet(model, opt); });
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

  // ------------------------------------------------------------------ Floquet (Vasilenko & Yanishevsky 1968)
  nb::class_<Floquet>(m, "FloquetResult", "The Floquet analysis of x' = A(t) x over one period")
      .def_ro("period", &Floquet::period, "T = 2 pi/omega [s]")
      .def_prop_ro("W", [](const Floquet& f) -> Eigen::Matrix4d { return f.W; }, "the monodromy matrix X(T) [-]")
      .def_prop_ro("multipliers", [](const Floquet& f) -> Eigen::Vector4cd { return f.multipliers; },
                   "the multipliers lambda (eigenvalues of W), by decreasing |lambda|")
      .def_prop_ro("exponents", [](const Floquet& f) -> Eigen::Vector4cd { return f.exponents; },
                   "log(lambda)/T [1/s]")
      .def_ro("max_abs_multiplier", &Floquet::max_abs_multiplier, "max |lambda|")
      .def_prop_ro("stability", [](const Floquet& f) { return std::string(to_string(f.stability)); },
                   "the verdict: 'stable', 'unstable (real pair: parametric)' or 'unstable (complex quadruplet: "
                   "combination)'")
      .def_prop_ro("stable", [](const Floquet& f) { return f.stability == Stability::stable; })
      .def_ro("criterion_41", &Floquet::criterion_41, "the paper's (4.1) |Re lambda| < 1 (insufficient)")
      .def_prop_ro("a", [](const Floquet& f) { return f.invariants.a; }, "a = tr W/2 (3.2)")
      .def_prop_ro("b", [](const Floquet& f) { return f.invariants.b; }, "b = (tr^2 W - tr W^2)/4 (3.2)")
      .def_ro("liouville_residual", &Floquet::liouville_residual, "|det W/exp(int tr A) - 1|")
      .def_ro("palindromy_residual", &Floquet::palindromy_residual, "max |c_k - c_(4-k)| of det(lambda E - W)")
      .def_ro("symplecticity_residual", &Floquet::symplecticity_residual, "||W^T J W - J||/||J||");
  m.def("floquet", &floquet_of, "model"_a, nb::kw_only(), "rtol"_a = 1e-12, "half_period"_a = true,
        "Floquet analysis of a Gyrocompass: the monodromy W (from W = (S X(T/2))^2 with half_period), multipliers, "
        "invariants a, b and the verdict from u = lambda + 1/lambda; DOP853 at rtol (atol rtol/100)");
  m.def(
      "palindromic_invariants",
      [](const Eigen::Matrix4d& W) {
        const auto inv = palindromic_invariants(W);
        return nb::make_tuple(inv.a, inv.b);
      },
      "W"_a, "(a, b) = (tr W/2, (tr^2 W - tr W^2)/4) of a 4x4 monodromy (3.2)");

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

}  // namespace gyro::py
