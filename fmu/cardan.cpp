// gyro_cardan.fmu: the gyroscope in a Cardan suspension on a uniformly rotating base (seed 000, eqs. 1.1-1.2),
// FMI 2.0 Co-Simulation. The parameters are `gyro cardan`'s options (`-` -> `_`), the outputs its CSV columns;
// with the defaults and --dt-out equal to the communication step the two give the same numbers (tests/fmu).

#include <numbers>

#include "fmu_entry_points.hpp"
#include "gyro/models/cardan_gyro.hpp"

namespace {

using gyro::fmu::Causality;
using gyro::fmu::Initial;
using gyro::fmu::real_output;
using gyro::fmu::real_parameter;
using gyro::fmu::Type;
using gyro::fmu::Variability;

struct CardanFmu {
  using Model = gyro::CardanGyro<double>;
  static constexpr std::string_view kModelIdentifier = "gyro_cardan";
  static constexpr std::string_view kModelName = "gyro.CardanGyro";
  static constexpr std::string_view kDescription =
      "Gyroscope in a Cardan suspension on a uniformly rotating base (Smolitsky 1967, eqs. 1.1-1.2), integrated "
      "by DOP853";

  /// How the initial rates are chosen (the CLI's --push; its --chi1/--chi2 are push = chi here).
  enum Push : int { kCompensating = 1, kReleased = 2, kChi = 3 };

  struct Data {
    double P, Q, R, S, a, phi, omega, Omega, alpha0, beta0, chi1, chi2, rtol, atol;
    int push;
    double alpha, beta, alpha_dot, beta_dot, first_integral_residual;
    double E0;  // the first integral (1.4) at the start, for the residual
  };

  static constexpr gyro::CardanParameters kPar{};  // the CLI's defaults are the library's
  static constexpr gyro::CardanInitial kIc{};
  // the CLI's default span (one base revolution 2 pi/omega) and output interval (span/1000)
  static constexpr gyro::fmu::DefaultExperiment kDefaultExperiment{0, 2 * std::numbers::pi / kPar.omega,
                                                                   2 * std::numbers::pi / kPar.omega / 1000};

  static constexpr std::array<gyro::fmu::Unit, 4> kUnits{{
      {.name = "1"},
      {.name = "rad", .rad = 1},
      {.name = "rad/s", .s = -1, .rad = 1},
      {.name = "rad2/s2", .s = -2, .rad = 2},
  }};
  static constexpr std::array<gyro::fmu::EnumType, 1> kEnumerations{{
      {"Push",
       "initial rates alpha_dot(0) = omega chi1, beta_dot(0) = omega chi2",
       {{{"compensating", kCompensating,
          "chi = chi*, the right side of (1.9): only O(mu^2) nutation (the CLI's default)"},
         {"released", kReleased, "chi = 0: the released gyro"},
         {"chi", kChi, "chi1 and chi2 as given (the CLI's --chi1 --chi2)"}}},
       3},
  }};

  static constexpr std::array<gyro::fmu::Variable<Data>, 20> kVariables{{
      real_parameter("P", 1, "1", "(I0 + I1y)/I: inertia about the inner-frame axis over the rotor's axial inertia",
                     kPar.P, &Data::P),
      real_parameter("Q", 2, "1", "(I0 + I1z + I2z)/I", kPar.Q, &Data::Q),
      real_parameter("R", 3, "1", "(I0 + I1z - I1x)/I", kPar.R, &Data::R),
      real_parameter("S", 4, "1", "(I1z - I1y + I2x - I2y)/I", kPar.S, &Data::S),
      real_parameter("a", 5, "1", "imbalance m g lambda/(I Omega)", kPar.a, &Data::a),
      real_parameter("phi", 6, "rad", "phi: the base axis e makes the angle pi/2 - phi with Z, |phi| <= pi/2", kPar.phi,
                     &Data::phi),
      real_parameter("omega", 7, "rad/s", "base rate omega > 0", kPar.omega, &Data::omega),
      real_parameter("Omega", 8, "rad/s", "total axial rate of the rotor, != 0 (sign = sense of rotation)", kPar.Omega,
                     &Data::Omega),
      real_parameter("alpha0", 9, "rad", "alpha(0): outer-frame angle", kIc.alpha0, &Data::alpha0),
      real_parameter("beta0", 10, "rad", "beta(0): inner-frame angle, |beta0| < pi/2", kIc.beta0, &Data::beta0),
      {"push", 11, Type::enumeration, Causality::parameter, Variability::fixed, Initial::exact, "",
       "initial rates: compensating (chi = chi*), released (chi = 0) or chi (chi1, chi2 as given)", kCompensating,
       nullptr, &Data::push, "Push"},
      real_parameter("chi1", 12, "1", "alpha_dot(0)/omega when push = chi", kIc.chi1, &Data::chi1),
      real_parameter("chi2", 13, "1", "beta_dot(0)/omega when push = chi", kIc.chi2, &Data::chi2),
      real_parameter("rtol", 14, "1", "DOP853 relative tolerance (the CLI's --rtol)", 1e-10, &Data::rtol),
      real_parameter("atol", 15, "1",
                     "DOP853 absolute tolerance, in the units of each state component (the CLI's --atol)", 1e-12,
                     &Data::atol),
      real_output("alpha", 101, "rad", "alpha: rotation of the outer frame about Z", &Data::alpha),
      real_output("beta", 102, "rad", "beta: rotation of the inner frame about -y2", &Data::beta),
      real_output("alpha_dot", 103, "rad/s", "d alpha/dt", &Data::alpha_dot),
      real_output("beta_dot", 104, "rad/s", "d beta/dt", &Data::beta_dot),
      real_output("first_integral_residual", 105, "rad2/s2",
                  "the first integral (1.4) f alpha_dot^2 + P beta_dot^2 + 2 omega F at t minus its value at the start",
                  &Data::first_integral_residual),
  }};

  /// @throws gyro::InvalidParameter naming the parameter (CardanParameters, CardanInitial, Tolerances).
  static gyro::fmu::Setup<Model> setup(Data& d) {
    const Model g(gyro::CardanParameters{d.P, d.Q, d.R, d.S, d.a, d.phi, d.omega, d.Omega});
    gyro::CardanInitial ic{d.alpha0, d.beta0, d.chi1, d.chi2};
    if (d.push == kCompensating)
      ic = gyro::CardanInitial::compensating(g, d.alpha0, d.beta0);
    else if (d.push == kReleased)
      ic = gyro::CardanInitial::released(d.alpha0, d.beta0);
    const auto x0 = ic.state(g);
    gyro::Dop853Options opt;
    opt.tolerances.rtol = d.rtol;
    opt.tolerances.atol = d.atol;
    opt.tolerances.validate(Model::kStateSize);
    d.E0 = g.first_integral(0, x0);
    return {g, x0, opt};
  }
  static void outputs(const Model& g, double t, const Model::State& x, Data& d) {
    d.alpha = x[0], d.beta = x[1], d.alpha_dot = x[2], d.beta_dot = x[3];
    d.first_integral_residual = g.first_integral(t, x) - d.E0;
  }
};

}  // namespace

GYRO_FMU(CardanFmu)
