#include "sweep_job.hpp"

#include <exception>
#include <stdexcept>
#include <system_error>

namespace quadlab::server {

namespace {

// Rows gather in memory up to this much before a write: one syscall per few hundred rows, and
// never more than this in RAM per sweep.
constexpr std::size_t kRowBufferBytes = 64 * 1024;
constexpr std::size_t kRowBufferRows = kRowBufferBytes / sizeof(SweepRow);

double eta(double elapsed_s, long long done, long long total) {
  return done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
}

}  // namespace

SweepJob::SweepJob(std::string id, Sweep sweep, std::shared_ptr<const SweepLabels> labels,
                   std::filesystem::path rows_file)
    : id_(std::move(id)),
      sweep_(std::move(sweep)),
      labels_(std::move(labels)),
      rows_path_(std::move(rows_file)),
      file_(rows_path_, std::ios::binary | std::ios::trunc) {
  if (!file_) throw std::runtime_error("cannot create the rows file " + rows_path_.string());
  buffer_.reserve(kRowBufferRows);
}

SweepSnapshot SweepJob::snapshot(std::size_t cells_from) const {
  const std::lock_guard lock(mutex_);
  SweepSnapshot s;
  s.state = state_;
  s.done = done_;
  s.total = sweep_.runs();
  if (state_ == SweepState::running)
    s.elapsed_s = std::chrono::duration<double>(Clock::now() - started_).count();
  else
    s.elapsed_s = elapsed_final_s_;
  s.eta_s = state_ == SweepState::running ? eta(s.elapsed_s, s.done, s.total) : 0.0;
  if (cells_from < cells_.size()) s.cells.assign(cells_.begin() + static_cast<std::ptrdiff_t>(cells_from), cells_.end());
  s.cells_done = cells_.size();
  s.error = error_;
  s.version = version_;
  return s;
}

SweepSnapshot SweepJob::wait(std::uint64_t seen, std::size_t cells_from, Clock::time_point until) const {
  {
    std::unique_lock lock(mutex_);
    changed_cv_.wait_until(lock, until, [&] { return version_ != seen; });
  }
  return snapshot(cells_from);
}

RowsExtent SweepJob::flush_rows() {
  const std::lock_guard lock(mutex_);
  write_buffer();
  return written_;
}

void SweepJob::cancel() {
  cancel_ = true;
  const std::lock_guard lock(mutex_);
  if (state_ == SweepState::queued) {
    state_ = SweepState::cancelled;
    changed();
  }
}

void SweepJob::remove_rows_file() {
  std::error_code ignored;  // a writer still holding it writes on into the unlinked file
  std::filesystem::remove(rows_path_, ignored);
}

void SweepJob::run(SweepPoolOptions options) {
  {
    const std::lock_guard lock(mutex_);
    if (state_ != SweepState::queued) return;  // cancelled while queued
    state_ = SweepState::running;
    started_ = Clock::now();
    changed();
  }
  options.cancel = &cancel_;
  try {
    run_sweep_pool(sweep_, {0, sweep_.runs()}, options, [this](long long k, const SweepRow& row) { on_row(k, row); });
    finish(cancel_ ? SweepState::cancelled : SweepState::done, {});
  } catch (const std::exception& e) {
    finish(SweepState::failed, e.what());
  }
}

// One call at a time, in run order (run_sweep_pool's contract): the rows of a cell arrive together.
void SweepJob::on_row(long long k, const SweepRow& row) {
  const std::lock_guard lock(mutex_);
  buffer_.push_back(row);
  ++done_;
  if (buffer_.size() >= kRowBufferRows) write_buffer();
  cell_rows_.push_back(row);
  if ((k + 1) % static_cast<long long>(sweep_.seeds.size()) == 0) {
    cells_.push_back(aggregate_cell(std::move(cell_rows_)));
    cell_rows_.clear();
    changed();
  }
}

void SweepJob::write_buffer() {
  if (buffer_.empty() || !file_.is_open()) return;
  append_rows(file_, buffer_, rows_path_);
  written_.bytes += buffer_.size() * sizeof(SweepRow);
  written_.rows += static_cast<long long>(buffer_.size());
  buffer_.clear();
}

void SweepJob::finish(SweepState state, std::string error) {
  const std::lock_guard lock(mutex_);
  try {
    write_buffer();
  } catch (const std::exception& e) {
    if (state == SweepState::done) state = SweepState::failed, error = e.what();
  }
  file_.close();
  state_ = state;
  error_ = std::move(error);
  elapsed_final_s_ = std::chrono::duration<double>(Clock::now() - started_).count();
  changed();
}

void SweepJob::changed() {
  ++version_;
  changed_cv_.notify_all();
}

}  // namespace quadlab::server
