// The double-rotor gyrocompass's library (Vasilenko & Yanishevsky 1968, seed 001): gyro.GyrocompassParams,
// gyro.Gyrocompass (the model (2.1)) and gyro.floquet on one model: the monodromy, multipliers, invariants and
// verdict (analysis/floquet.hpp). gyro.gyrocompass(...) is the CLI's own subcommand (command.cpp).

#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string_view.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/analysis/gyrocompass_series.hpp"
#include "gyro/analysis/resonance.hpp"
#include "gyro/models/gyrocompass.hpp"
#include "gyro/ode/dop853.hpp"

namespace gyro::py {
namespace {

using Model = Gyrocompass<double>;

using Floquet = FloquetResult<double, 4>;

/// Floquet analysis of one gyrocompass point, DOP853 at rtol (atol rtol/100, as `gyro gyrocompass`), the GIL
/// released (a point takes milliseconds: no Ctrl-C poll).
Floquet floquet_of(const Model& model, double rtol, bool half_period) {
  require_tolerance("rtol", rtol);
  FloquetOptions opt;
  opt.driver.tolerances.rtol = rtol;
  opt.driver.tolerances.atol = rtol * 1e-2;
  opt.use_half_period_symmetry = half_period;
  return run_released([&] { return floquet(model, opt); });
}


}  // namespace

void bind_gyrocompass(nb::module_& m) {
  using namespace nb::literals;
  using P = GyrocompassParams<double>;
  nb::class_<P>(m, "GyrocompassParams", "Parameters of (2.1): g [m/s^2], nu [rad/s], p [rad/s], mu [-], omega [rad/s]")
      .def(
          "__init__",
          [](P* q, double g, double nu, double p, double mu, double omega) { new (q) P{g, nu, p, mu, omega}; },
          nb::kw_only(), "g"_a = 1.0, "nu"_a = 0.3, "p"_a = 0.8, "mu"_a = 0.1, "omega"_a = 1.0)
      .def_rw("g", &P::g, "gravity [m/s^2], g = nu^2 R (1: nondimensional)")
      .def_rw("nu", &P::nu, "Schuler frequency [rad/s]")
      .def_rw("p", &P::p, "compass frequency [rad/s]")
      .def_rw("mu", &P::mu, "circulation parameter v/(R U cos phi) [-]")
      .def_rw("omega", &P::omega, "circulation frequency 2 pi/T_c [rad/s]");

  nb::class_<Model>(m, "Gyrocompass", "The model (2.1): x' = A(t) x, A(t) = A0 + mu omega sin(omega t) K")
      .def(nb::init<const P&>(), "params"_a, "raises ValueError for bad parameters")
      .def_prop_ro("params", &Model::params)
      .def_prop_ro("A0", [](const Model& g) -> Eigen::Matrix4d { return g.A0(); }, "A0 [1/s]")
      .def_prop_ro("K", [](const Model& g) -> Eigen::Matrix4d { return g.K(); }, "K [-]")
      .def("A", [](const Model& g, double t) -> Eigen::Matrix4d { return g.A(t); }, "t"_a, "A(t) [1/s] at t [s]")
      .def("period", &Model::period, "T = 2 pi/omega [s]")
      .def(
          "rhs",
          [](const Model& g, double t, const Model::State& x) {
            Model::State dx;
            g.rhs(t, x, dx);
            return dx;
          },
          "t"_a, "x"_a, "dx/dt = A(t) x");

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
}

}  // namespace gyro::py
