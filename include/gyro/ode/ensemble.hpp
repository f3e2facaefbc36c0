#pragma once
/// @file
/// What the ensemble drivers (taylor_ensemble.hpp, dop853_ensemble.hpp) share: which trajectory each SIMD lane
/// integrates, and the checks of their arguments. Lanes take the trajectories in order; when a lane's trajectory
/// ends it takes the next one, so a long trajectory does not hold the others' lanes idle; a lane with none left
/// idles on its last problem (its arithmetic is done and ignored). A lane's arithmetic never reads another
/// lane's, so a trajectory's result does not depend on its neighbours or on the lane it runs in.

#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "gyro/errors.hpp"
#include "gyro/ode/solve.hpp"

namespace gyro::detail {

template <int L>
class LaneSchedule {
 public:
  static constexpr std::size_t kIdle = static_cast<std::size_t>(-1);
  /// Lanes 0.. take trajectories 0.. of n.
  explicit LaneSchedule(std::size_t n) : n_(n) {
    for (auto& j : lane_) j = next_ < n_ ? next_++ : kIdle;
  }
  bool active(int l) const { return lane_[static_cast<std::size_t>(l)] != kIdle; }
  bool any_active() const {
    for (auto j : lane_)
      if (j != kIdle) return true;
    return false;
  }
  /// The trajectory of an active lane.
  std::size_t trajectory(int l) const { return lane_[static_cast<std::size_t>(l)]; }
  /// Lane l's trajectory ended: it takes the next one (returns true) or idles.
  bool next(int l) {
    lane_[static_cast<std::size_t>(l)] = next_ < n_ ? next_++ : kIdle;
    return active(l);
  }

 private:
  std::size_t n_, next_ = 0;
  std::array<std::size_t, L> lane_{};
};

/// The ensemble drivers' argument checks: one initial state per model, each valid over [t0, t_end].
/// @throws InvalidParameter naming the value.
template <class M, class State>
void validate_ensemble(std::span<const M> models, std::span<const State> x0, double t0, double t_end) {
  if (models.size() != x0.size())
    throw InvalidParameter("x0", "one initial state per model (" + std::to_string(models.size()) + ")",
                           std::to_string(x0.size()) + " states");
  for (const auto& x : x0) validate_span(t0, x, t_end);
}

}  // namespace gyro::detail
