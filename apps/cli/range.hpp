#pragma once
// Grid options of the CLI (`--omega-range LO:HI:N`, ...).

#include <cmath>
#include <stdexcept>
#include <string>

#include "gyro/analysis/grid_axis.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// "LO:HI:N" -> GridAxis. @throws InvalidParameter naming the option.
inline gyro::GridAxis parse_range(const std::string& option, const std::string& text) {
  const auto bad = [&] {
    return InvalidParameter(option, "LO:HI:N with finite LO < HI and N >= 2", "'" + text + "'");
  };
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  if (c2 == std::string::npos) throw bad();
  gyro::GridAxis g;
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

}  // namespace gyro::cli
