// Model conformance: one suite over every model of include/gyro/models (and the two test models that carry
// the capabilities no library model has: a Jacobian, a projection), in both Scalars where the model has them.
//
// Each model family has a small traits struct below: real parameter sets (the papers' values and those the
// per-model tests use), sample times and states, how to make the model of a Scalar S, and the capabilities
// it is expected to have. The checks are generic and switch on the concepts of gyro/ode/model.hpp:
//   - every model: the RHS is finite at the sample states; the long double model's RHS is the double one's;
//   - LinearPeriodicModel: A(t) x == rhs(t, x), A(t + T) = A(t); HasHalfPeriodSymmetry: S A(t + T/2) S = A(t),
//     S² = I; HasSymplecticForm: Aᵀ J + J A = 0;
//   - HasFirstIntegral: d/dt of the first integral along the RHS is zero (a central difference, no integration);
//   - HasJacobian: the Jacobian against central differences of the RHS;
//   - HasProjection: projecting is idempotent; HasEvents: finite event functions, valid directions;
// and one table of bad parameter sets, each rejected with an InvalidParameter naming the parameter.
// The physics of each model (closed forms, the papers' examples, long integrations) stays in its own file.

#include <Eigen/Core>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "gyro/analysis/marked_points.hpp"
#include "gyro/errors.hpp"
#include "gyro/models/base_motion.hpp"
#include "gyro/models/cardan_gyro.hpp"
#include "gyro/models/fluid_top.hpp"
#include "gyro/models/gyrocompass.hpp"
#include "gyro/models/horizon_compass.hpp"
#include "gyro/models/linear_horizon_compass.hpp"
#include "gyro/ode/model.hpp"
#include "support/matchers.hpp"
#include "support/test_models.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;
using Catch::Matchers::StartsWith;
using gyro::deg;
using gyro::testing::IsApprox;

// Every member of every model template compiles in both scalar types (and with a concrete base trajectory).
template class gyro::CardanGyro<double>;
template class gyro::CardanGyro<long double>;
template class gyro::CardanGyroFastTime<double>;
template class gyro::CardanGyroFastTime<long double>;
template class gyro::KinematicTrajectory<double>;
template class gyro::KinematicTrajectory<long double>;
template class gyro::Gyrocompass<double>;
template class gyro::Gyrocompass<long double>;
template class gyro::HorizonCompass<double>;
template class gyro::HorizonCompass<long double>;
template class gyro::HorizonCompass<double, gyro::ShipTrajectory<double>>;
template class gyro::HorizonCompass<long double, gyro::ShipTrajectory<long double>>;
template class gyro::LinearHorizonCompass<double>;
template class gyro::LinearHorizonCompass<long double>;
template class gyro::ImbalanceEllipseModel<double>;
template class gyro::ImbalanceEllipseModel<long double>;
// (the traits below use the type-erased base; with a concrete one the compass is the same kind of model)
static_assert(gyro::HasFirstIntegral<gyro::HorizonCompass<double, gyro::ShipTrajectory<double>>>);
static_assert(gyro::HasFirstIntegral<gyro::HorizonCompass<long double, gyro::ShipTrajectory<long double>>>);

namespace {

// ---------------------------------------------------------------------------------------------------------
// Capabilities: what the concepts detect, compared at compile time with what each traits struct declares,
// so a model that silently loses one (a changed signature) stops compiling here.

struct Capabilities {
  bool jacobian = false, first_integral = false, projection = false, events = false;
  bool linear_periodic = false, half_period_symmetry = false, symplectic_form = false;
  constexpr bool operator==(const Capabilities&) const = default;
};

template <class M>
constexpr Capabilities capabilities_of() {
  return {gyro::HasJacobian<M>,          gyro::HasFirstIntegral<M>,      gyro::HasProjection<M>,
          gyro::HasEvents<M>,            gyro::LinearPeriodicModel<M>,   gyro::HasHalfPeriodSymmetry<M>,
          gyro::HasSymplecticForm<M>};
}

using Samples = std::vector<Eigen::VectorXd>;

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// The traits. Each has: kName, Model<S>, kCaps, kHasLongDouble, Setup (label + parameters), setups(),
// times(setup), states(setup) (double; cast to S exactly), with_model<S>(setup, f) calling f(model).

/// The parameter sets of seed 000 used by tests/models/cardan_gyro_test.cpp.
std::vector<std::pair<const char*, gyro::CardanParameters>> cardan_parameter_sets() {
  gyro::CardanInertias heavy;  // the Routhian test's heavy frames: ω comparable to Ω, an imbalance a != 0
  heavy.I = 1.0, heavy.I0 = 0.62;
  heavy.I1x = 0.15, heavy.I1y = 0.45, heavy.I1z = 0.55;
  heavy.I2x = 0.7, heavy.I2y = 0.35, heavy.I2z = 0.9;
  heavy.m = 0.8, heavy.g = 9.81, heavy.lambda = 0.01;
  heavy.phi = 0.7, heavy.omega = 0.9, heavy.Omega = 2.5;
  gyro::CardanParameters mu3;  // μ = 1e-3, the first-integral run
  mu3.omega = 1, mu3.Omega = 1e3;
  return {{"defaults (mu = 1e-4)", gyro::CardanParameters{}},
          {"mu = 1e-3", mu3},
          {"heavy frames (omega = 0.9, Omega = 2.5)", heavy.parameters()},
          {"the Earth instrument (mu = 1.2e-8)", gyro::CardanInertias::earth_instrument().parameters()}};
}

/// (α, β, α̇, β̇): the released start of the tests and the Routhian test's states.
Samples cardan_states() {
  return {vec({0.3, 0.2, 0, 0}), vec({0.3, 0.2, 0.4, -0.7}), vec({2.1, -0.9, -1.3, 0.25}), vec({-1.0, 1.2, 0.05, 2.0})};
}

struct CardanTraits {
  static constexpr const char* kName = "CardanGyro";
  template <class S>
  using Model = gyro::CardanGyro<S>;
  static constexpr Capabilities kCaps{.first_integral = true};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 2;  // (α̇, β̇), (α̈, β̈)
  struct Setup {
    const char* label;
    gyro::CardanParameters p;
  };
  static std::vector<Setup> setups() {
    std::vector<Setup> out;
    for (const auto& [label, p] : cardan_parameter_sets()) out.push_back({label, p});
    return out;
  }
  static std::vector<double> times(const Setup&) { return {0.0, 1.5}; }  // autonomous
  static double condition(const Setup&) { return 100; }
  static Samples states(const Setup&) { return cardan_states(); }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::CardanGyro<S>(s.p));
  }
};

struct CardanFastTimeTraits : CardanTraits {
  static constexpr const char* kName = "CardanGyroFastTime";
  template <class S>
  using Model = gyro::CardanGyroFastTime<S>;
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::CardanGyroFastTime<S>(s.p));
  }
};

struct KinematicTraits : CardanTraits {
  static constexpr const char* kName = "KinematicTrajectory";
  template <class S>
  using Model = gyro::KinematicTrajectory<S>;
  static constexpr int kBlock = 2;  // (α̇, β̇)
  static Samples states(const Setup&) { return {vec({0.3, 0.2}), vec({2.1, -0.9}), vec({-1.0, 1.2})}; }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::KinematicTrajectory<S>(s.p));
  }
};

/// The Cardan gyro with the marked-point event dF/dt (gyro/analysis/marked_points.hpp): the model type with
/// events that the analyses hand to the drivers.
struct MarkedPointTraits : CardanTraits {
  static constexpr const char* kName = "marked_point_events(CardanGyro)";
  template <class S>
  using Model = decltype(gyro::marked_point_events(std::declval<const gyro::CardanGyro<S>&>()));
  static constexpr Capabilities kCaps{.events = true};
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    const gyro::CardanGyro<S> g(s.p);  // the event model refers to it
    f(gyro::marked_point_events(g));
  }
};

struct GyrocompassTraits {
  static constexpr const char* kName = "Gyrocompass";
  template <class S>
  using Model = gyro::Gyrocompass<S>;
  static constexpr Capabilities kCaps{
      .linear_periodic = true, .half_period_symmetry = true, .symplectic_form = true};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 1;  // components of different units
  struct Setup {
    const char* label;
    gyro::GyrocompassParams<double> p;
  };
  static std::vector<Setup> setups() {
    auto example = gyro::Gyrocompass<double>::params_of(gyro::GyrocompassPhysical{});  // 30 kn, 4 min, 70°
    auto resonant = example;
    resonant.p = 2.5 * example.omega;  // the example of the verdict test: a real pair of multipliers
    return {{"nondimensional (g = omega = 1, nu = 0.3, p = 0.8, mu = 0.1)", {1.0, 0.3, 0.8, 0.1, 1.0}},
            {"the paper's example (SI units)", example},
            {"the paper's example with p = 2.5 omega", resonant}};
  }
  /// The times of the former per-model checks at ω = 1, scaled by 1/ω.
  static std::vector<double> times(const Setup& s) {
    std::vector<double> out;
    for (double t : {0.0, 0.3, 0.4, 0.5, 1.7, 2.5, 4.0, 5.1}) out.push_back(t / s.p.omega);
    return out;
  }
  static Samples states(const Setup&) { return {vec({0.3, -1.2, 0.7, 2.1}), vec({1, 0, 0, 0}), vec({0, 0, 0, 1})}; }
  static double condition(const Setup&) { return 100; }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::Gyrocompass<S>({S(s.p.g), S(s.p.nu), S(s.p.p), S(s.p.mu), S(s.p.omega)}));
  }
};

/// The manoeuvres of tests/models/horizon_compass_test.cpp, in a Scalar S.
enum class Manoeuvre { rest, rhumb_line, great_circle, speed_change, turn, circulation };

template <class S>
gyro::AnyBaseTrajectory<S> manoeuvre(Manoeuvre m) {
  const gyro::EarthParameters earth{};
  const gyro::GeoPoint start{deg(60), deg(30)};
  switch (m) {
    case Manoeuvre::rest: return gyro::at_rest<S>(earth, start);
    case Manoeuvre::rhumb_line: return gyro::straight_run<S>(earth, start, deg(45), 15, gyro::Route::rhumb_line);
    case Manoeuvre::great_circle: return gyro::straight_run<S>(earth, start, deg(60), 15, gyro::Route::great_circle);
    case Manoeuvre::speed_change: return gyro::speed_change<S>(earth, start, deg(90), 5, 15, 3600, 600);
    case Manoeuvre::turn: return gyro::turn<S>(earth, start, deg(0), 10, 3600, deg(120), deg(1));
    case Manoeuvre::circulation:
    default: return gyro::circulation<S>(earth, start, deg(0), 10, deg(0.5));
  }
}

/// How much evaluating a manoeuvre's r1, ṙ1, r̈1 amplifies rounding: R/r for a small circle of radius r
/// (the turn: 10 m/s at 1 deg/s; the circulation: 10 m/s at 0.5 deg/s), 1 for the others.
double manoeuvre_condition(Manoeuvre m) {
  const double R = gyro::EarthParameters{}.radius;
  switch (m) {
    case Manoeuvre::turn: return R / (10 / deg(1));
    case Manoeuvre::circulation: return R / (10 / deg(0.5));
    default: return 1;
  }
}

struct HorizonTraits {
  static constexpr const char* kName = "HorizonCompass";
  template <class S>
  using Model = gyro::HorizonCompass<S>;
  static constexpr Capabilities kCaps{.first_integral = true};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 3;  // two 3-vectors
  struct Setup {
    const char* label;
    gyro::HorizonCompassParameters p;
    Manoeuvre base;
  };
  static std::vector<Setup> setups() {
    gyro::HorizonCompassParameters ideal, imbalanced, varying;
    imbalanced.delta = 1e-3;
    varying.height_variation = 0.2, varying.height_variation_period = 600, varying.detuning = 0.01;
    varying.delta = 5e-4;
    return {{"ideal, at rest", ideal, Manoeuvre::rest},
            {"ideal, rhumb line", ideal, Manoeuvre::rhumb_line},
            {"imbalanced (delta = 1e-3), great circle", imbalanced, Manoeuvre::great_circle},
            {"imbalanced, speed change", imbalanced, Manoeuvre::speed_change},
            {"varying height, detuned, imbalanced, turn", varying, Manoeuvre::turn},
            {"varying height, detuned, imbalanced, circulation", varying, Manoeuvre::circulation}};
  }
  static double condition(const Setup& s) { return std::max(100.0, manoeuvre_condition(s.base)); }
  static std::vector<double> times(const Setup&) { return {0.0, 1234.5, 3700.0, 7000.0}; }
  /// Tilted starts at a few times (tilts of 1e-2 and 3e-3 rad: a compass well off its manifold's ideal point).
  static Samples states(const Setup& s) {
    const gyro::HorizonCompass<double> c(s.p, manoeuvre<double>(s.base));
    return {c.tilted_start(0, 1e-2, 0), c.tilted_start(500, 3e-3, -2e-3), c.tilted_start(3700, -1e-2, 5e-3)};
  }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::HorizonCompass<S>(s.p, manoeuvre<S>(s.base)));
  }
};

/// (ρ, u) states near the ideal compass: ρ ~ 1e-4 rad, u = v1 + a small horizontal error, at 3700 s.
Samples linear_horizon_states(Manoeuvre m) {
  const auto b = manoeuvre<double>(m).sample(3700);
  const auto [e, n] = gyro::local_east_north<double>(b.r1);
  Samples out;
  for (const auto& [tn, te, du] : {std::tuple{1e-4, -2e-4, 1e-6}, std::tuple{-3e-4, 0.0, -2e-6}}) {
    Eigen::VectorXd x(6);
    x << tn * n + te * e, b.v1 + du * e;
    out.push_back(x);
  }
  return out;
}

struct LinearHorizonTraits {
  static constexpr const char* kName = "LinearHorizonCompass";
  template <class S>
  using Model = gyro::LinearHorizonCompass<S>;
  static constexpr Capabilities kCaps{};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 3;  // two 3-vectors
  struct Setup {
    const char* label;
    gyro::LinearHorizonOptions opt;
    Manoeuvre base;
  };
  static std::vector<Setup> setups() {
    return {{"(3.7), rhumb line", {0, false}, Manoeuvre::rhumb_line},
            {"(6.4), delta = 1e-3, turn", {1e-3, false}, Manoeuvre::turn},
            {"(6.4) with the theta v1 term, circulation", {1e-3, true}, Manoeuvre::circulation}};
  }
  static double condition(const Setup& s) { return std::max(100.0, manoeuvre_condition(s.base)); }
  static std::vector<double> times(const Setup&) { return {0.0, 3700.0, 7000.0}; }
  static Samples states(const Setup& s) { return linear_horizon_states(s.base); }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::LinearHorizonCompass<S>(gyro::EarthParameters{}, manoeuvre<S>(s.base), s.opt));
  }
};

struct ImbalanceEllipseTraits {
  static constexpr const char* kName = "ImbalanceEllipseModel";
  template <class S>
  using Model = gyro::ImbalanceEllipseModel<S>;
  static constexpr Capabilities kCaps{};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 3;  // two 3-vectors
  struct Setup {
    const char* label;
    double delta;
    Manoeuvre base;
  };
  static std::vector<Setup> setups() {
    return {{"delta = 1e-3, great circle", 1e-3, Manoeuvre::great_circle},
            {"delta = 5e-4, speed change", 5e-4, Manoeuvre::speed_change}};
  }
  static double condition(const Setup& s) { return std::max(100.0, manoeuvre_condition(s.base)); }
  static std::vector<double> times(const Setup&) { return {0.0, 3700.0, 7000.0}; }
  /// (w, w'): w ~ 1e-6/s, w' ~ (g/R) 1e-4 rad.
  static Samples states(const Setup&) {
    return {vec({1e-6, -2e-6, 5e-7, 1.5e-10, 0, -1e-10}), vec({-3e-6, 1e-6, 0, 0, 2e-10, 1e-10})};
  }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::ImbalanceEllipseModel<S>(gyro::EarthParameters{}, manoeuvre<S>(s.base), s.delta));
  }
};

/// FluidTop is double only (not a template).
struct FluidTopTraits {
  static constexpr const char* kName = "FluidTop";
  template <class S>
  using Model = gyro::FluidTop;
  static constexpr Capabilities kCaps{};
  static constexpr bool kHasLongDouble = false;
  static constexpr int kBlock = 1;  // components of different units
  struct Setup {
    const char* label;
    gyro::FluidTopParams p;
  };
  /// The parameter sets of tests/models/fluid_top_test.cpp.
  static std::vector<Setup> setups() {
    return {{"defaults", gyro::FluidTopParams{}},
            {"R = 2, omega = 1", {1.0, 1.5, 0.2, 0.3, 0.1, 2.0, 1.0}},
            {"A = 2, omega = 4", {2.0, 0.8, 0.5, 0.4, 0.35, 1.0, 4.0}},
            {"R = -0.5 (hanging)", {1.0, 1.2, 0.1, 0.1, 0.7, -0.5, 2.0}}};
  }
  static std::vector<double> times(const Setup&) { return {0.0}; }  // autonomous
  static Samples states(const Setup&) {
    return {vec({1, 0, 0, 0, 0, 0}), vec({0.3, -0.2, 0.1, 0.05, 0.4, -0.7}), vec({0, 1e-3, 0, 2e-3, 0, 1e-3})};
  }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    f(gyro::FluidTop(s.p));
  }
};

/// The test models of tests/support/test_models.hpp that carry a Jacobian and a projection.
struct OscillatorTraits {
  static constexpr const char* kName = "testing::HarmonicOscillator";
  template <class S>
  using Model = gyro::testing::HarmonicOscillator<S>;
  static constexpr Capabilities kCaps{.jacobian = true, .first_integral = true};
  static constexpr bool kHasLongDouble = true;
  static constexpr int kBlock = 1;  // components of different units
  struct Setup {
    const char* label;
    double w;
  };
  static std::vector<Setup> setups() { return {{"w = 1", 1.0}, {"w = 7.5", 7.5}}; }
  static std::vector<double> times(const Setup&) { return {0.0, 2.0}; }
  static Samples states(const Setup&) { return {vec({1, 0}), vec({0.3, -2.5})}; }
  static double condition(const Setup&) { return 100; }
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    gyro::testing::HarmonicOscillator<S> m;
    m.w = S(s.w);
    f(m);
  }
};

struct ProjectedOscillatorTraits : OscillatorTraits {
  static constexpr const char* kName = "testing::ProjectedOscillator";
  template <class S>
  using Model = gyro::testing::ProjectedOscillator<S>;
  static constexpr Capabilities kCaps{.jacobian = true, .first_integral = true, .projection = true};
  template <class S, class F>
  static void with_model(const Setup& s, F&& f) {
    gyro::testing::ProjectedOscillator<S> m;
    m.w = S(s.w);
    m.level = S(2);
    f(m);
  }
};

template <class T, class S>
struct Case {
  using Traits = T;
  using Scalar = S;
};

using AllCases = std::tuple<Case<CardanTraits, double>, Case<CardanTraits, long double>,                    //
                            Case<CardanFastTimeTraits, double>, Case<CardanFastTimeTraits, long double>,    //
                            Case<KinematicTraits, double>, Case<KinematicTraits, long double>,              //
                            Case<MarkedPointTraits, double>, Case<MarkedPointTraits, long double>,          //
                            Case<GyrocompassTraits, double>, Case<GyrocompassTraits, long double>,          //
                            Case<HorizonTraits, double>, Case<HorizonTraits, long double>,                  //
                            Case<LinearHorizonTraits, double>, Case<LinearHorizonTraits, long double>,      //
                            Case<ImbalanceEllipseTraits, double>, Case<ImbalanceEllipseTraits, long double>,  //
                            Case<FluidTopTraits, double>,                                                   //
                            Case<OscillatorTraits, double>, Case<OscillatorTraits, long double>,            //
                            Case<ProjectedOscillatorTraits, double>, Case<ProjectedOscillatorTraits, long double>>;

/// The families with a long double model (for the long double against double comparison).
using LongDoubleFamilies = std::tuple<CardanTraits, CardanFastTimeTraits, KinematicTraits, MarkedPointTraits,
                                      GyrocompassTraits, HorizonTraits, LinearHorizonTraits, ImbalanceEllipseTraits,
                                      OscillatorTraits, ProjectedOscillatorTraits>;

template <class C>
constexpr bool declared_capabilities_hold() {
  using M = typename C::Traits::template Model<typename C::Scalar>;
  static_assert(gyro::OdeModel<M>);
  static_assert(std::is_same_v<typename M::Scalar, typename C::Scalar>);
  return capabilities_of<M>() == C::Traits::kCaps;
}
template <class... C>
constexpr bool all_declared_capabilities_hold(std::tuple<C...>*) {
  return (declared_capabilities_hold<C>() && ...);
}
static_assert(all_declared_capabilities_hold(static_cast<AllCases*>(nullptr)),
              "a model's detected capabilities differ from those its traits declare");

/// Calls f(model, t, x) for every setup, sample time and sample state of a family, in the Scalar S, with the
/// setup, time and state in the messages of any failure.
template <class Traits, class S, class F>
void for_each_sample(F&& f) {
  for (const auto& setup : Traits::setups()) {
    Traits::template with_model<S>(setup, [&](const auto& m) {
      using M = std::decay_t<decltype(m)>;
      for (double t : Traits::times(setup))
        for (const Eigen::VectorXd& v : Traits::states(setup)) {
          REQUIRE(v.size() == M::kStateSize);
          const typename M::State x = v.cast<S>();
          INFO(Traits::kName << " [" << setup.label << "], t = " << t << ", x = " << x.transpose());
          f(m, S(t), x);
        }
    });
  }
}

template <class S>
constexpr S kEps = std::numeric_limits<S>::epsilon();

}  // namespace

// ---------------------------------------------------------------------------------------------------------

TEMPLATE_LIST_TEST_CASE("model conformance: the RHS is finite at the sample states", "[models][conformance]",
                        AllCases) {
  using S = typename TestType::Scalar;
  for_each_sample<typename TestType::Traits, S>([](const auto& m, S t, const auto& x) {
    std::decay_t<decltype(x)> dx;
    dx.setConstant(std::numeric_limits<S>::quiet_NaN());  // every component must be written
    m.rhs(t, x, dx);
    CHECK(dx.allFinite());
  });
}

TEMPLATE_LIST_TEST_CASE("model conformance: the long double RHS is the double RHS",
                        "[models][conformance][long double]", LongDoubleFamilies) {
  // Same parameters (the long double model is made from the same double values), same state and time (cast
  // exactly). The double RHS carries its own rounding: a few double ulps (u = 1.1e-16) per operation, amplified
  // by the condition of the RHS at the state: the cancellation in its sums (Ω cos β β̇ against ω F_α in the
  // Cardan gyro, u - v1 in the linearised compass, H × Ḣ in the horizon compass), at most ~100 at these
  // sample states (measured: 4e-16 for the Cardan and gyrocompass models, 3e-14 for the horizon compass).
  // A base on a small circle is worse conditioned: its radius r (573 m for the 1 deg/s turn at 10 m/s) is
  // evaluated on the sphere of radius R, so r1, ṙ1, r̈1 lose R/r = 1.1e4 relative to the circle (measured
  // 1.6e-12). The tolerance is 1e-15 (~9 ulps) times that condition, at least 100: 1e-13 for most setups.
  // Each component is compared relative to the size of its block (kBlock consecutive components: the
  // components of one vector, such as Ḣ or ṙ of the horizon compass, whose sizes differ by 1e3; a component
  // alone where the state's components have different units). Relative to itself would be too strict where
  // one component of a vector is small by cancellation (ṙ_z of a compass at rest turns about z).
  constexpr double kUlp = 1e-15;  // ~9 double ulps (eps = 2.2e-16)
  using Traits = TestType;
  for (const auto& setup : Traits::setups()) {
    Traits::template with_model<double>(setup, [&](const auto& md) {
      Traits::template with_model<long double>(setup, [&](const auto& ml) {
        for (double t : Traits::times(setup))
          for (const Eigen::VectorXd& v : Traits::states(setup)) {
            using Md = std::decay_t<decltype(md)>;
            using Ml = std::decay_t<decltype(ml)>;
            const typename Md::State xd = v;
            const typename Ml::State xl = v.cast<long double>();
            typename Md::State fd;
            typename Ml::State fl;
            md.rhs(t, xd, fd);
            ml.rhs(static_cast<long double>(t), xl, fl);
            INFO(Traits::kName << " [" << setup.label << "], t = " << t << ", x = " << xd.transpose());
            INFO("double: " << fd.transpose() << "\nlong double: " << fl.transpose());
            typename Ml::State scale;  // the size of each component's block
            for (int i = 0; i < Ml::kStateSize; i += Traits::kBlock)
              scale.segment(i, Traits::kBlock)
                  .setConstant(std::max(fl.segment(i, Traits::kBlock).cwiseAbs().maxCoeff(),
                                        std::numeric_limits<long double>::min()));
            const double tol = kUlp * Traits::condition(setup);
            CHECK_THAT(typename Ml::State(fd.template cast<long double>().cwiseQuotient(scale)),
                       IsApprox(fl.cwiseQuotient(scale), tol));
          }
      });
    });
  }
}

TEMPLATE_LIST_TEST_CASE("model conformance: a linear periodic model is x' = A(t) x with the declared structure",
                        "[models][conformance][linear]", AllCases) {
  using S = typename TestType::Scalar;
  using M = typename TestType::Traits::template Model<S>;
  if constexpr (gyro::LinearPeriodicModel<M>) {
    for_each_sample<typename TestType::Traits, S>([](const M& m, S t, const typename M::State& x) {
      using Mat = gyro::MatrixOf<M>;
      const Mat A = m.A(t);
      const S T = m.period();
      REQUIRE(T > 0);
      typename M::State dx;
      m.rhs(t, x, dx);
      // rhs and A(t)·x are two evaluation orders of the same sums. With at most two nonzero terms per row of A
      // (true of every model here), each is within 2u Σ_j |A_ij x_j| of the exact value, u = eps/2: they differ
      // by at most 2 eps max_i Σ_j |A_ij x_j| (6.5e-16 for the nondimensional gyrocompass, the former 1e-15).
      const S row_sum = (A.cwiseAbs() * x.cwiseAbs()).maxCoeff();
      CHECK_THAT(dx, IsApprox(typename M::State(A * x), 2 * kEps<S> * row_sum));
      // A(t + T) = A(t), S A(t + T/2) S = A(t), Aᵀ J + J A = 0: the constant part of A cancels exactly (the
      // signs of S and J are exact); what remains is the rounding of the periodic part's phase ω(t + T) (below
      // 12 rad at these times: 2u·12 = 2.7e-15 rad) times its amplitude μω, at most 0.1 of the largest entry of
      // A in these setups: below 4 eps max|A_ij| (8.9e-16 for the nondimensional gyrocompass, the former 1e-15).
      const S tol = 4 * kEps<S> * A.cwiseAbs().maxCoeff();
      CHECK_THAT(m.A(t + T), IsApprox(A, tol));
      if constexpr (gyro::HasHalfPeriodSymmetry<M>) {
        const Mat Sm = m.half_period_symmetry();
        CHECK_THAT(Mat(Sm * m.A(t + T / 2) * Sm), IsApprox(A, tol));
        CHECK_THAT(Mat(Sm * Sm), IsApprox(Mat::Identity(), S(0)));  // S = S⁻¹: a signed permutation, exactly
      }
      if constexpr (gyro::HasSymplecticForm<M>) {
        const Mat J = m.symplectic_form();
        CHECK_THAT(Mat(A.transpose() * J + J * A), IsApprox(Mat::Zero(), tol));
        CHECK(std::abs(J.determinant()) > S(0.5));  // a form, not the zero matrix (J here is ±1 and 0)
      }
    });
  } else {
    SUCCEED(TestType::Traits::kName << " is not a LinearPeriodicModel");
  }
}

TEMPLATE_LIST_TEST_CASE("model conformance: the first integral does not change along the RHS",
                        "[models][conformance][first integral]", AllCases) {
  // An independent check of rhs against first_integral that integrates nothing: the central difference
  //   D(h) = [I(t + h, x + h f) − I(t − h, x − h f)] / (2h),   f = rhs(t, x),
  // is dI/dt along the flow at (t, x) plus the truncation c h² (from d³I/ds³ along the line x + s f) plus the
  // round-off ~ eps max|I| / h of the two values differenced. Both are estimated at each step of the scan
  // h = τ 2^-j, j = 1 … 60 (τ = |x|∞/|f|∞, the time in which the state moves by its own size): the truncation
  // from the neighbouring steps (Richardson: D(2h) − D(h) = 3ch²), the round-off as eps max|I| / h; the step
  // with the smallest sum is used. (The step cannot be fixed in advance: in the fast-time Cardan gyro at μ = 1e-8
  // the velocities move 1e8 times faster than the angles that carry most of I.) A wrong RHS makes D(h) tend
  // to dI/dt ≠ 0, where D(2h) − D(h) still vanishes, so the estimate does not hide it. The check allows 10
  // times the estimate and requires that this still resolves dI/dt to 1e-5 of the gross rate
  //   s = Σ_i |∂I/∂x_i f_i| + |∂I/∂t|   (the terms whose cancellation D measures, by central differences too),
  // so that a term of the RHS that is missing or wrong by a factor would show.
  using S = typename TestType::Scalar;
  using M = typename TestType::Traits::template Model<S>;
  if constexpr (gyro::HasFirstIntegral<M>) {
    for_each_sample<typename TestType::Traits, S>([](const M& m, S t, const typename M::State& x) {
      using State = typename M::State;
      State f;
      m.rhs(t, x, f);
      const S fs = f.cwiseAbs().maxCoeff();
      if (fs == 0) return;  // an equilibrium: nothing to check
      const S tau = std::max(x.cwiseAbs().maxCoeff(), std::numeric_limits<S>::min()) / fs;
      const auto I = [&](S dt, const State& y) { return static_cast<S>(m.first_integral(t + dt, y)); };
      const auto D = [&](S h) { return (I(h, State(x + h * f)) - I(-h, State(x - h * f))) / (2 * h); };
      const auto I_max = [&](S h) {
        return std::max(std::abs(I(h, State(x + h * f))), std::abs(I(-h, State(x - h * f))));
      };
      std::vector<S> Ds;  // D(τ 2^-j), j = 0 … 61
      for (int j = 0; j <= 61; ++j) Ds.push_back(D(std::ldexp(tau, -j)));
      S h = 0, err = std::numeric_limits<S>::infinity(), Dh = 0;
      for (int j = 1; j <= 60; ++j) {
        const S hj = std::ldexp(tau, -j);
        // c h² from both neighbours (D(2h) − D(h) = 3ch², D(h) − D(h/2) = 3ch²/4), the larger: one coincidence
        // of two differences cannot make a large step look accurate
        const S trunc = std::max(std::abs(Ds[j - 1] - Ds[j]) / 3, 4 * std::abs(Ds[j] - Ds[j + 1]) / 3);
        const S ej = trunc + kEps<S> * I_max(hj) / hj;
        if (ej < err) h = hj, err = ej, Dh = Ds[j];
      }
      S s = std::abs(I(h, x) - I(-h, x)) / (2 * h);  // the gross rate at the chosen step
      for (int i = 0; i < M::kStateSize; ++i) {
        State p = x, q = x;
        p[i] += h * f[i], q[i] -= h * f[i];
        s += std::abs(I(0, p) - I(0, q)) / (2 * h);
      }
      const S bound = 10 * err;
      INFO("dI/dt = " << Dh << ", gross rate " << s << ", bound " << bound << ", h = " << h << " (tau " << tau << ")");
      CHECK_THAT(static_cast<double>(Dh), Catch::Matchers::WithinAbs(0, static_cast<double>(bound)));
      if (s > 0) CHECK(bound <= S(1e-5) * s);  // s = 0: each term vanishes on its own (a turning point)
    });
  } else {
    SUCCEED(TestType::Traits::kName << " has no first integral");
  }
}

TEMPLATE_LIST_TEST_CASE("model conformance: the Jacobian is the derivative of the RHS",
                        "[models][conformance][jacobian]", AllCases) {
  // Central differences of rhs in x_j with h_j = η max(|x|∞, 1), η = eps^(1/3): truncation η² |f'''| |x|²,
  // round-off eps |f| / h; both below 100 η² (|J| + |f|) at these states (η² = 3.6e-11 in double).
  using S = typename TestType::Scalar;
  using M = typename TestType::Traits::template Model<S>;
  if constexpr (gyro::HasJacobian<M>) {
    for_each_sample<typename TestType::Traits, S>([](const M& m, S t, const typename M::State& x) {
      using Mat = gyro::MatrixOf<M>;
      using State = typename M::State;
      Mat J, Jfd;
      m.jacobian(t, x, J);
      const S eta = std::cbrt(kEps<S>), h = eta * std::max(x.cwiseAbs().maxCoeff(), S(1));
      State f, fp, fm;
      m.rhs(t, x, f);
      for (int j = 0; j < M::kStateSize; ++j) {
        State p = x, q = x;
        p[j] += h, q[j] -= h;
        m.rhs(t, p, fp);
        m.rhs(t, q, fm);
        Jfd.col(j) = (fp - fm) / (2 * h);
      }
      CHECK_THAT(J, IsApprox(Jfd, 100 * eta * eta * (J.cwiseAbs().maxCoeff() + f.cwiseAbs().maxCoeff())));
    });
  } else {
    SUCCEED(TestType::Traits::kName << " has no Jacobian");
  }
}

TEMPLATE_LIST_TEST_CASE("model conformance: projection and events are well formed", "[models][conformance]",
                        AllCases) {
  using S = typename TestType::Scalar;
  using M = typename TestType::Traits::template Model<S>;
  if constexpr (gyro::HasProjection<M> || gyro::HasEvents<M>) {
    for_each_sample<typename TestType::Traits, S>([](const M& m, S t, const typename M::State& x) {
      if constexpr (gyro::HasProjection<M>) {
        // project() lands on the manifold: projecting again moves the state by rounding only
        typename M::State y = x;
        m.project(t, y);
        REQUIRE(y.allFinite());
        typename M::State z = y;
        m.project(t, z);
        CHECK_THAT(z, IsApprox(y, 4 * kEps<S> * y.cwiseAbs().maxCoeff()));
      }
      if constexpr (gyro::HasEvents<M>) {
        gyro::EventVectorOf<M> g;
        g.setConstant(std::numeric_limits<S>::quiet_NaN());
        m.events(t, x, g);
        CHECK(g.allFinite());
        for (int i = 0; i < M::kEventCount; ++i) {
          const int d = m.event_direction(i);
          CHECK((d == -1 || d == 0 || d == 1));
        }
      }
    });
  } else {
    SUCCEED(TestType::Traits::kName << " has neither a projection nor events");
  }
}

// ---------------------------------------------------------------------------------------------------------
// Bad parameters: one row per case, each rejected with a gyro::InvalidParameter whose field() is the name and
// whose what() contains it and reads as given (whole, or its start where the message lists long values).

namespace {

struct BadParameterRow {
  std::string model;    ///< what is built
  std::string field;    ///< the parameter the error must name
  std::string message;  ///< the expected what()
  bool whole;           ///< what() == message (else it starts with message)
  std::function<void()> build;
};

template <class S>
void add_scalar_rows(std::vector<BadParameterRow>& rows, const std::string& s) {
  using gyro::CardanParameters;
  const auto cardan = [](CardanParameters p) { return [p] { (void)gyro::CardanGyro<S>(p); }; };
  CardanParameters p;
  p.omega = 0;
  rows.push_back({"CardanGyro<" + s + ">", "omega", "omega: expected a finite value > 0, got 0", true, cardan(p)});
  p = {}, p.Omega = 0;
  rows.push_back({"CardanGyro<" + s + ">", "Omega", "Omega: expected a rotor rate != 0, got 0", true, cardan(p)});
  p = {}, p.Q = 1.0, p.R = 1.1;
  rows.push_back({"CardanGyro<" + s + ">", "Q",
                  "Q: expected f(beta) = Q - R sin^2(beta) > 0 for all beta (Q > max(R, 0)), got Q = 1, R = "
                  "1.1000000000000001 (f = -0.10000000000000009 at beta = pi/2)",
                  true, cardan(p)});
  p = {}, p.P = std::nan("");
  rows.push_back({"CardanGyro<" + s + ">", "P", "P: expected a finite value, got nan", true, cardan(p)});
  p = {}, p.phi = 2;
  rows.push_back({"CardanGyro<" + s + ">", "phi", "phi: expected |phi| <= pi/2, got 2", true, cardan(p)});
  p = {}, p.omega = -1;
  rows.push_back({"CardanGyroFastTime<" + s + ">", "omega", "omega: expected a finite value > 0, got -1", true,
                  [p] { (void)gyro::CardanGyroFastTime<S>(p); }});
  p = {}, p.Omega = 0;
  rows.push_back({"KinematicTrajectory<" + s + ">", "Omega", "Omega: expected a rotor rate != 0, got 0", true,
                  [p] { (void)gyro::KinematicTrajectory<S>(p); }});

  using Q = gyro::GyrocompassParams<S>;
  const Q base{1, S(0.3), S(0.8), S(0.1), 1};
  const auto compass = [](Q q) { return [q] { (void)gyro::Gyrocompass<S>(q); }; };
  Q q = base;
  q.nu = 0;
  rows.push_back({"Gyrocompass<" + s + ">", "nu", "nu: expected a finite value > 0, got 0", true, compass(q)});
  q = base, q.omega = -1;
  rows.push_back({"Gyrocompass<" + s + ">", "omega", "omega: expected a finite value > 0, got -1", true, compass(q)});
  q = base, q.p = std::numeric_limits<S>::quiet_NaN();
  rows.push_back({"Gyrocompass<" + s + ">", "p", "p: expected a finite value > 0, got nan", true, compass(q)});
  q = base, q.mu = std::numeric_limits<S>::infinity();
  rows.push_back({"Gyrocompass<" + s + ">", "mu", "mu: expected a finite value, got inf", true, compass(q)});
  q = base, q.g = 0;
  rows.push_back({"Gyrocompass<" + s + ">", "g", "g: expected a finite value > 0, got 0", true, compass(q)});

  const auto base_motion = gyro::at_rest<S>(gyro::EarthParameters{}, {deg(45), 0});
  const auto horizon = [base_motion](gyro::HorizonCompassParameters hp) {
    return [hp, base_motion] { (void)gyro::HorizonCompass<S>(hp, base_motion); };
  };
  gyro::HorizonCompassParameters hp;
  hp.mass = -1;
  rows.push_back({"HorizonCompass<" + s + ">", "mass", "mass: expected a finite value > 0, got -1", true, horizon(hp)});
  hp = {}, hp.delta = std::nan("");
  rows.push_back({"HorizonCompass<" + s + ">", "delta", "delta: expected a finite value, got nan", true, horizon(hp)});
  hp = {}, hp.height_variation = 1.5;
  rows.push_back({"HorizonCompass<" + s + ">", "height_variation",
                  "height_variation: expected |height_variation| < 1, got 1.5", true, horizon(hp)});
  hp = {}, hp.earth.radius = 0;
  rows.push_back({"HorizonCompass<" + s + ">", "earth radius", "earth radius: expected a finite value > 0, got 0", true,
                  horizon(hp)});

  gyro::LinearHorizonOptions lo;
  lo.delta = std::nan("");
  rows.push_back({"LinearHorizonCompass<" + s + ">", "delta", "delta: expected a finite value, got nan", true,
                  [lo, base_motion] {
                    (void)gyro::LinearHorizonCompass<S>(gyro::EarthParameters{}, base_motion, lo);
                  }});
  rows.push_back({"ImbalanceEllipseModel<" + s + ">", "gravity", "gravity: expected a finite value > 0, got 0", true,
                  [base_motion] {
                    gyro::EarthParameters e;
                    e.gravity = 0;
                    (void)gyro::ImbalanceEllipseModel<S>(e, base_motion, 1e-3);
                  }});
}

std::vector<BadParameterRow> bad_parameter_table() {
  std::vector<BadParameterRow> rows;
  add_scalar_rows<double>(rows, "double");
  add_scalar_rows<long double>(rows, "long double");

  // the Cardan gyro's initial conditions and physical description
  rows.push_back({"CardanInitial", "beta0", "beta0: expected |beta0| < pi/2, got 1.6000000000000001", true,
                  [] { gyro::CardanInitial::released(0.1, 1.6).validate(); }});
  {
    gyro::CardanInertias in;
    in.I = 3;  // rotor axial 3 > 2 × equatorial 0.6
    rows.push_back({"CardanInertias", "rotor inertias (I, I0, I0)",
                    "rotor inertias (I, I0, I0): expected principal moments", false, [in] { (void)in.parameters(); }});
    in = {}, in.I1x = 2;
    rows.push_back({"CardanInertias", "inner frame inertias (I1x, I1y, I1z)",
                    "inner frame inertias (I1x, I1y, I1z): expected principal moments", false,
                    [in] { (void)in.parameters(); }});
  }

  // the fluid top
  const auto top = [](gyro::FluidTopParams q) { return [q] { (void)gyro::FluidTop(q); }; };
  gyro::FluidTopParams fq;
  fq.A = 0;
  rows.push_back({"FluidTop", "A", "A: expected a finite value > 0, got 0", true, top(fq)});
  fq = {}, fq.mu = -0.1;
  rows.push_back({"FluidTop", "mu", "mu: expected a finite value >= 0, got -0.10000000000000001", true, top(fq)});
  fq = {}, fq.omega = 0;
  rows.push_back({"FluidTop", "omega", "omega: expected a finite value > 0, got 0", true, top(fq)});
  fq = {}, fq.R = NAN;
  rows.push_back({"FluidTop", "R", "R: expected a finite value, got nan", true, top(fq)});

  // the gyrocompass from its physical description, and the compass frequency (1.4)
  const auto physical = [](gyro::GyrocompassPhysical ph) {
    return [ph] { (void)gyro::Gyrocompass<double>::from_physical(ph); };
  };
  gyro::GyrocompassPhysical ph;
  ph.latitude_deg = 90;
  rows.push_back({"Gyrocompass::from_physical", "latitude_deg", "latitude_deg: expected |latitude_deg| < 90, got 90",
                  true, physical(ph)});
  ph = {}, ph.latitude_deg = -91;
  rows.push_back({"Gyrocompass::from_physical", "latitude_deg", "latitude_deg: expected |latitude_deg| < 90, got -91",
                  true, physical(ph)});
  ph = {}, ph.circulation_min = 0;
  rows.push_back({"Gyrocompass::from_physical", "circulation_min",
                  "circulation_min: expected a finite value > 0, got 0", true, physical(ph)});
  ph = {}, ph.speed_kn = -3;
  rows.push_back({"Gyrocompass::from_physical", "speed_kn", "speed_kn: expected a finite value >= 0, got -3", true,
                  physical(ph)});
  ph = {}, ph.p = 0;
  rows.push_back({"Gyrocompass::from_physical", "p", "p: expected a finite value > 0, got 0", true, physical(ph)});
  rows.push_back({"compass_frequency", "B", "B: expected a finite value > 0, got 0", true,
                  [] { (void)gyro::compass_frequency(100, 0.01, 4, 0, 1); }});
  rows.push_back({"compass_frequency", "eps0", "eps0: expected sin(eps0) > 0, got -0.5", true,
                  [] { (void)gyro::compass_frequency(100, 0.01, 4, 5, -0.5); }});

  // the base trajectories a horizon compass is built on
  const gyro::EarthParameters earth{};
  rows.push_back({"at_rest", "latitude", "latitude: expected |latitude| < pi/2 rad (90 deg), got 1.5707963267948966",
                  true, [earth] { (void)gyro::at_rest<double>(earth, {deg(90), 0}); }});
  rows.push_back({"at_rest", "latitude", "latitude: expected |latitude| < pi/2 rad (90 deg), got -1.5882496193148399",
                  true, [earth] { (void)gyro::at_rest<double>(earth, {-deg(91), 0}); }});
  rows.push_back({"at_rest", "latitude", "latitude: expected a finite value, got nan", true,
                  [earth] { (void)gyro::at_rest<double>(earth, {std::nan(""), 0}); }});
  rows.push_back({"straight_run", "speed", "speed: expected a finite value >= 0, got -1", true,
                  [earth] { (void)gyro::straight_run<double>(earth, {0, 0}, 0, -1); }});
  rows.push_back({"speed_change", "speed change duration", "speed change duration: expected a finite value > 0, got -5",
                  true, [earth] { (void)gyro::speed_change<double>(earth, {0, 0}, 0, 1, 2, 0, -5); }});
  rows.push_back({"circulation", "turn rate", "turn rate: expected a finite value != 0, got 0", true,
                  [earth] { (void)gyro::circulation<double>(earth, {0, 0}, 0, 10, 0); }});
  return rows;
}

}  // namespace

TEST_CASE("model conformance: bad parameters are rejected by name", "[models][conformance][errors]") {
  const auto rows = bad_parameter_table();
  for (const auto& row : rows) {
    INFO(row.model << " with a bad " << row.field);
    try {
      row.build();
      FAIL_CHECK("no exception");
    } catch (const gyro::InvalidParameter& e) {
      CHECK(e.field() == row.field);
      CHECK_THAT(e.what(), Contains(row.field, Catch::CaseSensitive::Yes));
      if (row.whole)
        CHECK_THAT(e.what(), Equals(row.message));
      else
        CHECK_THAT(e.what(), StartsWith(row.message));
    } catch (const std::exception& e) {
      FAIL_CHECK("not an InvalidParameter: " << e.what());
    }
  }
}
