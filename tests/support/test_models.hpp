#pragma once
// Models with exact solutions, for the driver tests (and the capabilities no library model has, for the
// model conformance suite: a Jacobian, a projection).

#include <Eigen/Core>
#include <cmath>

namespace gyro::testing {

/// x'' = -w² x as (x, v): x(t) = cos(w t) x0 + sin(w t) v0 / w.
template <class S = double>
struct HarmonicOscillator {
  using Scalar = S;
  static constexpr int kStateSize = 2;
  using State = Eigen::Matrix<S, 2, 1>;
  S w = 1;
  void rhs(S, const State& x, State& dx) const {
    dx[0] = x[1];
    dx[1] = -w * w * x[0];
  }
  void jacobian(S, const State&, Eigen::Matrix<S, 2, 2>& J) const { J << 0, 1, -w * w, 0; }
  S first_integral(S, const State& x) const { return x[1] * x[1] + w * w * x[0] * x[0]; }
  State exact(S t, const State& x0) const {
    return State(std::cos(w * t) * x0[0] + std::sin(w * t) * x0[1] / w,
                 -w * std::sin(w * t) * x0[0] + std::cos(w * t) * x0[1]);
  }
};

/// The oscillator with the invariant manifold first_integral(x) = level and a projection onto it (the first
/// integral is a quadratic form, so scaling the state moves it onto the level): the model conformance suite's
/// HasProjection case.
template <class S = double>
struct ProjectedOscillator : HarmonicOscillator<S> {
  using typename HarmonicOscillator<S>::State;
  S level = 1;
  void project(S t, State& x) const { x *= std::sqrt(level / this->first_integral(t, x)); }
};

/// x' = A x with A = [[-1, 2, 0], [-2, -1, 0], [0, 0, -0.5]]: exp(At) in closed form.
template <class S = double>
struct LinearSpiral {
  using Scalar = S;
  static constexpr int kStateSize = 3;
  using State = Eigen::Matrix<S, 3, 1>;
  void rhs(S, const State& x, State& dx) const {
    dx[0] = -x[0] + 2 * x[1];
    dx[1] = -2 * x[0] - x[1];
    dx[2] = S(-0.5) * x[2];
  }
  State exact(S t, const State& x0) const {
    const S e = std::exp(-t), c = std::cos(2 * t), s = std::sin(2 * t);
    return State(e * (c * x0[0] + s * x0[1]), e * (-s * x0[0] + c * x0[1]), std::exp(S(-0.5) * t) * x0[2]);
  }
};

}  // namespace gyro::testing
