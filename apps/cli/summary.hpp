#pragma once
// The one-screen summary printed at the end of a run, also written as JSON (`--summary FILE`).

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gyro/errors.hpp"

namespace gyro::cli {

class Summary {
 public:
  using Value = std::variant<double, long, std::string>;
  void add(std::string key, double v) { items_.emplace_back(std::move(key), v); }
  void add(std::string key, long v) { items_.emplace_back(std::move(key), v); }
  void add(std::string key, int v) { items_.emplace_back(std::move(key), static_cast<long>(v)); }
  void add(std::string key, std::string v) { items_.emplace_back(std::move(key), std::move(v)); }
  void add(std::string key, const char* v) { items_.emplace_back(std::move(key), std::string(v)); }

  /// Aligned "key  value" lines.
  void print(std::ostream& os) const {
    std::size_t w = 0;
    for (const auto& [k, v] : items_) w = std::max(w, k.size());
    for (const auto& [k, v] : items_) {
      os << "  " << std::left << std::setw(static_cast<int>(w)) << k << "  ";
      std::visit([&](const auto& x) { print_value(os, x); }, v);
      os << '\n';
    }
  }
  /// A flat JSON object; non-finite numbers become null.
  std::string json() const {
    std::ostringstream os;
    os << "{";
    for (std::size_t i = 0; i < items_.size(); ++i) {
      os << (i ? ",\n  " : "\n  ") << quote(items_[i].first) << ": ";
      std::visit(
          [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, std::string>) {
              os << quote(x);
            } else if constexpr (std::is_same_v<T, double>) {
              if (std::isfinite(x))
                os << std::setprecision(std::numeric_limits<double>::max_digits10) << x;
              else
                os << "null";
            } else {
              os << x;
            }
          },
          items_[i].second);
    }
    os << "\n}\n";
    return os.str();
  }
  void write_json(const std::string& path) const {
    std::ofstream f(path);
    if (!f) throw InvalidParameter("summary", "a writable file", "'" + path + "'");
    f << json();
  }

 private:
  static void print_value(std::ostream& os, double x) { os << std::setprecision(10) << x; }
  static void print_value(std::ostream& os, long x) { os << x; }
  static void print_value(std::ostream& os, const std::string& x) { os << x; }
  static std::string quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        out += buf;
      } else {
        out += c;
      }
    }
    return out + "\"";
  }
  std::vector<std::pair<std::string, Value>> items_;
};

}  // namespace gyro::cli
