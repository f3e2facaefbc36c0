#pragma once
// The checks between parsing a subcommand's options and its run, the same for a run from main and for each
// point of a sweep (cli/run_context.hpp).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "cli/output.hpp"
#include "cli/summary.hpp"
#include "gyro/errors.hpp"

namespace gyro::cli {

/// After parsing, before the run: refuses an option given an empty value (`--beta0 ''`, `--beta0 "$UNSET"`:
/// CLI11 would read 0 or "not given"), records every option's effective value for the JSON summary, checks
/// every output path and their collisions (cli/output.hpp) and removes the previous summary (not under a
/// context that keeps the records: nothing is written then).
/// @throws gyro::InvalidParameter naming the option as typed; gyro::cli::IoError.
inline void prepare_run(CLI::App& sub) {
  auto& inputs = run_inputs();
  inputs.clear();
  std::vector<OutputPath> outputs;
  std::string summary;
  for (const CLI::Option* opt : sub.get_options()) {
    const std::string name = opt->get_name();
    if (name.rfind("--", 0) != 0 || name == "--help") continue;
    const bool flag = opt->get_expected_min() == 0;
    const auto& results = opt->results();
    if (!flag)
      for (const auto& r : results)
        if (r.empty()) throw gyro::InvalidParameter(name.substr(2), "a value (an empty string is none)", "''");
    std::optional<std::string> value;
    if (flag)
      value = opt->count() > 0 ? "true" : "false";
    else if (!results.empty())
      value = results.back();
    else if (!opt->get_default_str().empty())
      value = opt->get_default_str();
    inputs.push_back({name, value});
    if (std::find(kOutputOptions.begin(), kOutputOptions.end(), name) != kOutputOptions.end() && value &&
        !value->empty()) {
      outputs.push_back({name.substr(2), *value});
      if (name == "--summary") summary = *value;
    }
  }
  // a context that keeps the records writes no file: its outputs' paths only name them (cli/run_context.hpp)
  if (const RunContext* c = current_run_context(); c && c->keep_records) return;
  validate_outputs(outputs);
  remove_previous_output(summary);
}

}  // namespace gyro::cli
