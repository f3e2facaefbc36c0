#include "cli/config.hpp"

#include <cctype>
#include <fstream>

#include "gyro/errors.hpp"

namespace gyro::cli {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw InvalidParameter("config", "a TOML file of `option = value` lines",
                         path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

/// Strips a trailing comment outside a string.
std::string strip_comment(const std::string& s) {
  bool in_string = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '"' && (i == 0 || s[i - 1] != '\\')) in_string = !in_string;
    if (s[i] == '#' && !in_string) return s.substr(0, i);
  }
  return s;
}

}  // namespace

std::vector<std::string> config_arguments(const std::string& path, const CLI::App& sub) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot be read");
  std::vector<std::string> args;
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string s = trim(strip_comment(raw));
    if (s.empty()) continue;
    if (s.front() == '[') fail(path, line, "tables are not supported (keys are the option names)");
    const auto eq = s.find('=');
    if (eq == std::string::npos) fail(path, line, "expected `key = value`, got '" + s + "'");
    const std::string key = trim(s.substr(0, eq));
    std::string value = trim(s.substr(eq + 1));
    if (key.empty()) fail(path, line, "missing key");
    for (char c : key)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
        fail(path, line, "malformed key '" + key + "'");
    if (value.empty()) fail(path, line, "missing value for '" + key + "'");
    if (value.front() == '"') {
      if (value.size() < 2 || value.back() != '"') fail(path, line, "unterminated string for '" + key + "'");
      value = value.substr(1, value.size() - 2);
    } else if (value.front() == '[' || value.front() == '{' || value.find('=') != std::string::npos) {
      fail(path, line, "unsupported value '" + value + "' for '" + key + "'");
    }
    const std::string name = "--" + key;
    const CLI::Option* opt = sub.get_option_no_throw(name);
    if (opt == nullptr || name == "--config") fail(path, line, "unknown option '" + key + "'");
    if (opt->get_type_size() == 0) {  // a flag
      if (value == "true")
        args.push_back(name);
      else if (value != "false")
        fail(path, line, "expected true or false for '" + key + "', got '" + value + "'");
      continue;
    }
    args.push_back(name);
    args.push_back(value);
  }
  return args;
}

std::vector<std::string> expand_config(std::vector<std::string> args, const CLI::App& sub) {
  std::vector<std::string> rest, from_file;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--config") {
      if (i + 1 >= args.size()) throw InvalidParameter("config", "a file name after --config", "nothing");
      from_file = config_arguments(args[++i], sub);
    } else if (a.rfind("--config=", 0) == 0) {
      from_file = config_arguments(a.substr(9), sub);
    } else {
      rest.push_back(a);
    }
  }
  from_file.insert(from_file.end(), rest.begin(), rest.end());
  return from_file;
}

}  // namespace gyro::cli
