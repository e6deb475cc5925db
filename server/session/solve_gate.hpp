#pragma once
// A cap on concurrent solves on request threads (POST /api/runs, and the first plan of POST
// /api/sessions): past it they answer 429 at once instead of queueing work behind the CPU
// (docs/API.md, too_many_requests).
#include <atomic>
#include <string>

namespace quadlab::server {

class SolveGate {
 public:
  explicit SolveGate(int limit) : limit_(limit < 1 ? 1 : limit) {}

  // Holds one of the slots while alive; check ok() before working.
  class Slot {
   public:
    explicit Slot(SolveGate& gate) : gate_(gate), ok_(gate.enter()) {}
    ~Slot() {
      if (ok_) gate_.running_.fetch_sub(1);
    }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    bool ok() const { return ok_; }

   private:
    SolveGate& gate_;
    bool ok_;
  };

  int limit() const { return limit_; }

  // The 429 for a request that found no slot (Retry-After: 1 is the caller's to set).
  std::string busy_message() const {
    return "already " + std::to_string(limit_) + " solves running (one per core); retry shortly";
  }

 private:
  bool enter() {
    int n = running_.load();
    while (n < limit_)
      if (running_.compare_exchange_weak(n, n + 1)) return true;
    return false;
  }

  const int limit_;
  std::atomic<int> running_{0};
};

}  // namespace quadlab::server
