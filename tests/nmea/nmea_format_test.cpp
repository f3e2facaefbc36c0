// The NMEA 0183 formatter of gyro horizon --nmea (apps/cli/nmea.hpp): checksums against published sentences, the
// fields' rounding and wrap, and not-valid values. The sentences of a run are parsed by pynmea2 in nmea_test.py.
#include "cli/nmea.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace nmea = gyro::cli::nmea;

TEST_CASE("NMEA checksums of published sentences", "[cli][nmea]") {
  // the GGA example of the NMEA 0183 literature and a GPRMC one: *47 and *6A, as printed
  CHECK(nmea::sentence("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") ==
        "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n");
  CHECK(nmea::sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W") ==
        "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\r\n");
  CHECK(nmea::checksum("") == 0);
}

TEST_CASE("NMEA heading and rate fields: two decimals, [0, 360), no -0.00, empty and not valid when not finite",
          "[cli][nmea]") {
  const auto body = [](const std::string& s) { return s.substr(1, s.find('*') - 1); };
  CHECK(body(nmea::hdt(274.074)) == "HEHDT,274.07,T");
  CHECK(body(nmea::hdt(359.996)) == "HEHDT,0.00,T");  // rounds to 360.00, which is 0.00
  CHECK(body(nmea::hdt(-0.001)) == "HEHDT,0.00,T");
  CHECK(body(nmea::hdt(365.5)) == "HEHDT,5.50,T");
  CHECK(body(nmea::hdt(0)) == "HEHDT,0.00,T");
  CHECK(body(nmea::ths(12.345678)) == "HETHS,12.35,S");
  CHECK(body(nmea::ths(12.3, 'A')) == "HETHS,12.30,A");
  CHECK(body(nmea::rot(-61.234)) == "HEROT,-61.23,A");
  CHECK(body(nmea::rot(59.999)) == "HEROT,60.00,A");
  CHECK(body(nmea::rot(-0.001)) == "HEROT,0.00,A");  // not -0.00
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(body(nmea::hdt(nan)) == "HEHDT,,T");
  CHECK(body(nmea::ths(nan)) == "HETHS,,V");
  CHECK(body(nmea::rot(std::numeric_limits<double>::infinity())) == "HEROT,,V");
  // framing: '$', body, '*', two upper-case hex digits of the XOR, CR LF
  const std::string s = nmea::rot(-61.234);
  REQUIRE(s.size() > 5);
  CHECK(s.front() == '$');
  CHECK(s.substr(s.size() - 2) == "\r\n");
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", nmea::checksum(body(s)));
  CHECK(s.substr(s.size() - 4, 2) == hex);
}
