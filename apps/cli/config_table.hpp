#pragma once
// The options of a TOML table as arguments of a subcommand: the one reading of `--config` files (cli/config.hpp)
// and of the tables of options in other TOML files (a sweep spec's [fixed], docs/sweep.md).

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <toml++/toml.h>
#include <vector>

namespace gyro::cli {

/// A TOML file: its text (without a UTF-8 BOM) and its table.
struct TomlFile {
  std::string text;
  toml::table table;
};
/// Reads and parses `path`. @throws gyro::InvalidParameter naming `field` and the file (file:line:column and
/// toml++'s description for a syntax error).
TomlFile read_toml_file(const std::string& path, const std::string& field = "config");
/// Parses a document already read (`path` names it in the messages). @throws as read_toml_file.
TomlFile parse_toml_text(std::string text, const std::string& path, const std::string& field = "config");

/// The table's entries in the order of the file (a toml::table iterates in key order).
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& table);

/// The arguments ("--key=value", "--flag", ...) of the options in `table`, in the order of the file, for
/// subcommand `sub`; `document` is the file's text (values are passed on as typed), `path` its name for messages.
/// @throws gyro::InvalidParameter naming `field`, the file and the line.
std::vector<std::string> table_arguments(const toml::table& table, std::string_view document, const std::string& path,
                                         const CLI::App& sub, const std::string& field = "config");

}  // namespace gyro::cli
