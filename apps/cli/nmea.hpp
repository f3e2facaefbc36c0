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

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "gyro/errors.hpp"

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

/// Writes sentences to a file or standard output ("-"), whole sentences only (buffered, written in blocks of
/// whole sentences and on flush), so a run that fails or is interrupted leaves only complete sentences.
class Writer {
 public:
  /// @throws InvalidParameter naming `option_name` when the file cannot be opened.
  explicit Writer(const std::string& path, std::string_view option_name = "nmea") {
    if (path == "-") {
      fd_ = STDOUT_FILENO;
    } else {
      fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0)
        throw InvalidParameter(option_name, "a writable file", "'" + path + "' (" + std::strerror(errno) + ")");
      owned_ = true;
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() {
    try {
      flush();
    } catch (...) {
    }
    if (owned_) ::close(fd_);
  }
  void write(const std::string& s) {
    buffer_ += s;
    ++sentences_;
    if (buffer_.size() >= kBlock) flush();
  }
  void flush() {
    std::size_t done = 0;
    while (done < buffer_.size()) {
      const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(std::string("writing NMEA output failed: ") + std::strerror(errno));
      }
      done += static_cast<std::size_t>(n);
    }
    buffer_.clear();
  }
  long sentences() const { return sentences_; }

 private:
  static constexpr std::size_t kBlock = 1 << 16;
  int fd_ = -1;
  bool owned_ = false;
  std::string buffer_;
  long sentences_ = 0;
};

}  // namespace gyro::cli::nmea
