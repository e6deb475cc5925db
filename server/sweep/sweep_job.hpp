#pragma once
// One sweep started over HTTP (docs/API.md, "Sweeps"): its state, progress, the aggregates of the
// cells finished so far, and its rows, appended to a file as they arrive rather than kept in RAM.
// Core and threads only: rows are stored as they are (sweep_rows_file.hpp) and the grid's labels
// are the caller's own type, held here unseen, so the JSON stays in the codec.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "quadlab/enum_names.hpp"
#include "quadlab/sweep.hpp"
#include "sweep_pool.hpp"
#include "sweep_rows_file.hpp"

namespace quadlab::server {

enum class SweepState { queued, running, done, cancelled, failed };

inline bool finished(SweepState s) { return s == SweepState::done || s == SweepState::cancelled || s == SweepState::failed; }

// What the caller labels a sweep's grid with: defined by the codec (sweep_codec.hpp), which alone
// reads it.
struct SweepLabels;

struct SweepSnapshot {
  SweepState state = SweepState::queued;
  long long done = 0;   // rows delivered (in run order): the rows file holds exactly these
  long long total = 0;
  double elapsed_s = 0.0;
  double eta_s = 0.0;   // done > 0: elapsed × (total − done) / done; else 0
  std::vector<CellAggregate> cells;  // finished cells from the index asked for, in cell order
  std::size_t cells_done = 0;        // finished cells in all
  std::string error;                 // failed: why
  std::uint64_t version = 0;         // grows with every change a stream shows (cells, state)
};

class SweepJob {
 public:
  using Clock = std::chrono::steady_clock;

  // Creates (truncates) the rows file; throws std::runtime_error when it cannot.
  SweepJob(std::string id, Sweep sweep, std::shared_ptr<const SweepLabels> labels, std::filesystem::path rows_file);

  const std::string& id() const { return id_; }
  const Sweep& sweep() const { return sweep_; }
  const SweepLabels& labels() const { return *labels_; }
  const std::filesystem::path& rows_path() const { return rows_path_; }

  // The state now, with the finished cells from index `cells_from` on.
  SweepSnapshot snapshot(std::size_t cells_from = 0) const;
  // Waits until the version passes `seen` or `until` comes, then snapshots.
  SweepSnapshot wait(std::uint64_t seen, std::size_t cells_from, Clock::time_point until) const;

  // Writes out buffered rows; the rows file then holds the extent's rows whole.
  RowsExtent flush_rows();

  // Workers stop before their next run; a queued sweep is cancelled at once.
  void cancel();
  bool cancel_requested() const { return cancel_.load(); }
  void remove_rows_file();

  // Open event streams of this sweep (StreamGate's per-target cap).
  std::atomic<int>& streams() { return streams_; }

  // Runs the whole sweep on the calling thread's pool (options.cancel is this job's flag).
  void run(SweepPoolOptions options);

 private:
  void on_row(long long k, const SweepRow& row);
  void write_buffer();  // mutex_ held
  void finish(SweepState state, std::string error);
  void changed();       // mutex_ held

  const std::string id_;
  const Sweep sweep_;
  const std::shared_ptr<const SweepLabels> labels_;
  const std::filesystem::path rows_path_;
  std::atomic<bool> cancel_{false};
  std::atomic<int> streams_{0};

  mutable std::mutex mutex_;  // guards everything below
  mutable std::condition_variable changed_cv_;
  SweepState state_ = SweepState::queued;
  std::string error_;
  std::uint64_t version_ = 0;
  long long done_ = 0;
  Clock::time_point started_{};
  double elapsed_final_s_ = 0.0;
  std::vector<SweepRow> cell_rows_;  // the rows of the cell in progress
  std::vector<CellAggregate> cells_;
  std::ofstream file_;
  std::vector<SweepRow> buffer_;     // rows not yet written to file_
  RowsExtent written_;
};

}  // namespace quadlab::server

template <>
struct quadlab::EnumNames<quadlab::server::SweepState> {
  static constexpr std::array<std::string_view, 5> names{"queued", "running", "done", "cancelled", "failed"};
};
