#pragma once
// Every step of a session's current run (since the last reset or loop), from step 0: what
// GET /api/sessions/{id}/recording serves. The stream's ring keeps the newest steps of all runs for
// clients that lag; this keeps the oldest steps of this run, so a recording is always step 0..k-1
// without a gap. Past `capacity` steps it stops storing and only counts, which bounds its memory
// (capacity · sizeof(StepRecord), about 14 MB at the default 100 000 steps). Not thread-safe: the
// session guards it with its own mutex.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "frame_buffer.hpp"
#include "quadlab/compare.hpp"
#include "quadlab/simulate.hpp"

namespace quadlab::server {

// A copy of the run so far.
struct RunRecording {
  std::vector<StepRecord> steps;  // steps n = 0..steps.size()-1 of the run
  std::uint64_t total = 0;        // steps the run has had; more than steps.size() when truncated
  std::size_t capacity = 0;       // the bound it was kept under
  bool truncated() const { return total > steps.size(); }
};

class RunRecorder {
 public:
  explicit RunRecorder(std::size_t capacity) : capacity_(capacity) {}

  std::size_t capacity() const { return capacity_; }

  // A new run: the old one is forgotten (its allocation is kept for the next).
  void restart() {
    steps_.clear();
    total_ = 0;
  }

  void add(const StepRecord& r) {
    ++total_;
    if (steps_.size() >= capacity_) return;
    // Grow by doubling, but never past the bound (a plain push_back could reserve up to twice it).
    if (steps_.size() == steps_.capacity()) steps_.reserve(std::min(capacity_, std::max<std::size_t>(1024, 2 * steps_.size())));
    steps_.push_back(r);
  }

  RunRecording snapshot() const { return RunRecording{steps_, total_, capacity_}; }
  const std::vector<StepRecord>& steps() const { return steps_; }

 private:
  std::size_t capacity_;
  std::vector<StepRecord> steps_;
  std::uint64_t total_ = 0;
};

// A live run's row of the comparison table, over its first `steps` states (the last at time t).
struct FlownRow {
  std::size_t steps = 0;
  double t = 0.0;
  ComparisonRow row;
};

// The first `count` recorded steps as a trajectory to score (flown_row): the states z_0..z_m with
// m = min(count − 1, N), the controls between them and their references. count ≥ 1.
inline Trajectory flown_trajectory(std::span<const StepRecord> steps, int horizon, std::size_t count) {
  const std::size_t states = std::min({count, steps.size(), static_cast<std::size_t>(horizon) + 1});
  Trajectory tr;
  tr.t.reserve(states);
  tr.z.reserve(states);
  tr.z_des.reserve(states);
  tr.u.reserve(states);
  for (std::size_t n = 0; n < states; ++n) {
    tr.t.push_back(steps[n].t);
    tr.z.push_back(steps[n].z);
    tr.z_des.push_back(steps[n].z_des);
    if (n + 1 < states) tr.u.push_back(steps[n].u);
  }
  return tr;
}

}  // namespace quadlab::server
