#pragma once
// Server-sent event streams: the caps on open streams, the opener that session and sweep streams
// share, and GET /api/sessions/{id}/events, a session's text/event-stream (docs/API.md, "Live sessions").
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "httplib_include.hpp"
#include "session.hpp"

namespace quadlab::server {

inline constexpr int kMaxFramesPerSecond = 60;

// Caps on open event streams, per target (a session or a sweep) and in all. Each holds a worker thread while open, so the total stays below the
// worker count and REST calls are always answered (docs/API.md, "Limits").
class StreamGate {
 public:
  StreamGate(int max_total, int max_per_target) : max_total_(max_total), max_per_target_(max_per_target) {}
  int max_total() const { return max_total_; }
  int max_per_target() const { return max_per_target_; }
  int open() const { return open_.load(); }

  // Takes one place for a stream of a target (a session, a sweep) that has `target_streams` open
  // already; false when a cap is reached.
  bool enter(int target_streams);
  void leave() { open_.fetch_sub(1); }

 private:
  const int max_total_;
  const int max_per_target_;
  std::atomic<int> open_{0};
};

// Appends one event ("event:", "id:" when given, "data:" and the blank line); `data` is one line.
void append_event(std::string& out, const char* event, const std::string& data, const std::string* id = nullptr);

// Takes a place in `gate` for a stream of a target (`what`: "session", "sweep") that has
// `target_streams` open, or throws ApiError 503 stream_limit (with Retry-After set on `res`).
void enter_or_refuse(httplib::Response& res, StreamGate& gate, int target_streams, const char* what);

// Makes `res` a text/event-stream whose chunks `provider` writes, uncached and unbuffered by proxies.
void set_event_stream(httplib::Response& res, httplib::ContentProviderWithoutLength provider);

// Opens an event stream on `res`: takes a place in `gate` (enter_or_refuse), builds the stream with
// make() — a shared_ptr to a type with `bool pump(httplib::DataSink&)` that takes the place over and
// gives it back when destroyed — and hands its pump to the response. The provider, and with it the
// stream, lives as long as the response does, so a client that vanishes frees its place however
// the connection ends.
template <class Make>
void open_event_stream(httplib::Response& res, StreamGate& gate, int target_streams, const char* what, Make make) {
  enter_or_refuse(res, gate, target_streams, what);
  decltype(make()) stream;
  try {
    stream = make();
  } catch (...) {
    gate.leave();
    throw;
  }
  set_event_stream(res, [stream](std::size_t, httplib::DataSink& sink) { return stream->pump(sink); });
}

// Makes `res` stream `session`'s events, resuming after the frame id `last_event_id` when given.
// The stream holds the session alive and counts as one of its open streams until it ends. Throws
// ApiError 503 stream_limit (with Retry-After) when `gate` has no place.
void serve_events(httplib::Response& res, std::shared_ptr<Session> session, std::optional<std::uint64_t> last_event_id,
                  StreamGate& gate);

}  // namespace quadlab::server
