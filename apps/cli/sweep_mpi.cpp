// The MPI back end of `gyro sweep` (cli/sweep_backend.hpp), built with -DGYRO_WITH_MPI=ON. Rank 0 coordinates
// on its main thread and computes on one worker thread; ranks 1.. compute. Messages (MPI_COMM_WORLD):
//   worker -> 0, kTagRows: 'R' (more, please) or 'S' (interrupted: no more), then the rows of its last block;
//   0 -> worker, kTagBlock: the next block's point indices (long); empty: stop.
// The coordinator polls (MPI_Iprobe, then a 1 ms sleep when idle) instead of blocking in MPI_Recv, which spins
// in Open MPI: its core stays free for the worker thread beside it.

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cli/run_control.hpp"
#include "cli/sweep_backend.hpp"

namespace gyro::cli {

namespace {

constexpr int kTagRows = 1, kTagBlock = 2;

void check(int rc, const char* call) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed (MPI error " + std::to_string(rc) + ")");
}

/// The row texts of a payload (after its first character), one a line, back to (index, row).
void deliver(const std::string& payload, const RowSink& sink) {
  for (std::size_t b = 1; b < payload.size();) {
    const std::size_t e = payload.find('\n', b);
    std::string row = payload.substr(b, e - b + 1);
    b = e + 1;
    const long i = std::strtol(row.c_str(), nullptr, 10);
    sink.row(i, std::move(row));
  }
}

void send_block(const std::vector<long>& block, int to) {
  check(MPI_Send(block.data(), static_cast<int>(block.size()), MPI_LONG, to, kTagBlock, MPI_COMM_WORLD), "MPI_Send");
}

/// A worker rank: requests blocks, computes them, sends their rows with the next request.
bool work(const PointFn& point) {
  std::string payload = "R";
  bool stopped = false;
  for (;;) {
    check(MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, kTagRows, MPI_COMM_WORLD),
          "MPI_Send");
    MPI_Status st;
    check(MPI_Probe(0, kTagBlock, MPI_COMM_WORLD, &st), "MPI_Probe");
    int count = 0;
    MPI_Get_count(&st, MPI_LONG, &count);
    std::vector<long> block(static_cast<std::size_t>(count));
    check(MPI_Recv(block.data(), count, MPI_LONG, 0, kTagBlock, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (block.empty()) return !stopped;
    payload.assign(1, 'R');  // (not = "R": a GCC 12 -Wrestrict false positive)
    for (const long i : block) {
      std::optional<std::string> row = point(i);
      if (!row) {
        stopped = true;
        break;
      }
      payload += *row;
    }
    if (stopped || interrupted()) payload[0] = 'S';
  }
}

}  // namespace

bool mpi_launched() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

MpiSession::MpiSession() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI_Init_thread: the MPI library gives no MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

bool MpiSession::agree(bool ok_on_rank0) const {
  int ok = ok_on_rank0 ? 1 : 0;
  check(MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return ok != 0;
}

bool MpiSession::run(std::vector<long> todo, const PointFn& point, const RowSink& sink) const {
  if (rank_ != 0) return work(point);
  Dispenser d(std::move(todo), static_cast<std::size_t>(size_));
  RowQueue q;
  LocalWorkers local(d, point, 1, q);
  int active = size_ - 1;
  bool stopped = false;
  std::string payload;
  while (active > 0 || !local.finished()) {
    bool idle = true;
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kTagRows, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (flag) {
      idle = false;
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      payload.resize(static_cast<std::size_t>(count));
      check(MPI_Recv(payload.data(), count, MPI_CHAR, st.MPI_SOURCE, kTagRows, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
            "MPI_Recv");
      deliver(payload, sink);
      if (payload[0] == 'S') stopped = true, d.stop();
      const std::vector<long> block = d.next();
      send_block(block, st.MPI_SOURCE);
      if (block.empty()) --active;
    }
    for (auto& [i, row] : q.take(std::chrono::milliseconds(0))) {
      idle = false, sink.row(i, std::move(row));
    }
    sink.tick();
    if (interrupted()) stopped = true, d.stop();
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  local.join();
  for (auto& [i, row] : q.take(std::chrono::milliseconds(0))) sink.row(i, std::move(row));
  return !stopped;
}

}  // namespace gyro::cli
