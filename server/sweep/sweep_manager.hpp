#pragma once
// The sweeps started over HTTP: a bounded registry, a queue, and the runner threads that run
// them one (or max_running) at a time on a pool sized to the cores, sharing the SolveGate with
// interactive solves (docs/API.md, "Sweeps"). Each server has its own rows folder, made at start
// and removed at shutdown.
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "api_limits.hpp"
#include "solve_gate.hpp"
#include "sweep_job.hpp"

namespace quadlab::server {

struct SweepManagerConfig {
  std::filesystem::path dir;  // where the per-server rows folder is made; empty: temp_directory_path()
  int max_kept = kMaxSweeps;  // sweeps kept in all; finished ones are evicted oldest first for a new one
  int max_running = kMaxRunningSweeps;  // sweeps running at once; the others wait, "queued"
  int jobs = 0;               // worker threads per running sweep; 0: the cores
  int worker_nice = 10;       // niceness added to sweep workers (live sessions win the CPU)
  SolveGate* gate = nullptr;  // shared with interactive solves (solve_gate.hpp)
};

class SweepManager {
 public:
  explicit SweepManager(SweepManagerConfig config);
  ~SweepManager();  // cancels every sweep, joins the runners, removes the rows folder
  SweepManager(const SweepManager&) = delete;
  SweepManager& operator=(const SweepManager&) = delete;

  // Registers and queues a sweep; null when max_kept sweeps are kept and none has finished.
  std::shared_ptr<SweepJob> create(Sweep sweep, std::shared_ptr<const SweepLabels> labels);
  std::shared_ptr<SweepJob> find(const std::string& id) const;
  // Cancels the sweep and removes it and its rows file, without waiting for its workers (they
  // stop before their next run); false for an unknown id.
  bool erase(const std::string& id);

  const SweepManagerConfig& config() const { return config_; }
  const std::filesystem::path& folder() const { return folder_; }
  int running() const;  // sweeps whose pool is running now (tests: a cancelled pool has stopped)

 private:
  void runner_loop();
  bool evict_one_finished();  // mutex_ held

  const SweepManagerConfig config_;
  const std::filesystem::path folder_;
  mutable std::mutex mutex_;
  std::condition_variable queued_cv_;
  std::map<std::string, std::shared_ptr<SweepJob>> jobs_;
  std::vector<std::string> order_;  // ids, oldest first
  std::deque<std::shared_ptr<SweepJob>> queue_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> runners_;
};

}  // namespace quadlab::server
