#pragma once
// The options of a TOML table as arguments of a subcommand: the one reading of `--config` files (cli/config.hpp)
// and of the tables of options in other TOML files (a sweep spec's [fixed], docs/sweep.md).

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

namespace gyro::cli {

/// The arguments ("--key=value", "--flag", ...) of the options in `table`, in the order of the file, for
/// subcommand `sub`; `document` is the file's text (values are passed on as typed), `path` its name for messages.
/// @throws gyro::InvalidParameter naming `field`, the file and the line.
std::vector<std::string> table_arguments(const toml::table& table, std::string_view document, const std::string& path,
                                         const CLI::App& sub, const std::string& field = "config");

}  // namespace gyro::cli
