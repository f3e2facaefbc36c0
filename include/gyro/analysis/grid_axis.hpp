#pragma once
/// @file
/// A uniform grid of a scanned parameter (stability charts, resonance scans, the CLI's LO:HI:N ranges).

#include <string>

#include "gyro/errors.hpp"

namespace gyro {

/// A uniform grid lo + i (hi − lo)/(n − 1), i = 0 … n − 1 (n = 1: lo). Computed, never accumulated.
struct GridAxis {
  double lo = 0, hi = 0;
  int n = 1;
  double operator[](int i) const { return n == 1 ? lo : lo + (hi - lo) * double(i) / double(n - 1); }
  void validate(const char* name) const {
    detail::require_finite(std::string(name) + " lo", lo);
    detail::require_finite(std::string(name) + " hi", hi);
    if (n < 1) throw InvalidParameter(std::string(name) + " n", "an integer >= 1", std::to_string(n));
    if (n > 1 && !(hi > lo))
      throw InvalidParameter(std::string(name) + " hi", "hi > lo = " + detail::format_value(lo),
                             detail::format_value(hi));
  }
};

}  // namespace gyro
