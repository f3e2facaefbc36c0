#pragma once
// `gyro horizon --estimate-delta FILE`: the azimuth record the imbalance estimator fits, read from CSV.

#include <algorithm>
#include <istream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/run_control.hpp"
#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// Reads a CSV record with a header row naming the columns `t` and `azimuth_error`, and the base's position
/// `latitude_deg`, `longitude_deg` [deg] where the header has them (a `gyro horizon` output file has, so the
/// estimator checks that the base was fixed and takes its latitude); other columns are ignored. Blank lines and
/// lines starting with '#' are skipped.
/// Polls the interrupt flag every 4096 lines (a record may be long, or a pipe that never ends).
/// @throws InvalidParameter naming the line of a malformed row or a missing column; Interrupted.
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
    if (++lineno % 4096 == 0) throw_if_interrupted();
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
  const auto lat_it = std::find(header.begin(), header.end(), "latitude_deg");
  const auto lon_it = std::find(header.begin(), header.end(), "longitude_deg");
  std::vector<std::size_t> idx{it, ia};
  if (lat_it != header.end()) idx.push_back(static_cast<std::size_t>(lat_it - header.begin()));
  const bool has_lat = lat_it != header.end();
  if (lon_it != header.end()) idx.push_back(static_cast<std::size_t>(lon_it - header.begin()));
  const bool has_lon = lon_it != header.end();
  gyro::AzimuthRecord rec;
  std::vector<double> v(idx.size());
  while (std::getline(in, line)) {
    if (++lineno % 4096 == 0) throw_if_interrupted();
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = source + " line " + std::to_string(lineno);
    if (cells.size() != header.size())
      throw InvalidParameter(where, std::to_string(header.size()) + " fields",
                             std::to_string(cells.size()) + " in '" + line + "'");
    for (std::size_t k = 0; k < idx.size(); ++k) {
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
    constexpr double kRad = std::numbers::pi / 180;
    if (has_lat) rec.latitude.push_back(v[2] * kRad);
    if (has_lon) rec.longitude.push_back(v[has_lat ? 3 : 2] * kRad);
  }
  return rec;
}

}  // namespace gyro::cli
