// libFuzzer target: `gyro horizon --estimate-delta FILE`, the azimuth record's CSV reader
// (cli/azimuth_record.hpp) and the imbalance estimator on whatever it accepts. Every rejection must be
// gyro's InvalidParameter or SolverError: any other exception, a crash, a hang or a sanitizer report is a finding.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>

#include "cli/azimuth_record.hpp"
#include "gyro/analysis/imbalance_estimator.hpp"
#include "gyro/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const gyro::AzimuthRecord rec = gyro::cli::read_azimuth_record(in, "fuzz.csv");
    (void)gyro::estimate_imbalance(rec, 60.0 * std::numbers::pi / 180);
  } catch (const gyro::InvalidParameter&) {
  } catch (const gyro::SolverError&) {
  }
  return 0;
}
