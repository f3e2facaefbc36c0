// libFuzzer target: the command line of one subcommand, parsed and run as main runs it. The first byte picks the
// subcommand (cardan, gyrocompass, fluid-top, horizon, sweep: the registry, cli/command.hpp); the rest, split at line ends,
// is its argument vector (tests/fuzz/cli_args.dict holds the option names and telling values). The arguments go
// through --config expansion, CLI11's parse, prepare_run and the run function, under a capturing run context
// (cli/run_context.hpp: no row or summary reaches a file). Expected refusals are gyro's InvalidParameter,
// CLI11's ParseError, SolverError, IoError and Interrupted; any other exception, a crash, a hang (libFuzzer's
// -timeout), a leak or a sanitizer report is a finding.
//
// What the harness changes, and why (the product's behaviour is never changed for the fuzzer):
// - Every path an option names is replaced before the parse: outputs by "-" (--out, captured) or /dev/null
//   (prepare_run unlinks a regular --summary file, and a few writers bypass the run context: a sweep's merged
//   file, a checkpoint), inputs by small valid files the harness writes at start (an empty --config, a sweep spec,
//   a trajectory, a helm schedule, an azimuth record, a sweep part). Their readers have fuzz targets of their own;
//   here they only let a run reach its numerics. An input whose paths still differ after the parse is skipped.
// - The run is bounded in time, not in its options: a watchdog raises SIGHUP 2 ms after the run starts, so every
//   run that gets that far also goes through the interrupt path (its "interrupted" summary, exit 130), and one that
//   does not stop within libFuzzer's -timeout is reported as a hang. Clamping --t-end, grid sizes and the like
//   instead would miss the options that make one step stall (--omega 1e-300) and would need one rule per option.
// - --threads above 2 becomes 2: starting up to 256 threads (kMaxThreads) per input would cost more than the run;
//   a value beyond the bound passes unchanged, so its refusal is still fuzzed.

#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <streambuf>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.hpp"
#include "cli/config.hpp"
#include "cli/output.hpp"
#include "cli/prepare_run.hpp"
#include "cli/run_context.hpp"
#include "cli/run_control.hpp"
#include "gyro/errors.hpp"

namespace {

using namespace gyro::cli;

/// The files the path options are given instead of the fuzzer's text, written once into a temporary directory.
struct Fixtures {
  std::string dir;
  std::map<std::string, std::string> by_option;  ///< option as typed -> the path it gets
  std::string part;                              ///< a `gyro sweep merge` part
  std::set<std::string> allowed;                 ///< every path a run may see

  Fixtures() {
    char tmpl[] = "/tmp/gyro-fuzz-cli-XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) std::abort();
    dir = tmpl;
    const auto file = [&](const std::string& name, const std::string& text) {
      const std::string path = dir + "/" + name;
      write_file_atomically(path, text);
      allowed.insert(path);
      return path;
    };
    std::string record = "t,azimuth_error\n";  // a pulsation of period 5000 s sampled each minute for 2 days
    for (int i = 0; i <= 2880; ++i) {
      char row[64];
      std::snprintf(row, sizeof row, "%d,%.17g\n", 60 * i, 1e-4 * std::sin(2 * std::numbers::pi * 60 * i / 5000.0));
      record += row;
    }
    by_option = {
        {"--config", file("config.toml", "")},
        {"--spec", file("spec.toml",
                        "command = \"fluid-top\"\nkeep = [\"discriminant\"]\n[grid]\nomega = \"1:3:3\"\n")},
        {"--trajectory", file("track.csv", "t,lat_deg,lon_deg\n0,60,30\n600,60.01,30\n1200,60.02,30.01\n")},
        {"--helm", file("helm.csv", "t,speed,course_deg\n0,5,0\n600,8,45\n")},
        {"--estimate-delta", file("record.csv", record)},
        {"--resume", dir + "/no-checkpoint"},  // cardan's and horizon's checkpoint to resume: none
        {"--out", "-"},
        {"--marks", "/dev/null"},
        {"--summary", "/dev/null"},
        {"--nmea", "/dev/null"},
        {"--checkpoint", "/dev/null"},
    };
    part = file("part.csv", "# gyro sweep 0000000000000000 fluid-top 3 points\nindex,omega,discriminant,status,"
                            "message\n0,1,1,ok,\n");
    allowed.insert({dir + "/no-checkpoint", "-", "/dev/null"});
  }
  ~Fixtures() {
    for (const auto& p : allowed)
      if (p.rfind(dir, 0) == 0) ::unlink(p.c_str());
    ::rmdir(dir.c_str());
  }
};

Fixtures& fixtures() {
  static Fixtures f;
  return f;
}

/// The arguments of one input with every path replaced (see the file comment) and --threads clamped.
std::vector<std::string> sanitized(std::vector<std::string> args, const CLI::App& sub) {
  const auto& fx = fixtures().by_option;
  const auto takes_value = [&](const std::string& name) {
    const CLI::Option* opt = sub.get_option_no_throw(name);
    return opt != nullptr && opt->get_expected_min() > 0;
  };
  bool merge = false;
  const auto safe_value = [&](const std::string& name, const std::string& value) -> std::string {
    if (merge && name == "--out") return "/dev/null";  // the merged file is written whatever the context
    if (name == "--threads") {
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      return !value.empty() && *end == '\0' && n > 2 && n <= static_cast<long>(kMaxThreads) ? "2" : value;
    }
    const auto it = fx.find(name);
    return it == fx.end() ? value : it->second;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string& a = args[i];
    if (sub.get_name() == "sweep" && a == "merge") {
      merge = true;
      continue;
    }
    if (a.rfind("--", 0) == 0) {
      const std::size_t eq = a.find('=');
      if (eq != std::string::npos) {
        a = a.substr(0, eq + 1) + safe_value(a.substr(0, eq), a.substr(eq + 1));
      } else if ((takes_value(a) || (merge && a == "--out")) && i + 1 < args.size() &&
                 args[i + 1].rfind("--", 0) != 0) {
        args[i + 1] = safe_value(a, args[i + 1]);
        ++i;
      }
    } else if (merge) {
      a = fixtures().part;  // a positional of merge: a part file
    }
  }
  return args;
}

/// True when every path option and positional of `app` (and its subcommands) holds a fixture path.
bool only_fixture_paths(const CLI::App& app) {
  const auto& fx = fixtures();
  for (const CLI::Option* opt : app.get_options()) {
    const std::string name = opt->get_name();
    const bool path = fx.by_option.count(name) > 0 || opt->get_lnames().empty();
    if (!path || opt->get_expected_min() == 0) continue;
    for (const auto& r : opt->results())
      if (!fx.allowed.count(r)) return false;
  }
  for (const CLI::App* s : app.get_subcommands())
    if (!only_fixture_paths(*s)) return false;
  return true;
}

/// Raises SIGHUP (the run's interrupt: cli/run_control.hpp) once a run has gone on for kBudget.
class Watchdog {
 public:
  static constexpr auto kBudget = std::chrono::milliseconds(2);
  Watchdog() : thread_([this] { loop(); }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(m_);
      quit_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void arm() {
    {
      std::lock_guard lock(m_);
      deadline_ = std::chrono::steady_clock::now() + kBudget;
      armed_ = true;
    }
    cv_.notify_all();
  }
  /// Disarms it; once this returns no SIGHUP of this run is still to come, so the flag can be lowered.
  void disarm() {
    std::lock_guard lock(m_);
    armed_ = false;
  }

 private:
  void loop() {
    std::unique_lock lock(m_);
    while (!quit_) {
      if (!armed_) {
        cv_.wait(lock);
        continue;
      }
      if (cv_.wait_until(lock, deadline_) == std::cv_status::timeout && armed_ && !quit_) {
        armed_ = false;
        ::raise(SIGHUP);  // the handler runs on this thread before raise returns, under the lock
      }
    }
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::chrono::steady_clock::time_point deadline_;
  bool armed_ = false, quit_ = false;
  std::thread thread_;
};

/// Discards what the runs print on std::cerr (warnings, messages); libFuzzer and the sanitizers use stdio.
struct Null : std::streambuf {
  int overflow(int c) override { return c; }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // main's handlers for SIGHUP only: libFuzzer keeps its own SIGINT, SIGTERM and SIGXFSZ handling
  struct sigaction saved[3] {};
  const int kept[3] = {SIGINT, SIGTERM, SIGXFSZ};
  for (int k = 0; k < 3; ++k) ::sigaction(kept[k], nullptr, &saved[k]);
  install_signal_handlers();
  for (int k = 0; k < 3; ++k) ::sigaction(kept[k], &saved[k], nullptr);
  static Null null;
  std::cerr.rdbuf(&null);
  (void)fixtures();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return -1;  // not added to the corpus
  // a subcommand set up afresh for each input: a parse leaves the options it does not give as the previous
  // parse set them, so a reused one would make an input's run depend on the inputs before it
  const auto& commands = gyro::cli::commands();
  const Command& command = commands[data[0] % commands.size()];
  CLI::App sub{command.description, command.name};
  const RunFn run = setup_subcommand(command, sub);
  std::vector<std::string> args;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  for (std::size_t b = 0; b <= text.size();) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    if (e > b || e < text.size()) args.push_back(text.substr(b, e - b));
    b = e + 1;
  }
  static Watchdog watchdog;
  try {
    // what main does: --config expanded, then CLI11's parse of the reversed vector, prepare_run, the run
    args = expand_config(sanitized(std::move(args), sub), sub);
    args = sanitized(std::move(args), sub);  // what a --config file brought in (an empty file: nothing)
    std::reverse(args.begin(), args.end());
    sub.parse(args);
    if (!only_fixture_paths(sub)) return 0;
    RunContext ctx;
    CapturedRun captured(ctx);
    pending_io_error().clear();
    watchdog.arm();
    try {
      prepare_run(sub);
      (void)run();
    } catch (...) {
      watchdog.disarm();
      clear_interrupted();
      throw;
    }
    watchdog.disarm();
    clear_interrupted();
  } catch (const CLI::ParseError&) {
  } catch (const gyro::InvalidParameter&) {
  } catch (const gyro::SolverError&) {
  } catch (const IoError&) {
  } catch (const Interrupted&) {
  }
  return 0;
}
