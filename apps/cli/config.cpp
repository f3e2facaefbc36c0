#include "cli/config.hpp"

#include "cli/config_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <system_error>
#include <toml++/toml.h>
#include <utility>

#include "gyro/errors.hpp"

namespace gyro::cli {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what, const std::string& field = "config") {
  throw InvalidParameter(field, field == "config" ? "a TOML file of `option = value` pairs" : "a TOML file", where + ": " + what);
}

[[noreturn]] void fail(const std::string& path, const toml::source_position& at, const std::string& what,
                       const std::string& field = "config") {
  fail(path + ":" + std::to_string(at.line), what, field);
}

std::string read_file(const std::string& path, const std::string& field) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "cannot be read (a directory)", field);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be read", field);
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) fail(path, "cannot be read", field);
  return text;
}

/// The document split at '\n' (a CRLF line keeps its '\r', which no single-line value spans).
std::vector<std::string_view> split_lines(std::string_view doc) {
  std::vector<std::string_view> lines;
  for (std::size_t b = 0;;) {
    const std::size_t e = doc.find('\n', b);
    lines.push_back(doc.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b));
    if (e == std::string_view::npos) return lines;
    b = e + 1;
  }
}

/// The source text of a one-line value; toml++ counts columns (1-based, end exclusive) in code points.
std::string_view source_text(const std::vector<std::string_view>& lines, const toml::source_region& r) {
  if (r.begin.line == 0 || r.begin.line != r.end.line || r.begin.line > lines.size()) return {};
  const std::string_view line = lines[r.begin.line - 1];
  auto byte_of = [&](std::size_t column) {  // byte offset of the code point at `column`
    std::size_t i = 0;
    for (std::size_t c = 1; c < column && i < line.size(); ++c)
      do ++i;
      while (i < line.size() && (static_cast<unsigned char>(line[i]) & 0xC0) == 0x80);
    return i;
  };
  const std::size_t b = byte_of(r.begin.column), e = byte_of(r.end.column);
  return e > b ? line.substr(b, e - b) : std::string_view{};
}

/// The integer as typed when CLI11 reads that text as the same value (no `_`, `+`, 0x/0o/0b), else in decimal.
std::string integer_text(std::string_view typed, std::int64_t v) {
  std::int64_t p = 0;
  const auto [end, ec] = std::from_chars(typed.data(), typed.data() + typed.size(), p);
  if (ec == std::errc{} && end == typed.data() + typed.size() && p == v) return std::string(typed);
  return std::to_string(v);
}

/// The float as typed when that text reads back as the same double (`2e6`, `1.30`, `nan`), else the
/// shortest text that round-trips (`1_000.5` -> 1000.5), kept a float (`2_000.0` -> 2000.0).
std::string float_text(std::string_view typed, double v) {
  double p = 0;
  const auto [end, ec] = std::from_chars(typed.data(), typed.data() + typed.size(), p);
  if (ec == std::errc{} && end == typed.data() + typed.size() &&
      ((p == v && std::signbit(p) == std::signbit(v)) || (std::isnan(p) && std::isnan(v))))
    return std::string(typed);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_not_of("-0123456789") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

TomlFile read_toml_file(const std::string& path, const std::string& field) {
  return parse_toml_text(read_file(path, field), path, field);
}

TomlFile parse_toml_text(std::string text, const std::string& path, const std::string& field) {
  TomlFile f;
  f.text = std::move(text);
  if (f.text.rfind("\xEF\xBB\xBF", 0) == 0) f.text.erase(0, 3);  // toml++ skips it too; columns stay in step
  try {
    f.table = toml::parse(f.text, std::string(path));
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    fail(path + ":" + std::to_string(at.line) + ":" + std::to_string(at.column), std::string(e.description()), field);
  }
  return f;
}

std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& table) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (const auto& [key, node] : table) entries.emplace_back(&key, &node);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto &pa = a.first->source().begin, &pb = b.first->source().begin;
    return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
  });
  return entries;
}

std::vector<std::string> config_arguments(const std::string& path, const CLI::App& sub) {
  const TomlFile f = read_toml_file(path);
  return table_arguments(f.table, f.text, path, sub);
}

std::vector<std::string> config_arguments_from_text(std::string text, const std::string& path, const CLI::App& sub) {
  const TomlFile f = parse_toml_text(std::move(text), path);
  return table_arguments(f.table, f.text, path, sub);
}

std::vector<std::string> table_arguments(const toml::table& table, std::string_view text, const std::string& path,
                                         const CLI::App& sub, const std::string& field) {
  const std::vector<std::string_view> lines = split_lines(text);
  const auto fail = [&](const std::string& p, const toml::source_position& at, const std::string& what) {
    cli::fail(p, at, what, field);
  };
  const auto entries = in_file_order(table);

  std::vector<std::string> args;
  for (const auto& [key_ptr, node_ptr] : entries) {
    const std::string key(key_ptr->str());
    const toml::node& node = *node_ptr;
    const toml::source_position& at = key_ptr->source().begin;
    if (node.is_table())
      fail(path, at, "table '" + key + "' does not map to an option (the keys are the option names, no tables)");
    const std::string name = "--" + key;
    const CLI::Option* opt = sub.get_option_no_throw(name);
    if (opt == nullptr) fail(path, at, "unknown option '" + key + "'");
    if (name == "--config" || opt == sub.get_help_ptr())
      fail(path, at, "option '" + key + "' cannot be set from a config file");
    if (node.is_array()) fail(path, at, "array for '" + key + "' does not map to an option (it takes one value)");
    if (node.is_date() || node.is_time() || node.is_date_time())
      fail(path, at, "date/time for '" + key + "' does not map to an option");

    if (opt->get_expected_max() == 0) {  // a flag (add_flag: no value): true -> --key, false -> --key=false
      const auto b = node.value_exact<bool>();
      if (!b) {
        const std::string_view typed = source_text(lines, node.source());
        std::ostringstream got;
        if (typed.empty())
          got << "a " << node.type();  // e.g. a multi-line string
        else
          got << typed;
        fail(path, at, "expected true or false for '" + key + "', got " + got.str());
      }
      args.push_back(*b ? name : name + "=false");
      continue;
    }
    std::string value;
    if (const auto* s = node.as_string())
      value = s->get();
    else if (const auto* i = node.as_integer())
      value = integer_text(source_text(lines, node.source()), i->get());
    else if (const auto* d = node.as_floating_point())
      value = float_text(source_text(lines, node.source()), d->get());
    else if (const auto* bo = node.as_boolean())
      value = bo->get() ? "true" : "false";  // CLI11 decides whether the option takes it
    // --key=value: a value that starts with '-' stays a value
    args.push_back(name + "=" + value);
  }
  return args;
}

std::vector<std::string> expand_config(std::vector<std::string> args, const CLI::App& sub) {
  std::vector<std::string> rest, from_files;
  auto add_file = [&](const std::string& file) {
    std::vector<std::string> a = config_arguments(file, sub);
    from_files.insert(from_files.end(), a.begin(), a.end());
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--config") {
      if (i + 1 >= args.size()) throw InvalidParameter("config", "a file name after --config", "nothing");
      add_file(args[++i]);
    } else if (a.rfind("--config=", 0) == 0) {
      add_file(a.substr(9));
    } else {
      rest.push_back(a);
    }
  }
  from_files.insert(from_files.end(), rest.begin(), rest.end());
  return from_files;
}

}  // namespace gyro::cli
