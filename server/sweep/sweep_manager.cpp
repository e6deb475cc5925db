#include "sweep_manager.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <limits>

#include "random_id.hpp"

namespace quadlab::server {

namespace {

// <dir>/quadlab-sweeps-<pid>-<n>: several servers in one process (the API tests) never share one.
std::filesystem::path make_folder(const std::filesystem::path& dir) {
  static std::atomic<int> servers{0};
  const std::filesystem::path parent = dir.empty() ? std::filesystem::temp_directory_path() : dir;
  const std::filesystem::path folder =
      parent / ("quadlab-sweeps-" + std::to_string(::getpid()) + "-" + std::to_string(servers.fetch_add(1)));
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace

SweepManager::SweepManager(SweepManagerConfig config) : config_(std::move(config)), folder_(make_folder(config_.dir)) {
  for (int i = 0; i < std::max(1, config_.max_running); ++i) runners_.emplace_back([this] { runner_loop(); });
}

SweepManager::~SweepManager() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& [id, job] : jobs_) job->cancel();
    queued_cv_.notify_all();
  }
  for (std::thread& t : runners_) t.join();
  std::error_code ignored;
  std::filesystem::remove_all(folder_, ignored);
}

std::shared_ptr<SweepJob> SweepManager::create(Sweep sweep, std::shared_ptr<const SweepLabels> labels) {
  const std::lock_guard lock(mutex_);
  if (static_cast<int>(jobs_.size()) >= config_.max_kept && !evict_one_finished()) return nullptr;
  const std::string id = random_id('w');
  auto job = std::make_shared<SweepJob>(id, std::move(sweep), std::move(labels), folder_ / (id + ".rows"));
  jobs_.emplace(id, job);
  order_.push_back(id);
  queue_.push_back(job);
  queued_cv_.notify_one();
  return job;
}

std::shared_ptr<SweepJob> SweepManager::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

bool SweepManager::erase(const std::string& id) {
  std::shared_ptr<SweepJob> job;
  {
    const std::lock_guard lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) return false;
    job = std::move(it->second);
    jobs_.erase(it);
    order_.erase(std::find(order_.begin(), order_.end(), id));
    std::erase(queue_, job);
  }
  job->cancel();
  job->remove_rows_file();
  return true;
}

int SweepManager::running() const {
  const std::lock_guard lock(mutex_);
  return running_;
}

void SweepManager::runner_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    queued_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const std::shared_ptr<SweepJob> job = std::move(queue_.front());
    queue_.pop_front();
    ++running_;
    lock.unlock();
    SweepPoolOptions options;
    options.jobs = config_.jobs;
    options.gate = config_.gate;
    options.worker_nice = config_.worker_nice;
    job->run(options);
    lock.lock();
    --running_;
  }
}

bool SweepManager::evict_one_finished() {
  for (auto it = order_.begin(); it != order_.end(); ++it) {
    const auto job = jobs_.find(*it);
    if (!finished(job->second->snapshot(std::numeric_limits<std::size_t>::max()).state)) continue;
    job->second->remove_rows_file();
    jobs_.erase(job);
    order_.erase(it);
    return true;
  }
  return false;
}


}  // namespace quadlab::server
