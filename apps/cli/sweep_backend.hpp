#pragma once
// The back ends of `gyro sweep` (docs/sweep.md): how the points to compute are handed out and their rows
// collected. Every back end computes a point with the same function (row text of point i, a pure function of
// the spec and i) and hands its rows to one writer in the process that writes the CSV (cli/sweep.cpp writes them
// in point order), so the bytes do not depend on the back end.
//
// Points are handed out in blocks, guided: a block is a quarter of the points left divided among the consumers
// (at most kMaxBlock, at least 1), so points whose costs differ by orders of magnitude (near resonances) still
// end together.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace gyro::cli {

/// The row of point i (with its line end), or nullopt when the run was interrupted (no row: --resume redoes it).
using PointFn = std::function<std::optional<std::string>(long)>;

/// Hands out the points still to compute, in blocks, to any number of consumers (threads, ranks). Thread-safe.
class Dispenser {
 public:
  static constexpr std::size_t kMaxBlock = 64;
  Dispenser(std::vector<long> todo, std::size_t consumers) : todo_(std::move(todo)), consumers_(std::max<std::size_t>(1, consumers)) {}
  /// The next block (empty: none left, or stopped).
  std::vector<long> next() {
    std::lock_guard lock(m_);
    if (stopped_ || pos_ >= todo_.size()) return {};
    const std::size_t left = todo_.size() - pos_;
    const std::size_t n = std::clamp<std::size_t>(left / (4 * consumers_), 1, kMaxBlock);
    std::vector<long> block(todo_.begin() + static_cast<std::ptrdiff_t>(pos_),
                            todo_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    return block;
  }
  /// No further blocks (an interrupt).
  void stop() {
    std::lock_guard lock(m_);
    stopped_ = true;
  }

 private:
  std::mutex m_;
  std::vector<long> todo_;
  std::size_t consumers_, pos_ = 0;
  bool stopped_ = false;
};

/// Rows computed on worker threads, waiting for the writer's thread. Thread-safe.
class RowQueue {
 public:
  void push(long i, std::string row) {
    {
      std::lock_guard lock(m_);
      rows_.emplace_back(i, std::move(row));
    }
    cv_.notify_one();
  }
  /// The rows queued so far, after waiting up to `wait` for one.
  std::vector<std::pair<long, std::string>> take(std::chrono::milliseconds wait) {
    std::unique_lock lock(m_);
    cv_.wait_for(lock, wait, [&] { return !rows_.empty() || done_; });
    return std::exchange(rows_, {});
  }
  void wake() {
    {
      std::lock_guard lock(m_);
      done_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::pair<long, std::string>> rows_;
  bool done_ = false;
};

/// `threads` threads computing the dispenser's blocks into a queue until it is empty or a point is interrupted.
class LocalWorkers {
 public:
  LocalWorkers(Dispenser& d, const PointFn& point, unsigned threads, RowQueue& q) {
    running_ = threads;
    for (unsigned t = 0; t < threads; ++t)
      pool_.emplace_back([&d, &point, &q, this] {
        for (bool go = true; go;) {
          const std::vector<long> block = d.next();
          go = !block.empty();
          for (const long i : block) {
            std::optional<std::string> row = point(i);
            if (!row) {  // interrupted: this worker stops, and so do the others at their next block
              d.stop();
              go = false;
              break;
            }
            q.push(i, std::move(*row));
          }
        }
        if (--running_ == 0) q.wake();
      });
    if (threads == 0) q.wake();
  }
  ~LocalWorkers() { join(); }
  bool finished() const { return running_ == 0; }
  void join() {
    for (auto& t : pool_)
      if (t.joinable()) t.join();
  }

 private:
  std::atomic<unsigned> running_{0};
  std::vector<std::thread> pool_;
};

/// Where a back end hands each row (on the thread that called it), and a tick it calls at least 5 times a second.
struct RowSink {
  std::function<void(long, std::string)> row;
  std::function<void()> tick;
};

/// The threads back end: `threads` workers in this process.
inline void run_on_threads(std::vector<long> todo, const PointFn& point, unsigned threads, const RowSink& sink) {
  Dispenser d(std::move(todo), threads);
  RowQueue q;
  LocalWorkers w(d, point, threads, q);
  for (;;) {
    const bool last = w.finished();  // read before taking: nothing is pushed after it
    for (auto& [i, row] : q.take(std::chrono::milliseconds(200))) sink.row(i, std::move(row));
    sink.tick();
    if (last) break;
  }
  w.join();
}

#ifdef GYRO_WITH_MPI
/// True when this process was started by an MPI launcher (mpirun, srun: OMPI_COMM_WORLD_SIZE, PMI_SIZE or
/// PMIX_RANK set); only then does `gyro sweep` initialise MPI.
bool mpi_launched();

/// MPI_Init_thread (funneled: only the calling thread talks MPI) for its lifetime, MPI_Finalize after.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Rank 0's verdict on its preparation (output checks, --resume's reading), sent to every rank.
  bool agree(bool ok_on_rank0) const;
  /// The MPI back end. Rank 0: a coordinator (this thread) hands out blocks on request and gives the rows to
  /// `sink`, one local worker thread computes too; the other ranks compute the blocks they are given and send
  /// their rows with the next request. An interrupt (on any rank) stops the handing out; every rank finishes
  /// with the rows done. Returns false when interrupted.
  bool run(std::vector<long> todo, const PointFn& point, const RowSink& sink) const;

 private:
  int rank_ = 0, size_ = 1;
};
#endif

}  // namespace gyro::cli
