#pragma once
// `gyro horizon --estimate-delta FILE`: the azimuth record the imbalance estimator fits, read from CSV.

#include <algorithm>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// Reads a CSV record with a header row naming the columns `t` and `azimuth_error` (others are ignored,
/// so a `gyro horizon` output file can be read as it is). Blank lines and lines starting with '#' are skipped.
/// @throws InvalidParameter naming the line of a malformed row or a missing column.
inline gyro::AzimuthRecord read_azimuth_record(std::istream& in, const std::string& source = "record") {
  const auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ss(line);
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
      out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  };
  std::string line;
  long lineno = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw InvalidParameter(source, "a CSV header naming t and azimuth_error", "an empty file");
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw InvalidParameter(source + " header", "a column named '" + name + "'", "'" + line + "'");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t it = col("t"), ia = col("azimuth_error");
  gyro::AzimuthRecord rec;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = source + " line " + std::to_string(lineno);
    if (cells.size() != header.size())
      throw InvalidParameter(where, std::to_string(header.size()) + " fields",
                             std::to_string(cells.size()) + " in '" + line + "'");
    double v[2];
    const std::size_t idx[2] = {it, ia};
    for (int k = 0; k < 2; ++k) {
      const std::string& c = cells[idx[k]];
      std::size_t used = 0;
      bool ok = !c.empty();
      try {
        if (ok) v[k] = std::stod(c, &used);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || used != c.size())
        throw InvalidParameter(where, "a number in column '" + header[idx[k]] + "'", "'" + c + "'");
    }
    rec.t.push_back(v[0]);
    rec.azimuth_error.push_back(v[1]);
  }
  return rec;
}

}  // namespace gyro::cli
