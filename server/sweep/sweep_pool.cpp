#include "sweep_pool.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>
#include <vector>

namespace quadlab::server {

namespace {

// Linux keeps a niceness per thread: PRIO_PROCESS with a thread id changes only that thread.
// Raising one's own niceness needs no privilege; a failure just leaves the thread as it was.
void lower_this_thread(int nice) {
  if (nice > 0) ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), ::getpriority(PRIO_PROCESS, 0) + nice);
}

}  // namespace

long long run_sweep_pool(const Sweep& sweep, RunRange range, const SweepPoolOptions& options,
                         const std::function<void(long long, const SweepRow&)>& on_row,
                         const std::function<void(const SweepProgress&)>& on_progress) {
  const long long total = std::max(0LL, range.end - range.begin);
  int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = static_cast<int>(std::clamp<long long>(jobs, 1, std::max(1LL, total)));
  // Chunks small enough to balance the threads, large enough that a worker rarely re-plans a cell.
  const long long chunk = std::clamp<long long>(total / (16LL * jobs), 1, 64);

  std::atomic<long long> next{range.begin};
  std::atomic<long long> done{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards the fields below and serializes on_row
  std::condition_variable finished;
  int running = jobs;
  std::exception_ptr error;
  std::map<long long, std::vector<SweepRow>> pending;  // finished chunks by first run, not yet delivered
  long long delivered = range.begin;                    // the next run to hand to on_row

  const std::function<bool()> stop = [&] {
    return failed.load(std::memory_order_relaxed) ||
           (options.cancel && options.cancel->load(std::memory_order_relaxed));
  };
  const auto worker = [&] {
    lower_this_thread(options.worker_nice);
    PlanCache cache;
    std::vector<SweepRow> rows;
    std::optional<SolveGate::BatchTurn> turn;  // released before the worker counts itself out
    if (options.gate) turn.emplace(*options.gate);
    // Asked before each run: stop, or wait for (and hold) a turn in the gate.
    const std::function<bool()> stop_or_wait = [&] { return stop() || (turn && !turn->before_run(stop)); };
    try {
      for (;;) {
        const long long begin = next.fetch_add(chunk);
        if (begin >= range.end || stop()) break;
        const RunRange part{begin, std::min(range.end, begin + chunk)};
        rows.clear();
        run_sweep_range(sweep, part, cache, [&](long long, const SweepRow& row) {
          rows.push_back(row);
          done.fetch_add(1, std::memory_order_relaxed);
        }, stop_or_wait);
        const std::lock_guard lock(mutex);
        pending.emplace(begin, rows);
        // Deliver every chunk that is now contiguous with what went out; a cut-short chunk (cancel)
        // ends delivery there.
        for (auto it = pending.begin(); it != pending.end() && it->first == delivered; it = pending.erase(it)) {
          for (std::size_t i = 0; i < it->second.size(); ++i) on_row(delivered + static_cast<long long>(i), it->second[i]);
          const long long want = std::min(range.end, it->first + chunk) - it->first;
          if (static_cast<long long>(it->second.size()) < want) {
            delivered += static_cast<long long>(it->second.size());
            pending.clear();
            break;
          }
          delivered += want;
        }
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
    turn.reset();
    const std::lock_guard lock(mutex);
    if (--running == 0) finished.notify_all();
  };

  const auto t0 = std::chrono::steady_clock::now();
  const auto report = [&] {
    if (!on_progress) return;
    SweepProgress p;
    p.done = done.load();
    p.total = total;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.eta_s = p.done > 0 ? p.elapsed_s * static_cast<double>(total - p.done) / static_cast<double>(p.done) : 0.0;
    on_progress(p);
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(jobs));
  for (int i = 0; i < jobs; ++i) threads.emplace_back(worker);
  {
    std::unique_lock lock(mutex);
    while (running > 0) {
      if (finished.wait_for(lock, options.progress_every, [&] { return running == 0; })) break;
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  report();
  return delivered - range.begin;
}

}  // namespace quadlab::server
