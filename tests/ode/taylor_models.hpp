#pragma once
// Models with known Taylor series for the Taylor driver's tests (tests/ode/taylor_test.cpp); their kernels are
// generated at build time by tests/ode/taylor_generate_test_models.cpp.
#include <Eigen/Core>
#include <cmath>

namespace gyro::test {

/// u' = u (u = e^t u0), v' = cos t (v = sin t + v0), w' = 1/(1 + t)² (w = w0 + 1 − 1/(1 + t)),
/// z' = exp(t) (z = z0 + e^t − 1): exp, sin/cos, a quotient, a square and exp of time.
template <class S = double>
struct SeriesProbe {
  using Scalar = S;
  static constexpr int kStateSize = 4;
  using State = Eigen::Matrix<S, 4, 1>;
  template <class NewScalar>
  SeriesProbe<NewScalar> cast() const {
    return {};
  }
  void rhs(S t, const State& x, State& dx) const {
    using std::cos, std::exp;
    const S q = S(1) + t;
    dx[0] = x[0];
    dx[1] = cos(t);
    dx[2] = S(1) / (q * q);
    dx[3] = exp(t);
  }
};

/// The pendulum θ'' = −ω² sin θ (ω² a run-time parameter). Events: 0, its energy E = ½θ'² − ω² cos θ (constant
/// along solutions: its Taylor coefficients above order 0 vanish); 1, θ − level (both directions).
template <class S = double>
struct Pendulum {
  using Scalar = S;
  static constexpr int kStateSize = 2;
  static constexpr int kEventCount = 2;
  using State = Eigen::Matrix<S, 2, 1>;
  double omega2 = 1, level = 0;
  template <class NewScalar>
  Pendulum<NewScalar> cast() const {
    return {omega2, level};
  }
  void rhs(S, const State& x, State& dx) const {
    using std::sin;
    dx[0] = x[1];
    dx[1] = -S(omega2) * sin(x[0]);
  }
  void events(S, const State& x, Eigen::Matrix<S, 2, 1>& g) const {
    using std::cos;
    g[0] = S(0.5) * x[1] * x[1] - S(omega2) * cos(x[0]);
    g[1] = x[0] - S(level);
  }
  int event_direction(int) const { return 0; }
};

/// The harmonic oscillator x'' = −x with the event x − level (both directions): x = sin t from (0, 1).
template <class S = double>
struct Oscillator {
  using Scalar = S;
  static constexpr int kStateSize = 2;
  static constexpr int kEventCount = 1;
  using State = Eigen::Matrix<S, 2, 1>;
  double level = 0;
  template <class NewScalar>
  Oscillator<NewScalar> cast() const {
    return {level};
  }
  void rhs(S, const State& x, State& dx) const {
    dx[0] = x[1];
    dx[1] = -x[0];
  }
  void events(S, const State& x, Eigen::Matrix<S, 1, 1>& g) const { g[0] = x[0] - S(level); }
  int event_direction(int) const { return 0; }
};

}  // namespace gyro::test
