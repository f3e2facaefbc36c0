#pragma once
/// @file
/// A model that runs a caller's poll before each right-hand side (and Jacobian) and otherwise is the model it
/// wraps: every capability (events, Jacobian, first integral, projection, base trajectory) forwarded, so a driver
/// does the same arithmetic on it, bit for bit. The poll may throw to stop a run within a step, even one whose
/// steps stall between outputs: the CLI polls its signal flag, the Python package Ctrl-C, a worker thread a stop
/// flag. (The SUNDIALS drivers park an exception thrown in a callback and rethrow it once CVODE/ARKODE returns.)

#include <Eigen/Core>
#include <utility>

#include "gyro/ode/model.hpp"

namespace gyro {

/// `poll()` is called (const) before every rhs and jacobian of `M`.
template <OdeModel M, class Poll>
class PolledModel {
 public:
  using Scalar = typename M::Scalar;
  using State = typename M::State;
  static constexpr int kStateSize = M::kStateSize;
  static constexpr int kEventCount = event_count<M>();
  static constexpr bool kExpensiveRhs = requires { requires M::kExpensiveRhs; };

  PolledModel(const M& model, Poll poll) : m_(&model), poll_(std::move(poll)) {}
  void rhs(Scalar t, const State& x, State& dxdt) const {
    poll_();
    m_->rhs(t, x, dxdt);
  }
  void events(Scalar t, const State& x, Eigen::Matrix<Scalar, kEventCount, 1>& g) const
    requires HasEvents<M>
  {
    m_->events(t, x, g);
  }
  int event_direction(int i) const
    requires HasEvents<M>
  {
    return m_->event_direction(i);
  }
  void jacobian(Scalar t, const State& x, MatrixOf<M>& J) const
    requires HasJacobian<M>
  {
    poll_();
    m_->jacobian(t, x, J);
  }
  Scalar first_integral(Scalar t, const State& x) const
    requires HasFirstIntegral<M>
  {
    return m_->first_integral(t, x);
  }
  void project(Scalar t, State& x) const
    requires HasProjection<M>
  {
    m_->project(t, x);
  }
  decltype(auto) base() const
    requires requires(const M& m) { m.base(); }
  {
    return m_->base();
  }
  const M& model() const { return *m_; }

 private:
  const M* m_;
  Poll poll_;
};

}  // namespace gyro
