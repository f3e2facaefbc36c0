// gyro_test_forced.fmu, a test FMU of the core's input path (tests/fmu/fmu_abi.cpp): x'' = -w^2 x + u with the
// force u an input the master sets between steps. Its closed form between input changes is exact, so the test can
// check that an input set before a step acts over exactly that step, and that FMU states carry the inputs.

#include <cmath>

#include "fmu_entry_points.hpp"

namespace {

using gyro::fmu::real_input;
using gyro::fmu::real_output;
using gyro::fmu::real_parameter;

/// x'' = -w^2 x + u, state (x, x'), with the inputs of gyro::HasInputs.
struct ForcedOscillator {
  using Scalar = double;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<double, 2, 1>;
  struct Inputs {
    double u = 0;
  };
  double w = 1;
  Inputs in;
  void rhs(double, const State& x, State& dx) const {
    dx[0] = x[1];
    dx[1] = -w * w * x[0] + in.u;
  }
  Inputs inputs() const { return in; }
  void set_inputs(const Inputs& u) { in = u; }
};
static_assert(gyro::HasInputs<ForcedOscillator>);

struct ForcedFmu {
  using Model = ForcedOscillator;
  using Integrator = gyro::Dop853Integrator<Model>;
  static constexpr std::string_view kModelIdentifier = "gyro_test_forced";
  static constexpr std::string_view kModelName = "gyro.test.ForcedOscillator";
  static constexpr std::string_view kDescription = "x'' = -w^2 x + u, u an input (a test of the FMU core)";
  static constexpr gyro::fmu::DefaultExperiment kDefaultExperiment{0, 10, 0.1};

  struct Data {
    double w, x0, u, x, v;
  };
  static constexpr std::array<gyro::fmu::Unit, 4> kUnits{{{.name = "m", .m = 1},
                                                          {.name = "m/s", .m = 1, .s = -1},
                                                          {.name = "m/s2", .m = 1, .s = -2},
                                                          {.name = "rad/s", .s = -1, .rad = 1}}};
  static constexpr std::array<gyro::fmu::EnumType, 0> kEnumerations{};
  static constexpr std::array<gyro::fmu::Variable<Data>, 5> kVariables{{
      real_parameter("w", 1, "rad/s", "natural frequency", 1, &Data::w),
      real_parameter("x0", 2, "m", "x(0) (x'(0) = 0)", 1, &Data::x0),
      real_input("u", 3, "m/s2", "the force per unit mass, held over each communication step", 0, &Data::u),
      real_output("x", 4, "m", "position", &Data::x),
      real_output("v", 5, "m/s", "velocity", &Data::v),
  }};

  static gyro::fmu::Setup<Model> setup(Data& d) {
    gyro::detail::require_positive("w", d.w);
    gyro::detail::require_finite("x0", d.x0);
    gyro::detail::require_finite("u", d.u);
    gyro::Dop853Options opt;
    opt.tolerances.rtol = 1e-12;
    opt.tolerances.atol = 1e-14;
    return {Model{d.w, {d.u}}, Model::State(d.x0, 0), opt};
  }
  static void on_step(Data& d, Integrator& in, double, double, bool inputs_changed) {
    gyro::detail::require_finite("u", d.u);
    if (inputs_changed) in.set_inputs({d.u});
  }
  static void outputs(const Model&, double, const Model::State& x, Data& d) { d.x = x[0], d.v = x[1]; }
};

}  // namespace

GYRO_FMU(ForcedFmu)
