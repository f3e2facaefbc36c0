#pragma once
// Checkpoint and resume of long runs: `--checkpoint FILE --checkpoint-every SECONDS` writes the complete state of
// the run (the integrator's save(), the loop's place, the running summary figures, how far each CSV had come)
// atomically to FILE every SECONDS of wall time and at an interrupt; `--resume FILE` checks it against this run
// and continues, producing the same CSV bytes as an uninterrupted run.
//
// Wall seconds, not simulated ones: a user with a long run wants to lose at most a few minutes of it, whatever the
// simulated span. The bytes do not depend on when a checkpoint fell: it is taken between two steps (or two macro
// steps), the integrator is restored bit for bit, and the resumed run takes the very steps the uninterrupted one
// takes (ScheduleCheckpoints, gyro/ode/schedule.hpp).
//
// The file (little-endian, this machine's doubles; format 1): "gyroCKPT", the format number, the gyro version, the
// subcommand, the run (its driver), every option's effective value (run_inputs(), the checkpoint options and
// --summary left out), each output's path and mark (bytes, records, FNV-1a of those bytes), the simulated time,
// the wall time so far, the summary figures, the state bytes, and an FNV-1a of all of it. A resumed run refuses,
// naming the file (exit 2), a file that is truncated or corrupt, of another format or gyro version, of another
// subcommand, driver or options, or whose outputs are shorter than recorded or differ in their recorded prefix.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "cli/csv.hpp"
#include "cli/output.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/errors.hpp"
#include "gyro/ode/schedule.hpp"
#include "gyro/version.hpp"

namespace gyro::cli {

/// The checkpoint options of a subcommand that has them.
struct CheckpointOptions {
  std::string path;    ///< --checkpoint FILE (empty: none)
  double every = 60;   ///< --checkpoint-every [wall s]
  std::string resume;  ///< --resume FILE (empty: a fresh run)
};

inline void add_checkpoint_options(CLI::App& sub, CheckpointOptions& o) {
  sub.add_option("--checkpoint", o.path,
                 "write the run's complete state to FILE (atomically) every --checkpoint-every wall seconds and at "
                 "an interrupt; --resume FILE continues it (the CSVs must be files)");
  sub.add_option("--checkpoint-every", o.every, "wall seconds between checkpoints (> 0)")->capture_default_str();
  sub.add_option("--resume", o.resume,
                 "continue the run a --checkpoint FILE saved, with the same options: the CSVs are cut back to the "
                 "checkpoint and continued, byte for byte as an uninterrupted run");
}

/// What a checkpoint file holds (see the file comment).
struct Checkpoint {
  std::string command, run;
  std::vector<RunInput> options;
  struct Output {
    std::string path;
    OutputMark mark;
  };
  std::vector<Output> outputs;
  double t = 0, wall_seconds = 0;
  std::vector<double> figures;
  std::vector<unsigned char> state;
};

namespace detail {

inline constexpr char kCheckpointMagic[8] = {'g', 'y', 'r', 'o', 'C', 'K', 'P', 'T'};
inline constexpr std::uint32_t kCheckpointFormat = 1;

/// The options a checkpoint compares: all but those that only say where checkpoints and the summary go.
inline bool compared_option(const std::string& name) {
  return name != "--checkpoint" && name != "--checkpoint-every" && name != "--resume" && name != "--summary" &&
         name != "--config";
}

class CheckpointWriter {
 public:
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    out.append(c, n);
  }
  template <class T>
  void put(const T& v) {
    raw(&v, sizeof v);
  }
  void text(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    out += s;
  }
  std::string out;
};

/// Reads what CheckpointWriter wrote; every read is bounds-checked (a short file is "truncated", never a crash).
class CheckpointReader {
 public:
  CheckpointReader(const std::string& bytes, std::size_t end) : b_(bytes), end_(end) {}
  void raw(void* p, std::size_t n) {
    if (n > end_ - at_) throw std::out_of_range("truncated");
    std::memcpy(p, b_.data() + at_, n);
    at_ += n;
  }
  template <class T>
  T get() {
    T v{};
    raw(&v, sizeof v);
    return v;
  }
  std::string text() {
    const auto n = get<std::uint64_t>();
    if (n > end_ - at_) throw std::out_of_range("truncated");
    std::string s = b_.substr(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return s;
  }
  bool done() const { return at_ == end_; }

 private:
  const std::string& b_;
  std::size_t end_, at_ = 0;
};

}  // namespace detail

/// The bytes of a checkpoint file.
inline std::string encode_checkpoint(const Checkpoint& c) {
  detail::CheckpointWriter w;
  w.raw(detail::kCheckpointMagic, sizeof detail::kCheckpointMagic);
  w.put(detail::kCheckpointFormat);
  w.text(gyro::kVersion);
  w.text(c.command);
  w.text(c.run);
  w.put(static_cast<std::uint64_t>(c.options.size()));
  for (const auto& o : c.options) {
    w.text(o.option);
    w.put(static_cast<std::uint8_t>(o.value.has_value()));
    w.text(o.value.value_or(""));
  }
  w.put(static_cast<std::uint64_t>(c.outputs.size()));
  for (const auto& o : c.outputs) {
    w.text(o.path);
    w.put(o.mark.bytes), w.put(o.mark.records), w.put(o.mark.hash);
  }
  w.put(c.t), w.put(c.wall_seconds);
  w.put(static_cast<std::uint64_t>(c.figures.size()));
  for (const double f : c.figures) w.put(f);
  w.put(static_cast<std::uint64_t>(c.state.size()));
  w.raw(c.state.data(), c.state.size());
  w.put(fnv1a(kFnvOffset, w.out));
  return std::move(w.out);
}

/// Reads the checkpoint file `path` (--resume) and checks it against this run: subcommand `command`, run `run`,
/// the options run_inputs() holds. @throws InvalidParameter naming `resume`, the file and what is wrong or differs.
inline Checkpoint read_checkpoint(const std::string& path, const std::string& command, const std::string& run) {
  const auto refuse = [&](const std::string& why) {
    return InvalidParameter("resume", "a checkpoint of this run (--checkpoint FILE)", "'" + path + "' (" + why + ")");
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw refuse(std::string("cannot be read: ") + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof detail::kCheckpointMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), detail::kCheckpointMagic, sizeof detail::kCheckpointMagic) != 0)
    throw refuse("not a gyro checkpoint file, or truncated");
  std::uint32_t format = 0;
  std::memcpy(&format, bytes.data() + sizeof detail::kCheckpointMagic, sizeof format);
  if (format != detail::kCheckpointFormat)
    throw refuse("checkpoint format " + std::to_string(format) + ", this gyro reads format " +
                 std::to_string(detail::kCheckpointFormat));
  const std::size_t end = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + end, sizeof sum);
  if (fnv1a(kFnvOffset, std::string_view(bytes.data(), end)) != sum) throw refuse("truncated or corrupt: its checksum differs");
  Checkpoint c;
  std::string version;
  try {
    detail::CheckpointReader r(bytes, end);
    char magic[sizeof detail::kCheckpointMagic];
    r.raw(magic, sizeof magic);
    (void)r.get<std::uint32_t>();
    version = r.text();
    if (version != gyro::kVersion)
      throw refuse("written by gyro " + version + ", this is gyro " + std::string(gyro::kVersion));
    c.command = r.text();
    c.run = r.text();
    const auto n_options = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n_options; ++i) {
      RunInput o;
      o.option = r.text();
      const bool has = r.get<std::uint8_t>() != 0;
      std::string v = r.text();
      if (has) o.value = std::move(v);
      c.options.push_back(std::move(o));
    }
    const auto n_outputs = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < n_outputs; ++i) {
      Checkpoint::Output o;
      o.path = r.text();
      o.mark.bytes = r.get<std::uint64_t>(), o.mark.records = r.get<std::uint64_t>(), o.mark.hash = r.get<std::uint64_t>();
      c.outputs.push_back(std::move(o));
    }
    c.t = r.get<double>(), c.wall_seconds = r.get<double>();
    const auto n_figures = r.get<std::uint64_t>();
    if (n_figures > end / sizeof(double)) throw std::out_of_range("truncated");
    for (std::uint64_t i = 0; i < n_figures; ++i) c.figures.push_back(r.get<double>());
    const auto n_state = r.get<std::uint64_t>();
    if (n_state > end) throw std::out_of_range("truncated");
    c.state.resize(static_cast<std::size_t>(n_state));
    r.raw(c.state.data(), c.state.size());
    if (!r.done()) throw std::out_of_range("trailing bytes");
  } catch (const std::out_of_range& e) {
    throw refuse(std::string("corrupt: ") + e.what());
  }
  if (c.command != command) throw refuse("a checkpoint of gyro " + c.command + ", not of gyro " + command);
  if (c.run != run) throw refuse("a checkpoint of a " + c.run + " run, this is a " + run + " run");
  // the options: every difference, as "--name saved -> now"
  const auto shown = [](const std::optional<std::string>& v) { return v ? "'" + *v + "'" : std::string("(not given)"); };
  std::string diff;
  const auto note = [&](const std::string& name, const std::optional<std::string>& was,
                        const std::optional<std::string>& now) {
    diff += (diff.empty() ? "" : ", ") + name + " " + shown(was) + " in the checkpoint, " + shown(now) + " now";
  };
  for (const auto& now : run_inputs()) {
    if (!detail::compared_option(now.option)) continue;
    const RunInput* was = nullptr;
    for (const auto& o : c.options)
      if (o.option == now.option) was = &o;
    if (!was)
      note(now.option, std::nullopt, now.value);
    else if (was->value != now.value)
      note(now.option, was->value, now.value);
  }
  for (const auto& was : c.options) {
    bool found = false;
    for (const auto& now : run_inputs()) found = found || now.option == was.option;
    if (!found) note(was.option, was.value, std::nullopt);
  }
  if (!diff.empty()) throw refuse("other options: " + diff);
  return c;
}

/// Checks that each output of a resumed run still begins with what the checkpoint recorded, then cuts each back
/// there and continues it (nothing is cut unless all of them pass). @throws InvalidParameter naming `resume`.
inline void resume_outputs(const std::string& path, const Checkpoint& c, const std::vector<CsvWriter*>& outputs) {
  if (outputs.size() != c.outputs.size())
    throw InvalidParameter("resume", "a checkpoint of this run", "'" + path + "' (another number of outputs)");
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (const std::string why = check_prefix(outputs[i]->path(), c.outputs[i].mark); !why.empty())
      throw InvalidParameter("resume", "outputs as the checkpoint left them", "'" + path + "' (" + why + ")");
  for (std::size_t i = 0; i < outputs.size(); ++i) outputs[i]->resume_at(c.outputs[i].mark);
}

/// Takes a run's checkpoints: due() at each step boundary (an interrupt, or --checkpoint-every wall seconds since
/// the last one), write() with the state of that moment.
class Checkpointer {
 public:
  /// `outputs`: the run's CSVs (their bytes are hashed from now on); `wall_before`: a resumed run's wall time so far.
  Checkpointer(const CheckpointOptions& o, std::string command, std::string run, std::vector<CsvWriter*> outputs,
               double wall_before = 0)
      : o_(o), command_(std::move(command)), run_(std::move(run)), outputs_(std::move(outputs)),
        wall_before_(wall_before) {
    if (enabled())
      for (CsvWriter* w : outputs_) w->track_prefix();
  }
  bool enabled() const { return !o_.path.empty(); }
  /// At a step boundary: after an interrupt save_and_stop (stop for a resumed run that writes no checkpoints),
  /// save when --checkpoint-every wall seconds have passed since the last checkpoint.
  CheckpointAction due() {
    if (interrupted()) return enabled() ? CheckpointAction::save_and_stop : CheckpointAction::stop;
    if (!enabled()) return CheckpointAction::none;
    return std::chrono::steady_clock::now() - last_ >= std::chrono::duration<double>(o_.every) ? CheckpointAction::save
                                                                                                 : CheckpointAction::none;
  }
  /// The wall time of the whole run so far (a resumed run's includes the part before its checkpoint).
  double wall_seconds() const {
    return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// The checkpoint of this moment: the outputs flushed and marked, the state given. @throws IoError.
  Checkpoint snapshot(double t, std::vector<double> figures, std::vector<unsigned char> state) {
    Checkpoint c;
    c.command = command_;
    c.run = run_;
    for (const auto& in : run_inputs())
      if (detail::compared_option(in.option)) c.options.push_back(in);
    for (CsvWriter* w : outputs_) c.outputs.push_back({w->path(), w->mark()});
    c.t = t;
    c.wall_seconds = wall_seconds();
    c.figures = std::move(figures);
    c.state = std::move(state);
    return c;
  }
  /// Writes a snapshot to the --checkpoint file, atomically. @throws IoError.
  void write(const Checkpoint& c) {
    write_file_atomically(o_.path, encode_checkpoint(c));
    last_ = std::chrono::steady_clock::now();
    ++written_;
  }
  /// Writes the checkpoint of this moment. @throws IoError.
  void write(double t, std::vector<double> figures, std::vector<unsigned char> state) {
    write(snapshot(t, std::move(figures), std::move(state)));
  }
  long written() const { return written_; }

  /// The checkpoints of a run_schedule loop (gyro/ode/schedule.hpp): due() at each step boundary, and the
  /// checkpoint written then with `figures()`, the summary's running figures; resumed from `resumed` if given.
  ScheduleCheckpoints schedule(std::function<std::vector<double>()> figures, const Checkpoint* resumed) {
    ScheduleCheckpoints s;
    if (resumed) s.resume = resumed->state;
    s.due = [this](double t) {
      t_boundary_ = t;
      return due();
    };
    s.save = [this, figures = std::move(figures)](std::vector<unsigned char> state) {
      write(t_boundary_, figures(), std::move(state));
    };
    return s;
  }

 private:
  CheckpointOptions o_;
  std::string command_, run_;
  std::vector<CsvWriter*> outputs_;
  double wall_before_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
  long written_ = 0;
  double t_boundary_ = 0;  ///< the step boundary due() was last asked at
};

/// The checks of the checkpoint options before the run: --checkpoint-every > 0, and with --checkpoint or --resume
/// not a sweep's point, and every CSV a file (standard output cannot be cut back). @throws InvalidParameter naming the option as typed.
inline void validate_checkpoint_options(const CheckpointOptions& o, const std::vector<OutputPath>& csvs) {
  gyro::detail::require_positive("checkpoint-every", o.every);
  if (o.path.empty() && o.resume.empty()) return;
  if (current_run_context())  // a sweep's point keeps no files (cli/run_context.hpp)
    throw InvalidParameter(o.path.empty() ? "resume" : "checkpoint", "no checkpoints in a sweep's points",
                           "'" + (o.path.empty() ? o.resume : o.path) + "'");
  for (const auto& c : csvs)
    if (c.path == "-")
      throw InvalidParameter(c.option, std::string("a file with ") + (o.path.empty() ? "--resume" : "--checkpoint") +
                                           " (a resumed run cuts its CSV back and continues it)",
                             "'-' (standard output)");
}

}  // namespace gyro::cli
