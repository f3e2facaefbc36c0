// The Cardan gyro's library (Smolitsky 1967, seed 000): gyro.CardanParameters, gyro.CardanGyro (the paper's
// functions on the model) and gyro.marked_point_average (the averaging driver's whole result). gyro.cardan(...)
// is the CLI's own subcommand (command.cpp).

#include <nanobind/eigen/dense.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>

#include "common.hpp"
#include "gyro/analysis/level_curves.hpp"
#include "gyro/analysis/marked_point_averaging.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/analysis/potential_trajectory.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/dop853.hpp"
#include "gyro/ode/taylor.hpp"
#include "gyro/generated/taylor_kernels.hpp"

namespace gyro::py {
namespace {

/// The averaging options of the CLI's --macro, --t1-periods, --micro-cycles, --macro-tol, --micro-tol,
/// --max-steps (apps/commands/cardan.cpp run_averaged), the micro-integrations (on the driver of `Micro`,
/// --micro-driver) polling `poll`.
template <class Micro>
BasicAveragingOptions<Micro> averaging_options(const std::string& macro, double t1_periods, int micro_cycles,
                                               double macro_tol, double micro_tol, long max_steps, SignalPoll& poll) {
  BasicAveragingOptions<Micro> ao;
  if (macro == "paper")
    ao.macro = AveragingMacro::paper;
  else if (macro != "adaptive")
    throw InvalidParameter("macro", "paper or adaptive", "'" + macro + "'");
  ao.t1_periods = t1_periods;
  ao.micro_cycles = micro_cycles;
  require_tolerance("macro-tol", macro_tol);
  ao.macro_tol = macro_tol;
  ao.fit_degree = std::min(3, micro_cycles);
  Micro micro;
  require_tolerance("micro-tol", micro_tol);
  micro.tolerances.rtol = micro.tolerances.atol = micro_tol;
  if (max_steps < 1) throw InvalidParameter("max-steps", "an integer >= 1", std::to_string(max_steps));
  micro.max_steps = max_steps;
  micro.poll = &poll;
  ao.micro = micro;
  ao.validate();
  return ao;
}

/// The marked points' columns t, alpha, beta, alpha_dot, beta_dot, F.
nb::dict marked_point_columns(const std::vector<MarkedPoint<double>>& pts) {
  Columns c({"t", "alpha", "beta", "alpha_dot", "beta_dot", "F"});
  for (const auto& m : pts) c.row({m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot, m.F});
  return c.to_dict();
}

/// gyro.marked_point_average(gyro, initial, t_end, ...): the driver's whole result.
nb::dict marked_point_average_py(const CardanGyro<double>& gyro, const CardanInitial& ic, double t_end,
                                 const std::string& macro, double t1_periods, int micro_cycles, double macro_tol,
                                 double micro_tol, long max_steps, const std::string& micro_driver) {
  SignalPoll poll;
  const auto average = [&]<class Micro>() {
    const auto ao = averaging_options<Micro>(macro, t1_periods, micro_cycles, macro_tol, micro_tol, max_steps, poll);
    return run_released([&] { return marked_point_average(gyro, ic, t_end, ao); });
  };
  if (micro_driver != "taylor" && micro_driver != "dop853")
    throw InvalidParameter("micro-driver", "taylor or dop853", "'" + micro_driver + "'");
  const AveragingResult res = micro_driver == "taylor" ? average.template operator()<PolledTaylorOptions>()
                                                       : average.template operator()<PolledDop853Options>();
  Columns mp({"t", "alpha", "beta", "alpha_dot", "beta_dot"});
  for (const auto& m : res.macro_points) mp.row({m.t, m.alpha, m.beta, m.alpha_dot, m.beta_dot});
  nb::dict d;
  d["macro_points"] = mp.to_dict();
  d["first_kind"] = marked_point_columns(res.first_kind);
  d["second_kind"] = marked_point_columns(res.second_kind);
  const auto& f = res.final_point;
  nb::dict fp;
  fp["t"] = f.t, fp["alpha"] = f.alpha, fp["beta"] = f.beta, fp["alpha_dot"] = f.alpha_dot,
  fp["beta_dot"] = f.beta_dot, fp["F"] = f.F;
  d["final_point"] = fp;
  d["strip_width"] = res.strip_width;
  d["return_time"] = res.return_time ? nb::cast(*res.return_time) : nb::none();
  d["macro_steps"] = res.macro_steps;
  d["rejected_macro_steps"] = res.rejected_macro_steps;
  d["micro_cycles"] = res.micro_cycles;
  d["skipped_cycles"] = res.skipped_cycles;
  d["fallback"] = res.fallback;
  d["wall_seconds"] = res.wall_seconds;
  return d;
}

}  // namespace

void bind_cardan(nb::module_& m) {
  using namespace nb::literals;
  const CardanParameters d;
  const CardanInitial ic0;
  const AveragingOptions ad;
  m.def("marked_point_average", &marked_point_average_py, "gyro"_a, "initial"_a, "t_end"_a, nb::kw_only(),
        "macro"_a = "adaptive", "t1_periods"_a = ad.t1_periods, "micro_cycles"_a = ad.micro_cycles,
        "macro_tol"_a = ad.macro_tol, "micro_tol"_a = AveragingOptions::kMicroTolerance, "max_steps"_a = 1'000'000'000L,
        "micro_driver"_a = "dop853",
        "The marked-point averaging driver (section 5) from `initial` to t_end [s]: a dict with macro_points (the "
        "first-kind marked trajectory: t [s], alpha, beta [rad], alpha_dot, beta_dot [rad/s] with the rates (4.1)), "
        "first_kind and second_kind (the marked points met in its micro and direct integrations, with F [rad/s]), "
        "final_point (the last first-kind point at or before t_end), strip_width [rad], return_time [s] or None, "
        "macro_steps, rejected_macro_steps, micro_cycles, skipped_cycles, fallback ('' or why it integrated "
        "directly), wall_seconds. The options are gyro.cardan's for driver='averaged'.");

  nb::class_<CardanParameters>(m, "CardanParameters",
                               "Dimensionless parameters of the Cardan gyro (section 1 of Smolitsky 1967)")
      .def(nb::init<>())
      .def(
          "__init__",
          [](CardanParameters* p, double P, double Q, double R, double S, double a, double phi, double omega,
             double Omega) { new (p) CardanParameters{P, Q, R, S, a, phi, omega, Omega}; },
          nb::kw_only(), "P"_a = d.P, "Q"_a = d.Q, "R"_a = d.R, "S"_a = d.S, "a"_a = d.a, "phi"_a = d.phi,
          "omega"_a = d.omega, "Omega"_a = d.Omega)
      .def_rw("P", &CardanParameters::P, "(I0 + I1y)/I [-]")
      .def_rw("Q", &CardanParameters::Q, "(I0 + I1z + I2z)/I [-]")
      .def_rw("R", &CardanParameters::R, "(I0 + I1z - I1x)/I [-]")
      .def_rw("S", &CardanParameters::S, "(I1z - I1y + I2x - I2y)/I [-]")
      .def_rw("a", &CardanParameters::a, "imbalance m g lambda/(I Omega) [-]")
      .def_rw("phi", &CardanParameters::phi, "phi [rad]: the base rate axis makes pi/2 - phi with Z")
      .def_rw("omega", &CardanParameters::omega, "base rate omega [rad/s] > 0")
      .def_rw("Omega", &CardanParameters::Omega, "rotor axial rate Omega [rad/s] != 0")
      .def_prop_ro("mu", &CardanParameters::mu, "mu = omega/Omega [-]")
      .def("validate", &CardanParameters::validate, "raises ValueError naming the first bad parameter")
      .def_static(
          "earth_instrument", [] { return CardanInertias::earth_instrument().parameters(); },
          "the 'earth' scenario: Earth rate, 1000 rev/s, phi 60 deg")
      .def("__repr__", [](const CardanParameters& p) {
        return "CardanParameters(P=" + detail::format_value(p.P) + ", Q=" + detail::format_value(p.Q) +
               ", R=" + detail::format_value(p.R) + ", S=" + detail::format_value(p.S) +
               ", a=" + detail::format_value(p.a) + ", phi=" + detail::format_value(p.phi) +
               ", omega=" + detail::format_value(p.omega) + ", Omega=" + detail::format_value(p.Omega) + ")";
      });

  using G = CardanGyro<double>;
  nb::class_<G>(m, "CardanGyro",
                "The Cardan gyro (1.1)-(1.2) on a base rotating at omega about e = cos(phi) X + sin(phi) Z.\n"
                "State x = (alpha, beta [rad], alpha_dot, beta_dot [rad/s]); time in seconds.")
      .def(nb::init<const CardanParameters&>(), "parameters"_a, "raises ValueError for bad parameters")
      .def_prop_ro("parameters", &G::parameters)
      .def_prop_ro("kappa", &G::kappa, "kappa = a - sin(phi) [-]")
      .def_prop_ro("mu", &G::mu, "omega/Omega [-]")
      .def("f", &G::f, "beta"_a, "f(beta) = Q - R sin^2(beta) [-]")
      .def("Phi", &G::Phi, "alpha"_a, "beta"_a, "Phi = kappa sin(beta) - cos(phi) cos(alpha) cos(beta) [-]")
      .def("Phi_alpha", &G::Phi_alpha, "alpha"_a, "beta"_a, "dPhi/dalpha [1/rad]")
      .def("Phi_beta", &G::Phi_beta, "alpha"_a, "beta"_a, "dPhi/dbeta [1/rad]")
      .def("Psi", &G::Psi, "alpha"_a, "beta"_a, "Psi = (R cos^2(gamma) + S cos^2(phi) sin^2(alpha))/2 [-]")
      .def("p", &G::p, "alpha"_a, "beta"_a, "p = (R - P) cos(phi) cos(alpha) - 2 R cos(beta) cos(gamma) [-]")
      .def("F", &G::F, "alpha"_a, "beta"_a, "F = Omega Phi + omega Psi [rad/s]")
      .def("cos_gamma", &G::cos_gamma, "alpha"_a, "beta"_a, "cos(gamma) = e . x1 [-]")
      .def(
          "rhs",
          [](const G& g, double t, const G::State& x) {
            G::State dx;
            g.rhs(t, x, dx);
            return dx;
          },
          "t"_a, "x"_a, "dx/dt of (1.1)-(1.2) at (t [s], x)")
      .def("first_integral", &G::first_integral, "t"_a, "x"_a,
           "f alpha_dot^2 + P beta_dot^2 + 2 omega F [rad^2/s^2], constant along solutions (1.4)")
      .def("nutation_frequency", &G::nutation_frequency, "beta0"_a,
           "A = Omega cos(beta0)/sqrt(P f(beta0)) [rad/s]")
      .def("return_time", &G::return_time, "T = 2 pi/(omega Phi0) [s], Phi0 = sqrt(kappa^2 + cos^2 phi)")
      .def(
          "compensating_state",
          [](const G& g, double alpha0, double beta0) { return CardanInitial::compensating(g, alpha0, beta0).state(g); },
          "alpha0"_a, "beta0"_a, "x(0) with the compensating push chi = chi* (1.9)")
      .def(
          "released_state",
          [](const G& g, double alpha0, double beta0) { return CardanInitial::released(alpha0, beta0).state(g); },
          "alpha0"_a, "beta0"_a, "x(0) of the released gyro (rates 0)");
}

}  // namespace gyro::py
