#pragma once
/// @file
/// A uniform grid of a scanned parameter (stability charts, resonance scans, the CLI's LO:HI:N ranges).

#include <cmath>
#include <stdexcept>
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

/// "LO:HI:N" (the CLI's and the Python functions' grid options) -> GridAxis.
/// @throws InvalidParameter naming `option` unless LO < HI are finite and N >= 2 is an integer.
inline GridAxis parse_grid_axis(const std::string& option, const std::string& text) {
  const auto bad = [&] { return InvalidParameter(option, "LO:HI:N with finite LO < HI and N >= 2", "'" + text + "'"); };
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string::npos) throw bad();
  GridAxis g;
  try {
    std::size_t used = 0;
    g.lo = std::stod(text.substr(0, c1), &used);
    if (used != c1) throw bad();
    g.hi = std::stod(text.substr(c1 + 1, c2 - c1 - 1), &used);
    if (used != c2 - c1 - 1) throw bad();
    g.n = std::stoi(text.substr(c2 + 1), &used);
    if (used != text.size() - c2 - 1) throw bad();
  } catch (const std::logic_error&) {
    throw bad();
  }
  if (!(std::isfinite(g.lo) && std::isfinite(g.hi) && g.hi > g.lo && g.n >= 2)) throw bad();
  return g;
}

}  // namespace gyro
