#pragma once
/// @file
/// The common ODE interface: a model is any type that satisfies OdeModel.
///
/// Required:  `Scalar`, `kStateSize`, `State = Eigen::Matrix<Scalar, kStateSize, 1>`,
///            `rhs(t, x, dxdt)` (one argument order everywhere, SUNDIALS' t, x, dxdt).
/// Optional capabilities, detected by the drivers with `if constexpr`:
///   - HasJacobian:       `jacobian(t, x, J)` with `J` an N×N fixed-size matrix (CVODE Newton uses it);
///   - HasFirstIntegral:  `first_integral(t, x) -> Scalar` (a conserved quantity: the tests check it; the
///                        drivers do not monitor it, but CVODE projection requires it);
///   - HasProjection:     `project(t, x)` moves x back onto the invariant manifold (CVODE projection);
///   - HasEvents:         `kEventCount`, `events(t, x, g)`, `event_direction(i)` (root finding);
///   - LinearPeriodicModel: `A(t)` and `period()` for x' = A(t) x with A(t + T) = A(t) (Floquet);
///   - HasHalfPeriodSymmetry: `half_period_symmetry()`, S with S A(t + T/2) S = A(t) (Floquet at half cost);
///   - HasSymplecticForm: `symplectic_form()`, J with Aᵀ J + J A = 0 (the monodromy is then symplectic);
///   - HasInputs:         `Inputs` (trivially copyable), `inputs()`, `set_inputs(u)`: values a simulator sets
///                        between steps (a ship's commanded speed and course); the right-hand side is smooth
///                        in t for fixed inputs, and an integrator restarts when they change.

#include <Eigen/Core>
#include <concepts>
#include <type_traits>

namespace gyro {

template <class M>
using ScalarOf = typename M::Scalar;
template <class M>
using StateOf = typename M::State;
/// The N×N matrix type of a model (Jacobians, A(t), fundamental matrices).
template <class M>
using MatrixOf = Eigen::Matrix<typename M::Scalar, M::kStateSize, M::kStateSize>;

/// True for a scalar that records operations instead of computing them (the Taylor driver's taylor::Record,
/// include/gyro/ode/taylor_tape.hpp): a model's templated rhs runs with it once to be decomposed.
template <class S>
inline constexpr bool kIsRecordingScalar = false;

/// A model's Scalar: a floating-point type, or a recording scalar passing through the same templated rhs.
template <class S>
concept ModelScalar = std::floating_point<S> || kIsRecordingScalar<S>;

template <class M>
concept OdeModel = requires(const M& m, typename M::Scalar t, const typename M::State& x, typename M::State& dxdt) {
  requires ModelScalar<typename M::Scalar>;
  { M::kStateSize } -> std::convertible_to<int>;
  requires(M::kStateSize > 0);
  requires std::same_as<typename M::State, Eigen::Matrix<typename M::Scalar, M::kStateSize, 1>>;
  m.rhs(t, x, dxdt);
};

template <class M>
concept HasJacobian = OdeModel<M> &&
    requires(const M& m, typename M::Scalar t, const typename M::State& x, MatrixOf<M>& J) {
  m.jacobian(t, x, J);
};

template <class M>
concept HasFirstIntegral = OdeModel<M> && requires(const M& m, typename M::Scalar t, const typename M::State& x) {
  { m.first_integral(t, x) } -> std::convertible_to<typename M::Scalar>;
};

template <class M>
concept HasProjection = HasFirstIntegral<M> && requires(const M& m, typename M::Scalar t, typename M::State& x) {
  m.project(t, x);
};

/// The event vector type of a model with events.
template <class M>
using EventVectorOf = Eigen::Matrix<typename M::Scalar, M::kEventCount, 1>;

template <class M>
concept HasEvents = OdeModel<M> &&
    requires(const M& m, typename M::Scalar t, const typename M::State& x, EventVectorOf<M>& g, int i) {
  { M::kEventCount } -> std::convertible_to<int>;
  requires(M::kEventCount > 0);
  m.events(t, x, g);
  /// +1: only rising zero crossings (g goes from - to +), -1: only falling, 0: both.
  { m.event_direction(i) } -> std::convertible_to<int>;
};

/// The number of event functions of a model (0 when it has none).
template <class M>
constexpr int event_count() {
  if constexpr (HasEvents<M>)
    return M::kEventCount;
  else
    return 0;
}

template <class M>
concept LinearPeriodicModel = OdeModel<M> && requires(const M& m, typename M::Scalar t) {
  { m.A(t) } -> std::convertible_to<MatrixOf<M>>;
  { m.period() } -> std::convertible_to<typename M::Scalar>;
};

/// A linear periodic model that declares S A(t + T/2) S = A(t) with S = S⁻¹ (Floquet at half cost).
template <class M>
concept HasHalfPeriodSymmetry = LinearPeriodicModel<M> && requires(const M& m) {
  { m.half_period_symmetry() } -> std::convertible_to<MatrixOf<M>>;
};

/// A linear periodic model that declares a constant J with A(t)ᵀ J + J A(t) = 0 (W is then symplectic).
template <class M>
concept HasSymplecticForm = LinearPeriodicModel<M> && requires(const M& m) {
  { m.symplectic_form() } -> std::convertible_to<MatrixOf<M>>;
};

/// A model with inputs a simulator sets between steps (see the file comment). The integrators change them
/// through their own set_inputs, which restarts the step sequence at the current time.
template <class M>
concept HasInputs = OdeModel<M> && std::is_trivially_copyable_v<typename M::Inputs> &&
    requires(M& m, const M& cm, const typename M::Inputs& u) {
  { cm.inputs() } -> std::convertible_to<typename M::Inputs>;
  m.set_inputs(u);
};

}  // namespace gyro
