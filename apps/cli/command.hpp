#pragma once
// Subcommand registry of the `gyro` executable. Each apps/commands/<name>.cpp registers itself:
//
//   static const bool registered = gyro::cli::register_command(
//       {"horizon", "the gyrohorizoncompass on a manoeuvring ship", [](CLI::App& sub) {
//          auto opt = std::make_shared<HorizonCliOptions>();
//          sub.add_option("--latitude-deg", opt->latitude_deg, "...");
//          return [opt]() -> int { ...run...; return 0; };
//        }});
//
// A run function returns the exit status (0 on success). Bad input is reported by throwing
// gyro::InvalidParameter (exit 2, message printed by main), a solver failure by letting
// gyro::SolverError escape (exit 3), an output that cannot be written by gyro::cli::IoError (exit 4), an
// interrupt by returning kExitInterrupted (or letting gyro::cli::Interrupted escape: exit 130).
// `--config FILE` (TOML, keys = option names) is handled by main, and so are the checks before the run:
// an empty value for any option is refused, every output path (--out, --marks, --summary) is
// checked and no two may collide, and a previous --summary file is removed (cli/output.hpp). So a run
// function validates all its options first and writes its outputs (lazily opened) last. A run function reads
// its options and never writes them: `gyro sweep` parses one set-up subcommand again for each point.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace gyro::cli {

using RunFn = std::function<int()>;

struct Command {
  std::string name;
  std::string description;
  std::function<RunFn(CLI::App&)> setup;  ///< adds the options to the subcommand, returns its run function
};

/// Registers a subcommand (called from a static initializer); returns true.
bool register_command(Command command);
/// All registered subcommands, in registration order.
std::vector<Command>& commands();

/// Sets up `app` as the subcommand `command` (its options, --config, a repeated option taking its last value);
/// returns its run function. The one set-up of a subcommand: main's, the sweep's points' and the fuzzers'.
RunFn setup_subcommand(const Command& command, CLI::App& app);

/// Adds every registered subcommand to `app` as `gyro` has them (options, --config, a repeated option taking
/// its last value); returns each with its run function, in registration order.
std::vector<std::pair<CLI::App*, RunFn>> add_subcommands(CLI::App& app);

/// Exit statuses of the gyro executable.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSolverFailure = 3;
inline constexpr int kExitIoError = 4;  ///< an output could not be written or closed (cli/output.hpp)
inline constexpr int kExitInterrupted = 130;

}  // namespace gyro::cli
