// gyro.fluid_top(...) and gyro.FluidTop: the fluid-filled top's cubic and verdict (seed 002 fragment) as
// `gyro fluid-top` computes it (apps/commands/fluid_top.cpp): the same options, defaults, validation (every grid
// point before any row), columns and summary keys.

#include <nanobind/eigen/dense.h>

#include <complex>
#include <string>

#include "common.hpp"
#include "gyro/analysis/grid_axis.hpp"
#include "gyro/models/fluid_top.hpp"

namespace gyro::py {
namespace {

Result fluid_top(const FluidTopParams& q, const std::string& omega_range) {
  GridAxis ax{q.omega, q.omega, 1};
  const bool grid = !omega_range.empty();
  if (grid) ax = parse_grid_axis("omega-range", omega_range);
  const auto top_at = [&](int i) {
    auto qi = q;
    qi.omega = grid ? ax[i] : q.omega;
    return FluidTop(qi);
  };
  for (int i = 0; i < ax.n; ++i) (void)top_at(i);  // validates every point first, as the CLI
  Columns csv({"omega", "stable", "discriminant", "root1_re", "root1_im", "root2_re", "root2_im", "root3_re",
               "root3_im", "sleeping_top_margin"});
  SignalPoll poll;
  run_released([&] {
    for (int i = 0; i < ax.n; ++i) {
      const FluidTop t = top_at(i);
      const auto r = t.cubic_roots();
      csv.row({t.params().omega, t.stable() ? 1.0 : 0.0, t.discriminant(), r[0].real(), r[0].imag(), r[1].real(),
               r[1].imag(), r[2].real(), r[2].imag(), t.sleeping_top_margin()});
      poll.tick();
    }
    return 0;
  });
  Summary s;
  s.add("model", "fluid-filled top, sleeping motion (seed 002 fragment)");
  if (ax.n == 1) {
    const FluidTop t = top_at(0);
    s.add("verdict", t.stable() ? "stable (three real roots)" : "unstable (complex roots)");
    s.add("discriminant", t.discriminant());
    s.add("sleeping-top margin (C+C2)^2 w^2 - 4AR", t.sleeping_top_margin());
  } else {
    s.add("points", long(ax.n));
  }
  s.add("rows written", csv.rows());
  s.add("status", "completed");
  return Result{csv.to_dict(), s.to_dict()};
}

constexpr const char* kFluidTopDoc = R"(The fluid-filled top's cubic and stability verdict (seed 002 fragment), as `gyro fluid-top`.

Keyword arguments are the CLI's long options with the same defaults:
  A, C [kg m^2] shell's equatorial and polar moments (> 0); A2, C2 [kg m^2] the fluid's (>= 0);
  mu [-] cavity parameter (>= 0); R [N m] gravity-moment parameter; omega [rad/s] spin rate (> 0);
  omega_range 'LO:HI:N': a grid in omega instead of the single omega.

Returns a Result: .columns omega [rad/s], stable (1/0), discriminant, root1_re .. root3_im (lambda/omega [-]),
sleeping_top_margin [(kg m^2)^2/s^2]; .summary the CLI's summary. Raises ValueError for a bad value.)";

}  // namespace

void bind_fluid_top(nb::module_& m) {
  using namespace nb::literals;
  const FluidTopParams d;
  m.def(
      "fluid_top",
      [](double A, double C, double A2, double C2, double mu, double R, double omega, const std::string& omega_range) {
        return fluid_top(FluidTopParams{A, C, A2, C2, mu, R, omega}, omega_range);
      },
      nb::kw_only(), "A"_a = d.A, "C"_a = d.C, "A2"_a = d.A2, "C2"_a = d.C2, "mu"_a = d.mu, "R"_a = d.R,
      "omega"_a = d.omega, "omega_range"_a = "", kFluidTopDoc);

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
