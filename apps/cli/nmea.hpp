#pragma once
// NMEA 0183 (IEC 61162-1) output of a gyrocompass: the sentences a bridge reads from one (docs/navigation.md).
//
//   $HEHDT,<heading>,T*hh         heading, true (the compass's indicated heading: what a gyrocompass reports)
//   $HETHS,<heading>,<mode>*hh    true heading and status; mode S = simulator (A autonomous, V not valid)
//   $HEROT,<rate>,A*hh            rate of turn [deg/min], "-" = bow turns to port; A = valid (V not valid)
//
// Talker HE (gyro, north seeking). Headings with two decimals in [0.00, 360.00) (rounded first, so 359.996
// reads 0.00), the rate with two decimals, never "-0.00". hh is the XOR of every character between '$' and '*'
// in two upper-case hex digits; each sentence ends with CR LF. A value that is not finite leaves its field empty
// and marks the sentence not valid (THS mode V, ROT status V; HDT has no status and only the empty field).
// These sentences carry no time: the writer emits them at the simulation times the caller chooses.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "cli/output.hpp"

namespace gyro::cli::nmea {

/// XOR of the characters of a sentence's body (the text between '$' and '*').
inline std::uint8_t checksum(std::string_view body) {
  std::uint8_t c = 0;
  for (const char ch : body) c ^= static_cast<std::uint8_t>(ch);
  return c;
}

/// "$" body "*" hh CR LF.
inline std::string sentence(std::string_view body) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::uint8_t c = checksum(body);
  std::string s;
  s.reserve(body.size() + 6);
  s += '$';
  s += body;
  s += '*';
  s += kHex[c >> 4];
  s += kHex[c & 0xF];
  s += "\r\n";
  return s;
}

/// v with `decimals` decimals ("%.*f"), a value that rounds to zero written without its sign ("0.00", not
/// "-0.00"); empty when v is not finite.
inline std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return {};
  if (std::round(std::abs(v) * std::pow(10.0, decimals)) == 0) v = 0.0;  // also turns -0.0 into 0.0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// A heading [deg] with two decimals in [0.00, 360.00): wrapped, rounded to 0.01, and a heading that rounds to
/// 360.00 written as 0.00.
inline std::string heading_field(double deg) {
  if (!std::isfinite(deg)) return {};
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360;
  d = std::round(d * 100) / 100;
  return fixed(d >= 360 ? d - 360 : d, 2);
}

/// $HEHDT: heading, true.
inline std::string hdt(double heading_deg) { return sentence("HEHDT," + heading_field(heading_deg) + ",T"); }

/// $HETHS: true heading and mode indicator (S simulator; V when the heading is not finite).
inline std::string ths(double heading_deg, char mode = 'S') {
  const std::string h = heading_field(heading_deg);
  return sentence("HETHS," + h + "," + std::string(1, h.empty() ? 'V' : mode));
}

/// $HEROT: rate of turn [deg/min], negative to port; status A (V when the rate is not finite).
inline std::string rot(double deg_per_min) {
  const std::string r = fixed(deg_per_min, 2);
  return sentence("HEROT," + r + "," + (r.empty() ? "V" : "A"));
}

/// Sentences to a file or standard output ("-"), through the CLI's output layer (cli/output.hpp: opened at the
/// first block, whole sentences only, flushed at least once a second, every write and close checked: IoError).
/// The path is checked before the run by the caller (validate_outputs).
class Writer {
 public:
  explicit Writer(const std::string& path) : file_(path) {}
  void write(const std::string& sentence) { file_.append(sentence); }
  /// Writes the buffered sentences. @throws IoError naming the file.
  void flush() { file_.flush(); }
  /// Writes the buffered sentences and closes the file, both checked. @throws IoError naming the file.
  void close() { file_.close(); }
  long sentences() const { return file_.records(); }

 private:
  RecordFile file_;
};

}  // namespace gyro::cli::nmea
