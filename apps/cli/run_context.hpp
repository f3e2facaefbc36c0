#pragma once
// The context of one subcommand run. A run from main has none: its outputs go to their files and its summary to
// stderr (and --summary). `gyro sweep` runs many points in one process, several at once on its threads, each
// under a capturing context set on its own thread: the run writes no file (the output layer discards every
// record, keeping the header and the last row of the main output, "-"), prints no summary (finish_run and
// report_summary store its items here) and its options (run_inputs()) are per thread. So a point is the same
// parse, the same validation and the same arithmetic as the single run of its options, by construction.

#include <string>
#include <utility>
#include <vector>

namespace gyro::cli {

struct RunContext {
  /// The main output's header (its column names, a CSV line) and its last record, as the run formatted them.
  std::string header, last_record;
  /// The summary's items: machine key and value as text (numbers exact: max_digits10).
  std::vector<std::pair<std::string, std::string>> summary;
};

/// The capturing context of the run on this thread (nullptr: a plain run).
inline RunContext*& current_run_context() {
  thread_local RunContext* context = nullptr;
  return context;
}

/// Sets `context` as this thread's run context for its lifetime.
class CapturedRun {
 public:
  explicit CapturedRun(RunContext& context) : previous_(current_run_context()) { current_run_context() = &context; }
  ~CapturedRun() { current_run_context() = previous_; }
  CapturedRun(const CapturedRun&) = delete;
  CapturedRun& operator=(const CapturedRun&) = delete;

 private:
  RunContext* previous_;
};

}  // namespace gyro::cli
