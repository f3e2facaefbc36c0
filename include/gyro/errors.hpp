#pragma once
/// @file
/// The two exception types gyro throws: bad input and solver failure.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gyro {

/// A parameter, option or input value is outside its valid range.
/// The message names the offending field, the expected range and the value received.
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string_view field, std::string_view expected, std::string_view got)
      : std::invalid_argument(std::string(field) + ": expected " + std::string(expected) + ", got " + std::string(got)),
        field_(field) {}
  /// The name of the offending field (e.g. "beta0", "rtol").
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// A numerical solver failed. The message names the call, the flag and the time reached.
class SolverError : public std::runtime_error {
 public:
  SolverError(std::string call, std::string flag, double t, std::string detail = {})
      : std::runtime_error(compose(call, flag, t, detail)), call_(std::move(call)), flag_(std::move(flag)), t_(t) {}
  const std::string& call() const noexcept { return call_; }
  const std::string& flag() const noexcept { return flag_; }
  /// The independent variable reached when the failure happened.
  double time() const noexcept { return t_; }

 private:
  static std::string compose(const std::string& call, const std::string& flag, double t, const std::string& detail) {
    std::ostringstream os;
    os.precision(17);
    os << call << " failed with " << flag << " at t = " << t;
    if (!detail.empty()) os << ": " << detail;
    return os.str();
  }
  std::string call_, flag_;
  double t_;
};

namespace detail {

template <class T>
std::string format_value(const T& v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// Throws InvalidParameter unless v is finite.
template <class T>
void require_finite(std::string_view field, const T& v) {
  if (!std::isfinite(static_cast<long double>(v))) throw InvalidParameter(field, "a finite value", format_value(v));
}

/// Throws InvalidParameter unless v is finite and > 0.
template <class T>
void require_positive(std::string_view field, const T& v) {
  if (!(std::isfinite(static_cast<long double>(v)) && v > T(0)))
    throw InvalidParameter(field, "a finite value > 0", format_value(v));
}

/// Throws InvalidParameter unless v is finite and >= 0.
template <class T>
void require_non_negative(std::string_view field, const T& v) {
  if (!(std::isfinite(static_cast<long double>(v)) && v >= T(0)))
    throw InvalidParameter(field, "a finite value >= 0", format_value(v));
}

}  // namespace detail
}  // namespace gyro
