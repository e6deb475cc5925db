#pragma once
// A bounded ring of sequenced items: a session's log of the frames and solver notes its streams
// read (frame_buffer.hpp). The writer never waits for readers: when the ring is full the oldest
// item is overwritten, and a reader that was still behind it learns how many it missed. Memory is
// fixed at construction, so a slow or vanished client can never grow it. Not thread-safe: its
// owner guards it with its own mutex.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace quadlab::server {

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
