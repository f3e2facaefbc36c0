#pragma once
// `--config FILE`: options from a TOML file, parsed by toml++ (full TOML 1.0: comments, basic and
// literal strings, escapes, `1_000`, hex/octal/binary integers, floats incl. inf/nan, a UTF-8 BOM,
// CRLF line endings). The top-level keys are the subcommand's long option names without `--`:
//
//   P = 1.3
//   beta0 = 0.1      # rad
//   driver = 'dop853'
//   series = true    # a flag: true gives --series, false --series=false
//
// Strings pass on as they are; numbers as typed where CLI11 reads the text the same way (e.g. `2e6`,
// `1.30`), otherwise as the exact value (integers in decimal, floats shortest round-trip), so the
// subcommand's own validation sees the same number and names it. Errors name the file, and the
// line where there is one: a missing or unreadable file, a TOML syntax error (file:line:column and
// toml++'s description), a key given twice, a key that is not an option, a table, an array or a
// date/time (none maps to an option), a non-boolean for a flag. Values from the file come before
// the command line, so the command line wins.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace gyro::cli {

/// Reads `path` and returns the equivalent arguments ("--key=value", "--flag", ...) for subcommand
/// `sub`, in the order of the file.
/// @throws gyro::InvalidParameter naming `config`, the file and the line.
std::vector<std::string> config_arguments(const std::string& path, const CLI::App& sub);
/// The same for a document already read; `path` names it in the messages (the fuzz target's entry).
std::vector<std::string> config_arguments_from_text(std::string text, const std::string& path, const CLI::App& sub);

/// Splits `--config FILE` / `--config=FILE` out of args (after the subcommand name) and splices the
/// files' arguments (several --config: in their order) in front of the remaining ones.
std::vector<std::string> expand_config(std::vector<std::string> args, const CLI::App& sub);

}  // namespace gyro::cli
