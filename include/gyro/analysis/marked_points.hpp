#pragma once
/// @file
/// Marked points (section 4 of seed 000): the extrema of F = ΩΦ + ωΨ along the real trajectory.
/// First kind: minima of F (dF/dt = F_α α̇ + F_β β̇ crosses zero rising); second kind: maxima
/// (falling). They are located by the drivers' root finding on dF/dt; the first-kind points trace
/// the slow (kinematic) motion while the nutation loops are stepped over.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "gyro/models/cardan_gyro.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro {

enum class MarkKind { first = 1, second = 2 };

/// One marked point: where, when, and the velocity there.
template <class S = double>
struct MarkedPoint {
  S t;
  S alpha, beta, alpha_dot, beta_dot;
  MarkKind kind;
  S F;  ///< F(α, β) at the point [rad/s]
};

/// The Cardan gyro with one event function, dF/dt, rising at first-kind and falling at second-kind points: a
/// model of its own, templated on Scalar like the gyro, so that the Taylor driver records it (its kernel is
/// generated with the gyro's: tools/taylor_generate.cpp) as every other driver integrates it.
template <class S = double>
class CardanMarks {
 public:
  using Scalar = S;
  static constexpr int kStateSize = 4;
  static constexpr int kEventCount = 1;
  using State = typename CardanGyro<S>::State;

  explicit CardanMarks(const CardanGyro<S>& gyro) : gyro_(gyro) {}
  template <class NewScalar>
  CardanMarks<NewScalar> cast() const {
    return CardanMarks<NewScalar>(gyro_.template cast<NewScalar>());
  }
  void rhs(S t, const State& x, State& dx) const { gyro_.rhs(t, x, dx); }
  void events(S, const State& x, Eigen::Matrix<S, 1, 1>& g) const { g[0] = gyro_.dF_dt(x); }
  int event_direction(int) const { return 0; }
  const CardanGyro<S>& gyro() const { return gyro_; }

 private:
  CardanGyro<S> gyro_;
};

/// The Cardan gyro with its marked-point event (a copy of `gyro`: the result does not refer to the argument).
template <class S>
CardanMarks<S> marked_point_events(const CardanGyro<S>& gyro) {
  return CardanMarks<S>(gyro);
}

/// Converts a located event of marked_point_events into a MarkedPoint.
template <class S, int N>
MarkedPoint<S> to_marked_point(const CardanGyro<S>& gyro, const Event<S, N>& e) {
  return {e.t,
          e.x[0],
          e.x[1],
          e.x[2],
          e.x[3],
          e.direction > 0 ? MarkKind::first : MarkKind::second,
          gyro.F(e.x[0], e.x[1])};
}

}  // namespace gyro
