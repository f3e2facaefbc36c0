// gyro_gyrocompass.fmu: the double-rotor gyrocompass on a ship in a steady circulation (seed 001, eq. 2.1),
// x' = (A0 + mu omega sin(omega t) K) x, FMI 2.0 Co-Simulation. The parameters are those of the trajectory mode
// of `gyro gyrocompass --t-end` (`-` -> `_`), the outputs its CSV columns x1..x4 (tests/fmu compares the two).

#include "gyro/models/gyrocompass.hpp"

#include <numbers>

#include "fmu_entry_points.hpp"

namespace {

using gyro::fmu::Causality;
using gyro::fmu::Initial;
using gyro::fmu::real_output;
using gyro::fmu::real_parameter;
using gyro::fmu::Type;
using gyro::fmu::Variability;

struct GyrocompassFmu {
  using Model = gyro::Gyrocompass<double>;
  static constexpr std::string_view kModelIdentifier = "gyro_gyrocompass";
  static constexpr std::string_view kModelName = "gyro.Gyrocompass";
  static constexpr std::string_view kDescription =
      "Double-rotor gyrocompass on a ship in a steady circulation (Vasilenko & Yanishevsky 1968, eq. 2.1), "
      "x = (V alpha, beta, gamma, 2 B sin(eps0) g delta/(P l)), integrated by DOP853";

  struct Data {
    double g, nu, p, mu, omega, x1_0, x2_0, x3_0, x4_0, rtol, atol;
    double x1, x2, x3, x4;
  };

  // `gyro gyrocompass`'s defaults (nondimensional g = 1), not GyrocompassParams' SI example
  static constexpr double kOmega = 1;
  // five circulation periods 2 pi/omega, outputs every period/100
  static constexpr gyro::fmu::DefaultExperiment kDefaultExperiment{0, 10 * std::numbers::pi / kOmega,
                                                                   2 * std::numbers::pi / kOmega / 100};

  static constexpr std::array<gyro::fmu::Unit, 5> kUnits{{
      {.name = "1"},
      {.name = "rad", .rad = 1},
      {.name = "rad/s", .s = -1, .rad = 1},
      {.name = "m/s", .m = 1, .s = -1},
      {.name = "m/s2", .m = 1, .s = -2},
  }};
  static constexpr std::array<gyro::fmu::EnumType, 0> kEnumerations{};

  static constexpr std::array<gyro::fmu::Variable<Data>, 15> kVariables{{
      real_parameter("g", 1, "m/s2", "gravity g = nu^2 R (1 for the nondimensional form)", 1, &Data::g),
      real_parameter("nu", 2, "rad/s", "Schuler frequency nu = sqrt(g/R)", 0.3, &Data::nu),
      real_parameter("p", 3, "rad/s", "compass frequency p = sqrt(P l s)/(2 B sin eps0)", 0.8, &Data::p),
      real_parameter("mu", 4, "1", "circulation parameter mu = v/(R U cos phi)", 0.1, &Data::mu),
      real_parameter("omega", 5, "rad/s", "circulation frequency omega = 2 pi/T_c", kOmega, &Data::omega),
      real_parameter("x1_0", 6, "m/s", "x1(0) = V alpha(0)", 0, &Data::x1_0),
      real_parameter("x2_0", 7, "rad", "x2(0) = beta(0)", 0.01, &Data::x2_0),
      real_parameter("x3_0", 8, "rad", "x3(0) = gamma(0)", 0.01, &Data::x3_0),
      real_parameter("x4_0", 9, "m/s", "x4(0) = 2 B sin(eps0) g delta(0)/(P l)", 0, &Data::x4_0),
      real_parameter("rtol", 10, "1", "DOP853 relative tolerance (the CLI's --rtol)", 1e-12, &Data::rtol),
      real_parameter("atol", 11, "1",
                     "DOP853 absolute tolerance, in the units of each state component (the CLI's --atol)", 1e-14,
                     &Data::atol),
      real_output("x1", 101, "m/s", "x1 = V alpha", &Data::x1),
      real_output("x2", 102, "rad", "x2 = beta", &Data::x2),
      real_output("x3", 103, "rad", "x3 = gamma", &Data::x3),
      real_output("x4", 104, "m/s", "x4 = 2 B sin(eps0) g delta/(P l)", &Data::x4),
  }};

  /// @throws gyro::InvalidParameter naming the parameter (Gyrocompass, the initial state, Tolerances).
  static gyro::fmu::Setup<Model> setup(Data& d) {
    const Model m({d.g, d.nu, d.p, d.mu, d.omega});
    gyro::detail::require_finite("x1_0", d.x1_0);
    gyro::detail::require_finite("x2_0", d.x2_0);
    gyro::detail::require_finite("x3_0", d.x3_0);
    gyro::detail::require_finite("x4_0", d.x4_0);
    gyro::Dop853Options opt;
    opt.tolerances.rtol = d.rtol;
    opt.tolerances.atol = d.atol;
    opt.tolerances.validate(Model::kStateSize);
    return {m, Model::State(d.x1_0, d.x2_0, d.x3_0, d.x4_0), opt};
  }
  static void outputs(const Model&, double, const Model::State& x, Data& d) {
    d.x1 = x[0], d.x2 = x[1], d.x3 = x[2], d.x4 = x[3];
  }
};

}  // namespace

GYRO_FMU(GyrocompassFmu)
