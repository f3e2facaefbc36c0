#pragma once
// The context of one subcommand run. A run from main has none: its outputs go to their files and its summary to
// stderr (and --summary). A capturing context, set on the run's thread, makes the run write no file: the output
// layer keeps the header and the last row of the main output ("-") here, and every record of every output too
// when keep_records is set; finish_run and report_summary store the summary's items here instead of printing
// them; the run's options (run_inputs()) are per thread. Its users: `gyro sweep` runs many points in one
// process, several at once on its threads, each under a context of its own that keeps only the last row (a point
// must not hold every row: a sweep's memory); the Python package runs one command under a context that keeps
// every record, as the doubles the command produced (so its arrays equal the CLI's CSV by construction). Either
// way a captured run is the same parse, validation and arithmetic as the single run of its options.
//
// A captured run also stops on its own signal: stop, set from any thread, is polled with the interrupt flag
// (cli/run_control.hpp), and reaches the run's worker threads (its Floquet grid) and a sweep's points (parent)
// but no other run of the process.

#include <atomic>
#include <map>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace gyro::cli {

/// Every record of one output of a captured run (keep_records).
struct CapturedOutput {
  /// A CSV's columns (cli/csv.hpp), and its rows row-major: the doubles the command passed, before formatting,
  /// and the text fields of its last `text_columns` columns (a grid point's status and message).
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t text_columns = 0;
  std::vector<std::string> fields;
  /// Any other record file's text (cli/output.hpp RecordFile: NMEA sentences, a sweep's rows): preamble and records.
  std::string text;
};

struct RunContext {
  /// The main output's header (its column names, a CSV line) and its last record, as the run formatted them.
  std::string header, last_record;
  /// The summary's items: machine key and value as text (numbers exact: max_digits10).
  std::vector<std::pair<std::string, std::string>> summary;
  /// The summary's items: machine key and typed value (cli/summary.hpp Summary::Value).
  std::vector<std::pair<std::string, std::variant<double, long, std::string>>> summary_values;
  /// Keep every record of every output in `outputs`, by the output's path as the run was given it ("-": the main
  /// output). The outputs' paths are then only names: main checks none (nothing is written).
  bool keep_records = false;
  std::map<std::string, CapturedOutput> outputs;
  /// Set to stop the run at its next poll (the Python package's Ctrl-C); a context whose parent is stopped is too.
  std::atomic<bool> stop{false};
  const RunContext* parent = nullptr;
  bool stop_requested() const {
    for (const RunContext* c = this; c; c = c->parent)
      if (c->stop.load(std::memory_order_relaxed)) return true;
    return false;
  }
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
