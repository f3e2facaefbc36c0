// The CSV reader of `gyro horizon --estimate-delta` (apps/cli/azimuth_record.hpp).
#include "cli/azimuth_record.hpp"

#include <catch2/catch.hpp>
#include <numbers>
#include <sstream>

using Catch::Matchers::Contains;

TEST_CASE("an azimuth record is read from CSV by column name, and malformed rows are refused",
          "[cli][csv]") {
  std::istringstream ok("# a comment\nt,tilt_n,tilt_e,azimuth_error\n0,1,2,3e-4\n\n60, 1, 2, -1.5e-4\n");
  const auto rec = gyro::cli::read_azimuth_record(ok);
  REQUIRE(rec.t.size() == 2);
  CHECK(rec.t[1] == 60);
  CHECK(rec.azimuth_error[0] == 3e-4);
  CHECK(rec.azimuth_error[1] == -1.5e-4);

  std::istringstream no_col("t,tilt_n\n0,1\n");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(no_col),
                    Contains("record header: expected a column named 'azimuth_error'"));
  std::istringstream word("t,azimuth_error\n0,1\nabc,2\n");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(word),
                    Contains("record line 3: expected a number in column 't', got 'abc'"));
  std::istringstream trailing("t,azimuth_error\n0,1x\n");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(trailing),
                    Contains("record line 2: expected a number in column 'azimuth_error'"));
  std::istringstream fields("t,azimuth_error\n0,1,2\n");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(fields, "f.csv"), Contains("f.csv line 2: expected 2 fields, got 3"));
  std::istringstream empty("");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(empty), Contains("expected a CSV header"));
}

TEST_CASE("an azimuth record carries the base's position when the CSV has it", "[cli][csv]") {
  // a `gyro horizon` CSV: latitude_deg and longitude_deg in degrees, read into radians (either may be absent)
  std::istringstream both("t,azimuth_error,latitude_deg,longitude_deg\n0,1e-4,60,-30\n60,2e-4,60,-30\n");
  const auto rec = gyro::cli::read_azimuth_record(both);
  REQUIRE(rec.latitude.size() == 2);
  REQUIRE(rec.longitude.size() == 2);
  CHECK(rec.latitude[1] == 60 * std::numbers::pi / 180);
  CHECK(rec.longitude[0] == -30 * std::numbers::pi / 180);
  std::istringstream lon_only("longitude_deg,t,azimuth_error\n10,0,1e-4\n");
  const auto r2 = gyro::cli::read_azimuth_record(lon_only);
  CHECK(r2.latitude.empty());
  CHECK(r2.longitude.size() == 1);
  std::istringstream none("t,azimuth_error\n0,1e-4\n");
  CHECK(gyro::cli::read_azimuth_record(none).latitude.empty());
  std::istringstream bad("t,azimuth_error,latitude_deg\n0,1e-4,north\n");
  CHECK_THROWS_WITH(gyro::cli::read_azimuth_record(bad), Contains("expected a number in column 'latitude_deg'"));
}
