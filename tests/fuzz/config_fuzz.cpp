// libFuzzer target: `--config FILE`, the TOML reader (cli/config.cpp) and CLI11's parse of what it returns.
// The first byte picks the subcommand; the rest is the file. Every rejection must be gyro's InvalidParameter
// or CLI11's ParseError: any other exception, a crash, a hang or a sanitizer report is a finding.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/config.hpp"
#include "fuzz_support.hpp"
#include "gyro/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;  // not added to the corpus
  CLI::App& sub = gyro::fuzz::subcommands().pick(data[0]);
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::vector<std::string> args;
  try {
    args = gyro::cli::config_arguments_from_text(text, "fuzz.toml", sub);
  } catch (const gyro::InvalidParameter&) {
    return 0;
  }
  // what main does next: CLI11 parses the arguments (in reverse: CLI11 takes them from the back)
  std::vector<std::string> rev(args.rbegin(), args.rend());
  try {
    sub.clear();
    sub.parse(rev);
  } catch (const CLI::ParseError&) {
  }
  return 0;
}
