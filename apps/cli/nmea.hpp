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
//
// Sinks: a file, standard output ("-"), or udp://A.B.C.D:PORT, one datagram per sentence (with its CR LF) to
// an IPv4 address in dotted-quad form (no name lookup) and a port in 1..65535, e.g. udp://127.0.0.1:10110.
// UDP delivers nothing to a port nobody listens on; the kernel reports that (ICMP port unreachable) as
// ECONNREFUSED on a later send: such datagrams are counted (refused()), the first is reported on standard
// error, and the run goes on. Any other send error (no route, a full buffer that stays full) is an IoError
// naming the address (exit 4), as a file's write error is.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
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

inline constexpr std::string_view kUdpScheme = "udp://";

/// Whether an --nmea target names a UDP sink (udp://...).
inline bool is_udp(std::string_view target) { return target.substr(0, kUdpScheme.size()) == kUdpScheme; }

/// The IPv4 address and port of udp://A.B.C.D:PORT. @throws InvalidParameter("nmea", ..., the target as typed).
inline sockaddr_in parse_udp(const std::string& target) {
  const auto bad = [&] {
    return InvalidParameter("nmea", "udp://A.B.C.D:PORT with an IPv4 address and a port in 1..65535",
                            "'" + target + "'");
  };
  if (!is_udp(target)) throw bad();
  const std::string rest = target.substr(kUdpScheme.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) throw bad();
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) throw bad();
  const long p = std::stol(port);
  if (p < 1 || p > 65535) throw bad();
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(p));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) throw bad();  // dotted quad only
  return a;
}

/// One datagram per sentence to a UDP address (file comment: refused datagrams are counted, other errors thrown).
class UdpSink {
 public:
  /// @throws InvalidParameter for a malformed address; IoError when no socket can be made.
  explicit UdpSink(const std::string& target) : target_(target), address_(parse_udp(target)) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw IoError(target_, "opening a UDP socket to", errno);
    // connected, so the kernel reports an unreachable port on this socket (ECONNREFUSED) instead of dropping it
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address_), sizeof address_) != 0) {
      const int err = errno;
      ::close(fd_);
      fd_ = -1;
      throw IoError(target_, "connecting a UDP socket to", err);
    }
  }
  UdpSink(const UdpSink&) = delete;
  UdpSink& operator=(const UdpSink&) = delete;
  ~UdpSink() {
    if (fd_ >= 0) ::close(fd_);
  }
  /// @throws IoError naming the address for a send error other than a refused datagram.
  void send(std::string_view sentence) {
    ssize_t n;
    do {
      n = ::send(fd_, sentence.data(), sentence.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n == static_cast<ssize_t>(sentence.size())) {
      ++sent_;
      return;
    }
    const int err = n < 0 ? errno : EMSGSIZE;
    if (err == ECONNREFUSED) {
      if (refused_++ == 0)
        std::cerr << "gyro: NMEA datagrams to " << target_ << " are refused (nobody listens there); counting them\n";
      return;
    }
    throw IoError(target_, "sending a datagram to", err);
  }
  long sent() const { return sent_; }
  long refused() const { return refused_; }

 private:
  std::string target_;
  sockaddr_in address_;
  int fd_ = -1;
  long sent_ = 0, refused_ = 0;
};

/// Sentences to a file or standard output ("-"), through the CLI's output layer (cli/output.hpp: opened at the
/// first block, whole sentences only, flushed at least once a second, every write and close checked: IoError),
/// or to a UDP address (udp://A.B.C.D:PORT, UdpSink). A file's path is checked before the run by the caller
/// (validate_outputs); a UDP address when the writer is made.
class Writer {
 public:
  explicit Writer(const std::string& target) {
    if (is_udp(target))
      udp_ = std::make_unique<UdpSink>(target);
    else
      file_ = std::make_unique<RecordFile>(target);
  }
  void write(const std::string& sentence) {
    if (udp_)
      udp_->send(sentence);
    else
      file_->append(sentence);
  }
  /// Writes the buffered sentences. @throws IoError naming the file.
  void flush() {
    if (file_) file_->flush();
  }
  /// Writes the buffered sentences and closes the file, both checked. @throws IoError naming the file.
  void close() {
    if (file_) file_->close();
  }
  /// Sentences written to the file, or datagrams sent (not refused) to the UDP address.
  long sentences() const { return udp_ ? udp_->sent() : file_->records(); }
  bool udp() const { return udp_ != nullptr; }
  /// Datagrams the UDP address refused (0 for a file).
  long refused() const { return udp_ ? udp_->refused() : 0; }

 private:
  std::unique_ptr<RecordFile> file_;
  std::unique_ptr<UdpSink> udp_;
};

}  // namespace gyro::cli::nmea
