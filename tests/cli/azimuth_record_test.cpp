// The CSV reader of `gyro horizon --estimate-delta` (apps/cli/azimuth_record.hpp).
#include "cli/azimuth_record.hpp"

#include <catch2/catch.hpp>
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
