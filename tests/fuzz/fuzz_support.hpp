#pragma once
// Shared by the libFuzzer targets: the subcommands of `gyro` as main builds them, one chosen by an input byte.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <utility>
#include <vector>

#include "cli/command.hpp"

namespace gyro::fuzz {

/// Every registered subcommand, set up once, as `gyro` does before parsing (cli/command.hpp).
struct Subcommands {
  CLI::App app{"gyro"};
  std::vector<std::pair<CLI::App*, gyro::cli::RunFn>> runs = gyro::cli::add_subcommands(app);
  /// The subcommand selected by `byte` (all of them reachable).
  CLI::App& pick(std::uint8_t byte) const { return *runs[byte % runs.size()].first; }
};

inline Subcommands& subcommands() {
  static Subcommands s;
  return s;
}

}  // namespace gyro::fuzz
