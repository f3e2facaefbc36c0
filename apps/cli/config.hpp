#pragma once
// `--config FILE`: options from a TOML file whose keys are the option names (without --).
// Accepted: `key = value` lines (numbers, true/false, "strings"), comments (#) and blank lines.
// Anything else — tables, arrays, a missing value, an unknown key, an unreadable file — is an error
// that names the file and the line. Values from the file come before the command line, so the
// command line wins.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace gyro::cli {

/// Reads `path` and returns the equivalent arguments ("--key", "value", ...) for subcommand `sub`.
/// @throws gyro::InvalidParameter naming `config`, the file and the line.
std::vector<std::string> config_arguments(const std::string& path, const CLI::App& sub);

/// Splits `--config FILE` / `--config=FILE` out of args (after the subcommand name) and splices the
/// file's arguments in front of the remaining ones.
std::vector<std::string> expand_config(std::vector<std::string> args, const CLI::App& sub);

}  // namespace gyro::cli
