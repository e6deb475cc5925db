#pragma once
// A cap on concurrent solves (docs/API.md, "Limits"), shared by three kinds of work:
//  - interactive: POST /api/runs and the first plan of POST /api/sessions, on request threads.
//    Past the cap they answer 429 at once instead of queueing work behind the CPU.
//  - background: a live session's re-solve after a PATCH (its PATCH was already answered). It
//    waits for a slot, as a waiter batch work yields to, until it is superseded.
//  - batch: sweep workers (server/sweep), which hold a slot per run and give it back at their next
//    run boundary whenever an interactive request waits.
// An interactive request that finds every slot taken while some are held by batch work waits up to
// kBatchYieldWait for a batch worker to yield, so a sweep never turns POST /api/runs into a 429.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

namespace quadlab::server {

class SolveGate {
 public:
  // Longer than one sweep run of the usual sizes (a 1000-step LQR run is well under 1 ms), short
  // enough that a refused request still hears 429 soon.
  static constexpr std::chrono::milliseconds kBatchYieldWait{250};

  explicit SolveGate(int limit) : limit_(limit < 1 ? 1 : limit) {}

  // A slot, held while alive; check ok() before working. Interactive: taken at once or refused.
  // Background (given stop): waits for one until stop() turns true (then ok() is false).
  class Slot {
   public:
    explicit Slot(SolveGate& gate) : gate_(gate), ok_(gate.enter_interactive()) {}
    Slot(SolveGate& gate, const std::function<bool()>& stop) : gate_(gate), ok_(gate.enter_background(stop)) {}
    ~Slot() {
      if (ok_) gate_.leave(false);
    }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    bool ok() const { return ok_; }

   private:
    SolveGate& gate_;
    bool ok_;
  };

  // A batch worker's share: before_run() before each run, the slot is given back when it dies.
  class BatchTurn {
   public:
    explicit BatchTurn(SolveGate& gate) : gate_(gate) {}
    ~BatchTurn() {
      if (held_) gate_.leave(true);
    }
    BatchTurn(const BatchTurn&) = delete;
    BatchTurn& operator=(const BatchTurn&) = delete;

    // Returns holding a slot: the one it had if nobody waits, else (after giving it to the waiter)
    // a new one once no interactive request waits. false if stop() turned true meanwhile.
    bool before_run(const std::function<bool()>& stop) {
      if (held_ && gate_.waiting_.load() == 0) return true;
      if (held_) gate_.leave(true);
      held_ = gate_.enter_batch(stop);
      return held_;
    }

   private:
    SolveGate& gate_;
    bool held_ = false;
  };

  int limit() const { return limit_; }
  int running() const { return running_.load(); }
  int batch() const { return batch_.load(); }  // slots held by batch work

  // The 429 for a request that found no slot (Retry-After: 1 is the caller's to set).
  std::string busy_message() const {
    return "already " + std::to_string(limit_) + " solves running (one per core); retry shortly";
  }

 private:
  bool try_enter() {
    int n = running_.load();
    while (n < limit_)
      if (running_.compare_exchange_weak(n, n + 1)) return true;
    return false;
  }

  bool enter_interactive() {
    if (try_enter()) return true;
    if (batch_.load() == 0) return false;  // all interactive: nobody will yield
    waiting_.fetch_add(1);
    std::unique_lock lock(mutex_);
    const bool ok = freed_.wait_for(lock, kBatchYieldWait, [this] { return try_enter(); });
    waiting_.fetch_sub(1);
    freed_.notify_all();  // batch workers wait for waiting_ to reach 0
    return ok;
  }

  bool enter_background(const std::function<bool()>& stop) {
    constexpr std::chrono::milliseconds kPoll{20};  // how soon a waiting solve sees stop()
    if (try_enter()) return true;
    waiting_.fetch_add(1);  // batch workers give their slots back at their next run boundary
    bool ok = false;
    {
      std::unique_lock lock(mutex_);
      while (!(ok = try_enter()) && !(stop && stop())) freed_.wait_for(lock, kPoll);
    }
    waiting_.fetch_sub(1);
    freed_.notify_all();
    return ok;
  }

  bool enter_batch(const std::function<bool()>& stop) {
    constexpr std::chrono::milliseconds kPoll{20};  // how soon a waiting worker sees stop()
    std::unique_lock lock(mutex_);
    for (;;) {
      if (stop && stop()) return false;
      if (waiting_.load() == 0) {
        batch_.fetch_add(1);  // before the slot: a waiter that sees the gate full then waits, never 429s
        if (try_enter()) return true;
        batch_.fetch_sub(1);
      }
      freed_.wait_for(lock, kPoll);
    }
  }

  void leave(bool batch) {
    running_.fetch_sub(1);
    if (batch) batch_.fetch_sub(1);
    // Under the lock, so a waiter between its check and its wait cannot miss this.
    const std::lock_guard lock(mutex_);
    freed_.notify_all();
  }

  const int limit_;
  std::atomic<int> running_{0};
  std::atomic<int> batch_{0};
  std::atomic<int> waiting_{0};  // interactive and background solves waiting for a batch worker to yield
  std::mutex mutex_;
  std::condition_variable freed_;
};

}  // namespace quadlab::server
