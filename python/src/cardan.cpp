// gyro.cardan(...) and gyro.CardanGyro: the Cardan gyro (Smolitsky 1967, seed 000) as `gyro cardan` runs it
// (apps/commands/cardan.cpp): the same options, defaults, validation, library calls, columns and summary keys.
// The Python package integrates with DOP853 only (no SUNDIALS): --driver auto or dop853; the traced curves
// (--curve) and the averaging driver (--driver averaged) are not bound yet.

#include <nanobind/eigen/dense.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "common.hpp"
#include "gyro/analysis/marked_points.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::py {
namespace {

using State = CardanGyro<double>::State;

Result cardan(const std::string& scenario, double P, double Q, double R, double S, double a, double phi, double omega,
              double Omega, double alpha0, double beta0, const std::string& push, std::optional<double> chi1,
              std::optional<double> chi2, std::optional<double> t_end_opt, std::optional<double> revolutions,
              std::optional<double> dt_out_opt, double rtol, double atol, const std::string& driver, long max_steps, bool marks) {
  if (scenario != "none" && scenario != "earth")
    throw InvalidParameter("scenario", "none or earth", "'" + scenario + "'");
  CardanParameters par{P, Q, R, S, a, phi, omega, Omega};
  if (scenario == "earth") par = CardanInertias::earth_instrument().parameters();
  const CardanGyro<double> gyro(par);

  CardanInitial ic;
  if (chi1 || chi2) {
    if (!(chi1 && chi2)) throw InvalidParameter("chi1/chi2", "both --chi1 and --chi2", "only one");
    ic = {alpha0, beta0, *chi1, *chi2};
  } else if (push == "compensating" || push.empty()) {
    ic = CardanInitial::compensating(gyro, alpha0, beta0);
  } else if (push == "released") {
    ic = CardanInitial::released(alpha0, beta0);
  } else {
    throw InvalidParameter("push", "compensating or released", "'" + push + "'");
  }
  const State x0 = ic.state(gyro);

  if (t_end_opt && revolutions) throw InvalidParameter("t-end", "either --t-end or --revolutions", "both");
  double t_end = scenario == "earth" ? 600.0 : 2 * std::numbers::pi / par.omega;
  if (t_end_opt) t_end = *t_end_opt;
  if (revolutions) {
    detail::require_positive("revolutions", *revolutions);
    t_end = *revolutions * 2 * std::numbers::pi / par.omega;
  }
  detail::require_positive("t-end", t_end);
  if (dt_out_opt) detail::require_positive("dt-out", *dt_out_opt);  // nan, -1, 0 are refused, not the default
  const double dt_out = dt_out_opt.value_or(t_end / 1000);
  detail::require_positive("dt-out", dt_out);
  if (max_steps < 1) throw InvalidParameter("max-steps", "an integer >= 1", std::to_string(max_steps));

  Tolerances tol;
  require_tolerance("rtol", rtol);
  require_tolerance("atol", atol, false);
  tol.rtol = rtol;
  tol.atol = atol;
  tol.validate(4);
  if (driver != "auto" && driver != "dop853")
    throw InvalidParameter("driver", "auto or dop853 (the Python package integrates with DOP853 only)",
                           "'" + driver + "'");
  Dop853Options dop;
  dop.tolerances = tol;
  dop.output = OutputSchedule::uniform(dt_out);
  dop.max_steps = max_steps;
  dop.validate(4);

  const double E0 = gyro.first_integral(0, x0);
  Columns csv({"t", "alpha", "beta", "alpha_dot", "beta_dot", "first_integral_residual"});
  Columns mk({"t", "alpha", "beta", "kind", "F"});
  long n_first = 0, n_second = 0;
  SignalPoll poll;
  auto observer = observe(
      [&](double t, const State& x) {
        require_finite_state(t, x,
                             "the state is not finite at this output (tolerances too loose, or the parameters "
                             "beyond the model's range)");
        csv.row({t, x[0], x[1], x[2], x[3], gyro.first_integral(t, x) - E0});
        poll.poll();
        return true;
      },
      [&](const Event<double, 4>& e) {
        const auto m = to_marked_point(gyro, e);
        (m.kind == MarkKind::first ? n_first : n_second)++;
        if (marks) mk.row({m.t, m.alpha, m.beta, static_cast<double>(static_cast<int>(m.kind)), m.F});
        return true;
      });
  const Polled<CardanGyro<double>> polled(gyro, poll);
  const auto res = run_released([&] {
    if (marks)  // the event function of marked_point_events, on the polled model
      return integrate(
          with_events<1>(
              polled, [&gyro](double, const State& x, Eigen::Matrix<double, 1, 1>& g) { g[0] = gyro.dF_dt(x); }, {0}),
          0.0, x0, t_end, observer, dop);
    return integrate(polled, 0.0, x0, t_end, observer, dop);
  });

  const double A = gyro.nutation_frequency(beta0);
  Summary s;
  s.add("model", "cardan gyro (seed 000, eqs. 1.1-1.2)");
  s.add("scenario", scenario);
  s.add("driver", driver == "auto" ? "dop853 (auto: fastest for this non-stiff model)" : driver);
  s.add("mu = omega/Omega", par.mu());
  s.add("t_end [s]", res.t);
  s.add("nutation frequency A [rad/s]", A);
  s.add("nutation cycles", std::abs(A) * res.t / (2 * std::numbers::pi));
  s.add("return time T [s]", gyro.return_time());
  s.add("final alpha [rad]", res.x[0]);
  s.add("final beta [rad]", res.x[1]);
  s.add("first integral drift", gyro.first_integral(res.t, res.x) - E0);
  s.add("steps", res.stats.steps);
  s.add("rhs evaluations", res.stats.rhs_evals);
  s.add("rejected steps", res.stats.error_test_failures);
  if (marks) {
    s.add("marked points, first kind", n_first);
    s.add("marked points, second kind", n_second);
  }
  s.add("rows written", csv.rows());
  s.add("wall time [s]", res.stats.wall_seconds);
  s.add("status", "completed");
  Result r{csv.to_dict(), s.to_dict()};
  if (marks) r.marks = mk.to_dict();
  return r;
}

constexpr const char* kCardanDoc = R"(Direct run of the Cardan gyro (seed 000, eqs. 1.1-1.2), as `gyro cardan`.

Keyword arguments are the CLI's long options with '-' -> '_' and the same defaults:
  scenario     'none' or 'earth' (Earth rate, 1000 rev/s, phi 60 deg; replaces P..Omega)
  P, Q, R, S   inertia ratios (I0 + I1y)/I, (I0 + I1z + I2z)/I, (I0 + I1z - I1x)/I, (I1z - I1y + I2x - I2y)/I [-]
  a            imbalance m g lambda/(I Omega) [-];  phi [rad]
  omega        base rate [rad/s] > 0;  Omega: rotor axial rate [rad/s] != 0
  alpha0, beta0  initial angles [rad], |beta0| < pi/2
  push         'compensating' (default) or 'released';  chi1, chi2: alpha_dot(0)/omega, beta_dot(0)/omega (both)
  t_end [s]    (default one base revolution 2 pi/omega; earth: 600 s) or revolutions (in 2 pi/omega)
  dt_out [s]   output interval (None: t_end/1000);  rtol, atol: DOP853 tolerances;  max_steps: step limit
  driver       'auto' or 'dop853' (the package integrates with DOP853 only)
  marks        True: also the marked points (zeros of dF/dt) in .marks: t, alpha, beta, kind (1 min, 2 max of F), F

Returns a Result: .columns t [s], alpha, beta [rad], alpha_dot, beta_dot [rad/s], first_integral_residual
[rad^2/s^2]; .summary the CLI's summary. Raises ValueError for a bad value, gyro.SolverError when DOP853 fails,
KeyboardInterrupt on Ctrl-C (the GIL is released during the run).)";

}  // namespace

void bind_cardan(nb::module_& m) {
  using namespace nb::literals;
  const CardanParameters d;
  const CardanInitial ic0;
  m.def("cardan", &cardan, nb::kw_only(), "scenario"_a = "none", "P"_a = d.P, "Q"_a = d.Q, "R"_a = d.R, "S"_a = d.S,
        "a"_a = d.a, "phi"_a = d.phi, "omega"_a = d.omega, "Omega"_a = d.Omega, "alpha0"_a = ic0.alpha0,
        "beta0"_a = ic0.beta0, "push"_a = "", "chi1"_a = nb::none(), "chi2"_a = nb::none(), "t_end"_a = nb::none(),
        "revolutions"_a = nb::none(), "dt_out"_a = nb::none(), "rtol"_a = 1e-10, "atol"_a = 1e-12, "driver"_a = "auto",
        "max_steps"_a = 1'000'000'000L, "marks"_a = false, kCardanDoc);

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
