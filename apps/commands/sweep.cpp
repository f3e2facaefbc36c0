// `gyro sweep --spec FILE.toml --out FILE.csv`: one subcommand over a grid and/or Monte Carlo draws (the spec:
// cli/sweep_spec.hpp), one CSV row per point, on threads, shards or MPI ranks (cli/sweep_backend.hpp), the same
// bytes from each; `gyro sweep merge PART... --out FILE` joins shards. docs/sweep.md.
//
// The CSV: a banner line (cli/sweep_spec.hpp: the spec's digest, command and point count), a header, then one
// row per point in point order:
//   index,<inputs>,<kept results>,status,message
// status: ok, bad_input, solver_failure, io_error or error; message: the failure as the single run prints it.
// A point runs in-process, as the single run of its options would (cli/run_context.hpp), so a row holds the
// numbers that single run reports. An interrupted point leaves no row; --resume computes the missing ones.

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <streambuf>
#include <string>
#include <tuple>
#include <vector>

#include "cli/command.hpp"
#include "cli/csv.hpp"
#include "cli/output.hpp"
#include "cli/prepare_run.hpp"
#include "cli/run_context.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "cli/sweep_backend.hpp"
#include "cli/sweep_spec.hpp"
#include "gyro/errors.hpp"

namespace {

using namespace gyro::cli;

struct SweepOptions {
  std::string spec, out, shard, summary;
  unsigned threads = 1;
  bool resume = false;
  std::vector<std::string> parts;
  std::string merge_out;
};

std::vector<std::string> split_commas(std::string line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  std::vector<std::string> v;
  std::size_t b = 0;
  for (std::size_t e; (e = line.find(',', b)) != std::string::npos; b = e + 1) v.push_back(line.substr(b, e - b));
  v.push_back(line.substr(b));
  return v;
}

std::string header_of(const SweepSpec& spec) {
  std::string h = "index";
  for (const auto& n : spec.input_names()) h += "," + n;
  for (const auto& k : spec.keep()) h += "," + k;
  return h + ",status,message\n";
}

/// Point i of the spec, run in-process under a capturing context (stopped with `parent`, the sweep's own
/// context if it has one): its row (nullopt: interrupted).
std::optional<std::string> run_point(const SweepSpec& spec, long i, const RunContext* parent) {
  const std::vector<std::string> inputs = spec.inputs(i);
  std::vector<std::string> args = spec.arguments(i);
  RunContext ctx;
  ctx.parent = parent;
  std::string status = "ok", message;
  {
    CapturedRun captured(ctx);
    pending_io_error().clear();
    try {
      // one parsed subcommand per thread, parsed again for each point: every point gives the same options (the
      // spec's keys), so each parse sets every option a point sets, and the others keep their defaults; run
      // functions read their options, never write them (cli/command.hpp). Setting the subcommand up afresh for
      // each point would cost it ~150 us (CLI11's options), 3 times a small atlas point (bench/sweep.cmake).
      thread_local const SweepSpec* cached = nullptr;
      thread_local std::unique_ptr<CLI::App> app;
      thread_local RunFn run;
      if (cached != &spec || !app) {
        app = std::make_unique<CLI::App>(spec.subcommand().description, spec.command());
        run = setup_subcommand(spec.subcommand(), *app);
        cached = &spec;
      }
      std::reverse(args.begin(), args.end());
      app->clear();
      app->parse(args);
      prepare_run(*app);
      const int code = run();
      if (code == kExitInterrupted) return std::nullopt;
      if (!pending_io_error().empty())
        status = "io_error", message = pending_io_error();
      else if (code != kExitOk)
        status = "error", message = "exit status " + std::to_string(code);
    } catch (const Interrupted&) {
      return std::nullopt;
    } catch (const CLI::ParseError& e) {
      status = "bad_input", message = e.what();
    } catch (...) {
      std::tie(status, message) = failure_status(std::current_exception());
    }
  }
  // the kept results: the summary's machine keys first, then the columns of the main output's last row
  std::vector<std::string> kept;
  if (status == "ok") {
    const std::vector<std::string> cols = split_commas(ctx.header), last = split_commas(ctx.last_record);
    for (const auto& k : spec.keep()) {
      std::optional<std::string> v;
      for (const auto& [key, value] : ctx.summary)
        if (key == k) v = value;
      for (std::size_t c = 0; !v && c < cols.size() && c < last.size() && !ctx.last_record.empty(); ++c)
        if (cols[c] == k) v = last[c];
      if (!v) {
        std::string known, columns;
        for (const auto& [key, value] : ctx.summary) known += (known.empty() ? "" : " ") + key;
        for (const auto& c : cols) columns += (columns.empty() ? "" : " ") + c;
        status = "error";
        message = "no result '" + k + "' in " + spec.command() + "'s summary (" + (known.empty() ? "none" : known) +
                  ") or last row (" + (columns.empty() ? "none" : columns) + ")";
        break;
      }
      kept.push_back(*v);
    }
  }
  if (status != "ok") kept.assign(spec.keep().size(), "");
  std::string row = std::to_string(i);
  for (const auto& v : inputs) row += "," + csv_field(v);
  for (const auto& v : kept) row += "," + csv_field(v);
  row += "," + status + "," + csv_field(message) + "\n";
  return row;
}

/// Silences std::cerr (a point's own messages) for its lifetime; the sweep's messages use stdio's stderr.
class QuietCerr {
 public:
  QuietCerr() : saved_(std::cerr.rdbuf(&null_)) {}
  ~QuietCerr() { std::cerr.rdbuf(saved_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

 private:
  struct Null : std::streambuf {
    int overflow(int c) override { return c; }
  } null_;
  std::streambuf* saved_;
};

/// The rows of an existing sweep CSV (a part, an interrupted output) by index, after checking its banner and header.
struct SweepCsv {
  std::string banner, header;
  std::map<long, std::string> rows;
};

SweepCsv read_sweep_csv(const std::string& option, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw gyro::InvalidParameter(option, "a readable sweep CSV", "'" + path + "' (cannot be read)");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  SweepCsv csv;
  std::size_t b = 0;
  long line = 0;
  while (b < text.size()) {
    const std::size_t e = text.find('\n', b);
    if (e == std::string::npos) break;  // a last line cut short (a killed run): not a row
    std::string l = text.substr(b, e - b + 1);
    b = e + 1;
    ++line;
    if (line == 1) {
      if (l.rfind("# gyro sweep ", 0) != 0)
        throw gyro::InvalidParameter(option, "a CSV written by gyro sweep", "'" + path + "' (no '# gyro sweep' banner on line 1)");
      csv.banner = l;
      continue;
    }
    if (line == 2) {
      csv.header = l;
      continue;
    }
    char* end = nullptr;
    const long i = std::strtol(l.c_str(), &end, 10);
    if (end == l.c_str() || *end != ',' || i < 0)
      throw gyro::InvalidParameter(option, "rows that start with their point index",
                                   "'" + path + "':" + std::to_string(line));
    if (auto [it, fresh] = csv.rows.emplace(i, l); !fresh && it->second != l)
      throw gyro::InvalidParameter(option, "one row per point", "'" + path + "':" + std::to_string(line) +
                                                                    " (point " + std::to_string(i) + " twice, different)");
  }
  if (csv.banner.empty()) throw gyro::InvalidParameter(option, "a CSV written by gyro sweep", "'" + path + "' (empty)");
  return csv;
}

/// Rows reach the file in point order: a row waits until every earlier point of [lo, hi) has its row. finish()
/// writes the rest in order (an interrupted run: the rows done, with gaps that --resume fills).
class OrderedRows {
 public:
  OrderedRows(const std::string& path, std::string preamble, long lo, long hi) : file_(path), next_(lo), hi_(hi) {
    file_.preamble(preamble);
  }
  void add(long i, std::string row) {
    ready_.emplace(i, std::move(row));
    for (auto it = ready_.begin(); it != ready_.end() && it->first == next_; it = ready_.erase(it), ++next_)
      file_.append(it->second);
  }
  void finish() {
    for (auto& [i, row] : ready_) file_.append(row);
    ready_.clear();
    file_.close();
  }
  bool complete() const { return next_ == hi_; }

 private:
  RecordFile file_;
  long next_, hi_;
  std::map<long, std::string> ready_;
};

/// The progress bar of a sweep (on a terminal only): points done of the total, the rate and the time left.
class PointProgress {
 public:
  PointProgress(long total, long already) : total_(total), done_(already), start_done_(already),
                                            enabled_(::isatty(STDERR_FILENO) == 1) {}
  void add() { ++done_; }
  void update(bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - t0_).count();
    const double rate = secs > 0 ? double(done_ - start_done_) / secs : 0;
    const double left = rate > 0 ? double(total_ - done_) / rate : 0;
    const double f = total_ > 0 ? double(done_) / double(total_) : 1;
    const int width = 30, filled = static_cast<int>(f * width + 0.5);
    std::fprintf(stderr, "\r[%.*s%*s] %ld/%ld points  %.3g points/s  %02d:%02d:%02d left ", filled,
                 "##############################", width - filled, "", done_, total_, rate, int(left / 3600),
                 int(left / 60) % 60, int(left) % 60);
    std::fflush(stderr);
  }
  ~PointProgress() {
    if (!enabled_) return;
    update(true);
    std::fputc('\n', stderr);
  }

 private:
  long total_, done_, start_done_;
  bool enabled_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now(), last_{};
};

/// --shard k/N (else SLURM_ARRAY_TASK_ID/COUNT, with SLURM_ARRAY_TASK_MIN as the first task): (k, N), 1 <= k <= N.
std::pair<long, long> shard_of(const std::string& text) {
  std::string t = text, option = "shard";
  if (t.empty()) {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    if (id == nullptr || count == nullptr) return {1, 1};
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    const long k = std::strtol(id, nullptr, 10) - (min ? std::strtol(min, nullptr, 10) : 0) + 1;
    t = std::to_string(k) + "/" + count;
    option = "SLURM_ARRAY_TASK_ID";
  }
  long k = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(t.c_str(), "%ld%c%ld%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    throw gyro::InvalidParameter(option, "k/N with 1 <= k <= N", "'" + t + "'");
  return {k, n};
}

/// A rank other than 0 of an MPI launch (from the launcher's environment, before MPI is initialised): it leaves
/// the messages about the spec and the options to rank 0, which has the same.
bool secondary_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* r = std::getenv(v)) return std::string(r) != "0";
  return false;
}

int run_sweep(const SweepOptions& o) {
  std::optional<SweepSpec> loaded;
  try {
    loaded = SweepSpec::load(o.spec);
  } catch (const gyro::InvalidParameter&) {
    if (secondary_rank()) return kExitBadInput;
    throw;
  }
  const SweepSpec& spec = *loaded;
  if (o.out.empty()) throw gyro::InvalidParameter("out", "a file path (the sweep's CSV)", "none");
  if (o.resume && o.out == "-") throw gyro::InvalidParameter("out", "a file with --resume", "'-'");
  gyro::cli::require_thread_count("threads", o.threads, 1);
  const auto [k, n] = shard_of(o.shard);
  const long lo = spec.points() * (k - 1) / n, hi = spec.points() * k / n;
  const std::string banner = spec.banner() + "\n", header = header_of(spec);

#ifdef GYRO_WITH_MPI
  std::optional<MpiSession> mpi;
  if (mpi_launched()) {
    if (o.threads != 1) {
      if (secondary_rank()) return kExitBadInput;
      throw gyro::InvalidParameter("threads", "1 under MPI (one rank per core)", std::to_string(o.threads));
    }
    mpi.emplace();
  }
  const bool rank0 = !mpi || mpi->rank() == 0;
#else
  const bool rank0 = true;
#endif

  // rank 0: the output, and with --resume the rows it has already
  std::map<long, std::string> existing;
  std::vector<long> todo;
  std::string target = o.out;
  try {
    if (rank0) {
      struct stat st {};
      const bool have = o.resume && ::stat(o.out.c_str(), &st) == 0;
      if (have) {
        SweepCsv old = read_sweep_csv("out", o.out);
        if (old.banner != banner)
          throw gyro::InvalidParameter("resume", "an output of this spec (" + spec.banner() + ")",
                                       "'" + o.out + "' (" + old.banner.substr(0, old.banner.size() - 1) + ")");
        if (old.header != header)
          throw gyro::InvalidParameter("resume", "an output with this spec's columns", "'" + o.out + "'");
        for (const auto& [i, row] : old.rows)
          if (i < lo || i >= hi)
            throw gyro::InvalidParameter("resume", "rows of shard " + std::to_string(k) + "/" + std::to_string(n),
                                         "'" + o.out + "' (point " + std::to_string(i) + ")");
        existing = std::move(old.rows);
        target = o.out + ".resume";  // renamed over the output when done (the old rows stay safe until then)
      }
      validate_outputs({{"out", target}});
      for (long i = lo; i < hi; ++i)
        if (!existing.count(i)) todo.push_back(i);
    }
  } catch (...) {
#ifdef GYRO_WITH_MPI
    if (mpi) (void)mpi->agree(false);
#endif
    throw;
  }
#ifdef GYRO_WITH_MPI
  if (mpi && !mpi->agree(true)) return kExitBadInput;  // rank 0 reports the error
#endif

  const PointFn point = [&spec, parent = current_run_context()](long i) { return run_point(spec, i, parent); };
  const auto t0 = std::chrono::steady_clock::now();
  long computed = 0, failed = 0;
  bool stopped = false;
  if (!rank0) {
#ifdef GYRO_WITH_MPI
    QuietCerr quiet;
    stopped = !mpi->run({}, point, {});
#endif
    return stopped ? kExitInterrupted : kExitOk;
  }
  {
    OrderedRows rows(target, banner + header, lo, hi);
    for (auto& [i, row] : existing) rows.add(i, std::move(row));
    PointProgress progress(hi - lo, static_cast<long>(existing.size()));
    const RowSink sink{[&](long i, std::string row) {
                         ++computed;
                         // a row whose point succeeded ends with its status and an empty message
                         failed += !(row.size() >= 5 && row.compare(row.size() - 5, 5, ",ok,\n") == 0);
                         progress.add();
                         rows.add(i, std::move(row));
                       },
                       [&] { progress.update(); }};
    {
      QuietCerr quiet;
#ifdef GYRO_WITH_MPI
      if (mpi)
        stopped = !mpi->run(std::move(todo), point, sink);
      else
#endif
        run_on_threads(std::move(todo), point, o.threads, sink);
    }
    stopped = stopped || interrupted();
    rows.finish();
    stopped = stopped && !rows.complete();
  }
  if (target != o.out && std::rename(target.c_str(), o.out.c_str()) != 0)
    throw IoError(o.out, "renaming the resumed output to", errno);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Summary s;
  s.add("command", spec.command());
  s.add("spec_digest", "spec digest", spec.digest());
  s.add("points", spec.points());
  if (n > 1) s.add("shard", std::to_string(k) + "/" + std::to_string(n));
  s.add("points_resumed", "points already in the output", static_cast<long>(existing.size()));
  s.add("points_computed", "points computed", computed);
  s.add("points_failed", "points failed (a row with its message)", failed);
  s.add("elapsed_s", "elapsed [s]", secs);
  s.add("rate_points_per_s", "rate [points/s]", secs > 0 ? double(computed) / secs : 0.0);
  if (stopped) std::fprintf(stderr, "gyro sweep: interrupted; --resume computes the missing points\n");
  return finish_run("sweep", s, stopped, o.summary);
}

int run_merge(const SweepOptions& o) {
  if (o.merge_out.empty()) throw gyro::InvalidParameter("out", "a file path (the merged CSV)", "none");
  validate_outputs({{"out", o.merge_out}});
  std::optional<SweepCsv> merged;
  std::string first;
  for (const auto& part : o.parts) {
    SweepCsv csv = read_sweep_csv("merge", part);
    if (!merged) {
      merged = std::move(csv);
      first = part;
      continue;
    }
    if (csv.banner != merged->banner || csv.header != merged->header)
      throw gyro::InvalidParameter("merge", "parts of one spec (" + merged->banner.substr(0, merged->banner.size() - 1) +
                                                " in '" + first + "')",
                                   "'" + part + "' (" + csv.banner.substr(0, csv.banner.size() - 1) + ")");
    for (auto& [i, row] : csv.rows)
      if (auto [it, fresh] = merged->rows.emplace(i, row); !fresh && it->second != row)
        throw gyro::InvalidParameter("merge", "one row per point",
                                     "'" + part + "' (point " + std::to_string(i) + " differs from an earlier part's)");
  }
  // the point count from the banner: "# gyro sweep DIGEST COMMAND P points"
  std::istringstream b(merged->banner.substr(13));
  std::string digest, command;
  long points = -1;
  b >> digest >> command >> points;
  std::string missing;  // the first 10 ranges of missing points
  long n_missing = 0, ranges = 0;
  for (long i = 0; i < points; ++i) {
    if (merged->rows.count(i)) continue;
    long j = i;
    while (j + 1 < points && !merged->rows.count(j + 1)) ++j;
    n_missing += j - i + 1;
    if (ranges++ < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(i) + (j > i ? "-" + std::to_string(j) : "");
    i = j;
  }
  for (const auto& [i, row] : merged->rows)
    if (i >= points)
      throw gyro::InvalidParameter("merge", "points below " + std::to_string(points), "point " + std::to_string(i));
  std::string text = merged->banner + merged->header;
  for (const auto& [i, row] : merged->rows) text += row;
  write_file_atomically(o.merge_out, text);
  std::fprintf(stderr, "gyro sweep merge: %zu parts, %ld of %ld points\n", o.parts.size(),
               static_cast<long>(merged->rows.size()), points);
  if (n_missing > 0) {
    std::fprintf(stderr, "gyro sweep merge: %ld points missing: %s%s (gyro sweep --resume --out %s computes them)\n",
                 n_missing, missing.c_str(), ranges > 10 ? ", ..." : "", o.merge_out.c_str());
    return 1;
  }
  return kExitOk;
}

const bool registered_sweep = register_command(
    {"sweep", "one subcommand over a grid and/or Monte Carlo draws (a TOML spec), one CSV row per point",
     [](CLI::App& sub) -> RunFn {
       auto o = std::make_shared<SweepOptions>();
       sub.add_option("--spec", o->spec, "the sweep spec (TOML: command, keep, [fixed], [grid], [monte_carlo])");
       sub.add_option("--out", o->out, "the CSV: a banner, a header, one row per point in point order");
       sub.add_option("--threads", o->threads, "points computed at once in this process")->capture_default_str();
       sub.add_option("--shard", o->shard,
                      "k/N: compute the k-th of N equal ranges of points (default: SLURM_ARRAY_TASK_ID of "
                      "SLURM_ARRAY_TASK_COUNT when set); join the parts with gyro sweep merge");
       sub.add_flag("--resume", o->resume, "keep the rows already in --out, compute the missing points");
       sub.add_option("--summary", o->summary, "write the sweep's summary as JSON");
       CLI::App* merge = sub.add_subcommand("merge", "join part files of one spec (shards) in point order");
       merge->add_option("parts", o->parts, "the part files")->required();
       merge->add_option("--out", o->merge_out, "the merged CSV")->required();
       return [o, merge] {
         if (merge->parsed()) return run_merge(*o);
         if (o->spec.empty()) throw gyro::InvalidParameter("spec", "a sweep spec (--spec FILE.toml)", "none");
         return run_sweep(*o);
       };
     }});

}  // namespace
