#pragma once
// A bounded ring of sequenced items: the per-session log a stream reads frames (and solver notes)
// from. The writer never waits for readers: when the ring is full the oldest item is overwritten,
// and a reader that was still behind it learns how many it missed. Memory is fixed at
// construction, so a slow or vanished client can never grow it. Not thread-safe: the session
// guards it with its own mutex.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "quadlab/ilqr.hpp"
#include "quadlab/types.hpp"

namespace quadlab::server {

// One simulated step as the `frame` event shows it: state z_n, the control u_n applied at it, and
// the reference z_des,n. `seq` counts every step the session ever ran (it keeps growing across
// reset and loop, where n starts again at 0; until then seq = n), so it is the SSE `id:` a
// reconnect resumes from.
struct StepRecord {
  std::uint64_t seq = 0;
  int n = 0;
  double t = 0.0;  // s, n·dt
  Vec6 z = Vec6::Zero();
  Vec2 u = Vec2::Zero();
  Vec6 z_des = Vec6::Zero();
};

// A non-frame event kept for streams: a `solver` iteration of a re-solve, or an `error`.
enum class NoteKind { solver, error };

struct Note {
  std::uint64_t seq = 0;
  NoteKind kind = NoteKind::solver;
  std::uint64_t revision = 0;  // the session revision it belongs to
  IterationInfo iteration;     // solver
  std::string message;         // error
};

template <class T>  // T has a std::uint64_t `seq`
class BoundedRing {
 public:
  explicit BoundedRing(std::size_t capacity) : items_(capacity) {}

  std::size_t capacity() const { return items_.size(); }
  // The seq the next push receives (the first is 0).
  std::uint64_t next_seq() const { return next_; }
  std::uint64_t oldest_seq() const { return next_ - count_; }

  // Stamps item with the next seq and stores it, overwriting the oldest when full.
  void push(T item) {
    item.seq = next_;
    items_[next_ % items_.size()] = std::move(item);
    ++next_;
    if (count_ < items_.size()) ++count_;
  }

  // Appends to out every retained item with seq ≥ from, oldest first, and returns how many items
  // in [from, oldest retained) were overwritten before this reader got them.
  std::uint64_t read_from(std::uint64_t from, std::vector<T>& out) const {
    const std::uint64_t oldest = oldest_seq();
    const std::uint64_t dropped = from < oldest ? oldest - from : 0;
    for (std::uint64_t s = from < oldest ? oldest : from; s < next_; ++s) out.push_back(items_[s % items_.size()]);
    return dropped;
  }

 private:
  std::vector<T> items_;
  std::uint64_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace quadlab::server
