#pragma once
// A sweep spec (`gyro sweep --spec FILE.toml`, docs/sweep.md): one subcommand, its fixed options, grid axes and
// Monte Carlo variables, and the results each point keeps.
//
//   command = "gyrocompass"
//   keep = ["abs_lambda_max", "stable"]
//   [fixed]                    # the subcommand's config keys (cli/config.hpp), read the same way
//   g = 1.0
//   [grid]                     # LO:HI:N (both ends), LO:HI:N:log, or an explicit list
//   omega = "0.25:1.8:78"
//   mu = [0, 0.1, 0.2]
//   [monte_carlo]
//   samples = 100
//   seed = 1
//   delta = "normal:2e-4:5e-5" # uniform:LO:HI, normal:MEAN:SD, log-uniform:LO:HI
//
// Point i of P = (grid points) x samples: grid cell g = i / samples (the first axis varies fastest), sample
// s = i % samples. Its inputs are a pure function of (spec, i): the grid values by index, the random draws from
// a counter-based generator keyed by (seed, i, variable), so no point depends on how the points are distributed.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/command.hpp"

namespace gyro::cli {

struct SweepAxis {
  std::string key;                  ///< the option, without --
  std::vector<std::string> values;  ///< as passed to the option
};

struct SweepRandom {
  enum class Law { uniform, normal, log_uniform };
  std::string key;
  Law law = Law::uniform;
  double a = 0, b = 1;  ///< LO, HI (uniform, log-uniform) or MEAN, SD (normal)
};

class SweepSpec {
 public:
  /// Reads and checks the spec at `path` against the registered subcommands.
  /// @throws InvalidParameter naming `spec`, the file, the line and the key.
  static SweepSpec load(const std::string& path);

  const std::string& command() const { return command_; }
  const std::vector<std::string>& keep() const { return keep_; }
  long points() const { return points_; }
  /// The input columns: the grid axes, then the Monte Carlo variables, in the order of the file.
  std::vector<std::string> input_names() const;
  /// Point i's inputs, as passed to their options.
  std::vector<std::string> inputs(long i) const;
  /// Point i's arguments for the subcommand: the fixed options, then the inputs.
  std::vector<std::string> arguments(long i) const;
  /// Identifies the spec's points and results (a hash of their canonical description and the gyro version):
  /// part files and resumed outputs must carry the same.
  const std::string& digest() const { return digest_; }
  /// The first line of every CSV of this spec (whole, merged, part): "# gyro sweep <digest> <command> <P> points".
  std::string banner() const;
  /// The subcommand's registry entry.
  const Command& subcommand() const { return *sub_; }

 private:
  std::string command_;
  const Command* sub_ = nullptr;
  std::vector<std::string> fixed_, keep_;
  std::vector<SweepAxis> grid_;
  std::vector<SweepRandom> random_;
  long samples_ = 1, cells_ = 1, points_ = 1;
  std::uint64_t seed_ = 0;
  std::string digest_;
};

/// A uniform draw in (0, 1) from the counter-based generator: SplitMix64 (Steele, Lea & Flood 2014) finalisers
/// chained over the key (seed, point, variable, draw), 53 bits.
double counter_uniform(std::uint64_t seed, std::uint64_t point, std::uint64_t variable, std::uint64_t draw);

}  // namespace gyro::cli
