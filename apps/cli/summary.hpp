#pragma once
// The one-screen summary printed at the end of a run, also written as JSON (`--summary FILE`): written
// atomically (cli/output.hpp; main removes any previous file at that path before the run), with the gyro
// version and the effective value of every option of the run (run_inputs(), filled by main).

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <optional>

#include "cli/output.hpp"
#include "gyro/errors.hpp"
#include "gyro/version.hpp"

namespace gyro::cli {

/// One option of the run as the JSON summary records it: its name as typed ("--beta0") and its effective
/// value as text (given on the command line or in --config, else its default; nullopt: no default, not given).
struct RunInput {
  std::string option;
  std::optional<std::string> value;
};
/// The run's options (set by main after parsing, before the run).
inline std::vector<RunInput>& run_inputs() {
  static std::vector<RunInput> inputs;
  return inputs;
}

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
  /// A JSON object: "gyro_version", the summary's items (non-finite numbers become null) and "options", an
  /// object of every option's effective value as text (null: not given, no default).
  std::string json() const {
    std::ostringstream os;
    os << "{\n  \"gyro_version\": " << quote(gyro::kVersion);
    for (std::size_t i = 0; i < items_.size(); ++i) {
      os << ",\n  " << quote(items_[i].first) << ": ";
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
    os << ",\n  \"options\": {";
    const auto& in = run_inputs();
    for (std::size_t i = 0; i < in.size(); ++i)
      os << (i ? ",\n    " : "\n    ") << quote(in[i].option) << ": " << (in[i].value ? quote(*in[i].value) : "null");
    os << (in.empty() ? "}" : "\n  }") << "\n}\n";
    return os.str();
  }
  /// Writes json() to `path` atomically (temporary file + rename; "-": standard output).
  /// @throws IoError naming the path and the errno text.
  void write_json(const std::string& path) const { write_file_atomically(path, json()); }
  /// The value of `key`, if added as a string (the run's "status").
  std::optional<std::string> text(const std::string& key) const {
    for (const auto& [k, v] : items_)
      if (k == key && std::holds_alternative<std::string>(v)) return std::get<std::string>(v);
    return std::nullopt;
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

/// A tolerance option: finite, in (0, 1) (with lowest_exclusive false: in [0, 1), an absolute tolerance may be 0).
/// @throws InvalidParameter naming the option as typed.
inline void require_tolerance(const std::string& option, double v, bool lowest_exclusive = true) {
  if (lowest_exclusive)
    gyro::detail::require_positive(option, v);
  else
    gyro::detail::require_non_negative(option, v);
  if (!(v < 1)) throw InvalidParameter(option, "a tolerance < 1", gyro::detail::format_value(v));
}

/// The end of a run: the summary's "status" (completed or interrupted), printed on stderr under
/// "gyro COMMAND summary:", written as JSON to `json_path` (if not empty). Returns the exit status: 0, or 130
/// when `stopped`. @throws IoError when the JSON cannot be written.
inline int finish_run(const std::string& command, Summary& s, bool stopped, const std::string& json_path) {
  s.add("status", stopped ? "interrupted" : "completed");
  std::cerr << "gyro " << command << " summary:\n";
  s.print(std::cerr);
  if (!json_path.empty()) s.write_json(json_path);
  return stopped ? 130 : 0;
}

}  // namespace gyro::cli
