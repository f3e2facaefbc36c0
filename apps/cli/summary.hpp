#pragma once
// The one-screen summary printed at the end of a run, also written as JSON (`--summary FILE`): written
// atomically (cli/output.hpp; main removes any previous file at that path before the run), with the gyro
// version and the effective value of every option of the run (run_inputs(), filled by main).
//
// Each item has a display label ("max |lambda|", printed) and a machine key (`abs_lambda_max`: the JSON's key,
// what a sweep spec's `keep` names, docs/sweep.md): the label's key in gyro/summary_key.hpp (which the Python
// package's summary uses too) where only a label is given, or given with add(key, label, value) for an item
// only the CLI reports. Under a capturing run context (a sweep's point) the summary is stored there, keyed by
// machine key, instead of printed.

#include <charconv>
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
#include "cli/run_context.hpp"
#include "gyro/errors.hpp"
#include "gyro/summary_key.hpp"
#include "gyro/version.hpp"

namespace gyro::cli {

/// One option of the run as the JSON summary records it: its name as typed ("--beta0") and its effective
/// value as text (given on the command line or in --config, else its default; nullopt: no default, not given).
struct RunInput {
  std::string option;
  std::optional<std::string> value;
};
/// The run's options (set by prepare_run after parsing, before the run); per thread (a sweep's points).
inline std::vector<RunInput>& run_inputs() {
  thread_local std::vector<RunInput> inputs;
  return inputs;
}

/// The machine key of a display label (gyro/summary_key.hpp: derived, or the library's where that would be ugly).
inline std::string machine_key(const std::string& label) { return gyro::summary_key(label); }

class Summary {
 public:
  using Value = std::variant<double, long, std::string>;
  /// An item labelled `label`, whose machine key is machine_key(label).
  void add(const std::string& label, double v) { push(machine_key(label), label, v); }
  void add(const std::string& label, long v) { push(machine_key(label), label, v); }
  void add(const std::string& label, int v) { push(machine_key(label), label, static_cast<long>(v)); }
  void add(const std::string& label, std::string v) { push(machine_key(label), label, std::move(v)); }
  void add(const std::string& label, const char* v) { push(machine_key(label), label, std::string(v)); }
  /// An item with its machine key (snake_case, the unit in the name: `return_time_T_s`) and its display label.
  void add(std::string key, std::string label, double v) { push(std::move(key), std::move(label), v); }
  void add(std::string key, std::string label, long v) { push(std::move(key), std::move(label), v); }
  void add(std::string key, std::string label, int v) { push(std::move(key), std::move(label), static_cast<long>(v)); }
  void add(std::string key, std::string label, std::string v) { push(std::move(key), std::move(label), std::move(v)); }
  void add(std::string key, std::string label, const char* v) { push(std::move(key), std::move(label), std::string(v)); }

  /// The items as (machine key, value as text): numbers exact (max_digits10, as the CSVs), strings as they are.
  std::vector<std::pair<std::string, std::string>> machine_items() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (std::size_t i = 0; i < items_.size(); ++i)
      out.emplace_back(keys_[i], std::visit([](const auto& x) { return text_of(x); }, items_[i].second));
    return out;
  }

  /// The items as (machine key, value).
  std::vector<std::pair<std::string, Value>> machine_values() const {
    std::vector<std::pair<std::string, Value>> out;
    for (std::size_t i = 0; i < items_.size(); ++i) out.emplace_back(keys_[i], items_[i].second);
    return out;
  }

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
  /// A JSON object: "gyro_version", the summary's items by machine key (non-finite numbers become null),
  /// "labels", an object of each key's display label, and "options", an object of every option's effective
  /// value as text (null: not given, no default).
  std::string json() const {
    std::ostringstream os;
    os << "{\n  \"gyro_version\": " << quote(gyro::kVersion);
    for (std::size_t i = 0; i < items_.size(); ++i) {
      os << ",\n  " << quote(keys_[i]) << ": ";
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
    os << ",\n  \"labels\": {";
    for (std::size_t i = 0; i < items_.size(); ++i)
      os << (i ? ",\n    " : "\n    ") << quote(keys_[i]) << ": " << quote(items_[i].first);
    os << (items_.empty() ? "}" : "\n  }");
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
  void push(std::string key, std::string label, Value v) {
    keys_.push_back(std::move(key));
    items_.emplace_back(std::move(label), std::move(v));
  }
  static std::string text_of(double x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general,
                                 std::numeric_limits<double>::max_digits10);
    return std::string(buf, r.ptr);
  }
  static std::string text_of(long x) { return std::to_string(x); }
  static std::string text_of(const std::string& x) { return x; }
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
  std::vector<std::pair<std::string, Value>> items_;  ///< (display label, value)
  std::vector<std::string> keys_;                       ///< the items' machine keys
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

/// The summary of a run: printed on stderr under "gyro COMMAND summary:" and written as JSON to `json_path` (if
/// not empty); under a capturing run context, stored there instead. @throws IoError when the JSON cannot be written.
inline void report_summary(const std::string& command, const Summary& s, const std::string& json_path) {
  if (RunContext* c = current_run_context()) {
    c->summary = s.machine_items();
    c->summary_values = s.machine_values();
    return;
  }
  std::cerr << "gyro " << command << " summary:\n";
  s.print(std::cerr);
  if (!json_path.empty()) s.write_json(json_path);
}

/// The end of a run: the summary's "status" (completed or interrupted), reported (report_summary). Returns the
/// exit status: 0, or 130 when `stopped`. @throws IoError when the JSON cannot be written.
inline int finish_run(const std::string& command, Summary& s, bool stopped, const std::string& json_path) {
  s.add("status", stopped ? "interrupted" : "completed");
  report_summary(command, s, json_path);
  return stopped ? 130 : 0;
}

}  // namespace gyro::cli
