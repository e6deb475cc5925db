// One live stream, in cpp-httplib's example/ssesvr.cc pattern: the chunked content provider is
// called again and again on the connection's worker thread; each call waits on the session's
// condition variable (with a timeout), copies out what is new, and writes it with no lock held.
// A client that reads slowly only ever stalls its own worker; the simulation writes into a bounded
// ring and never waits for it.
#include "sse.hpp"

#include <chrono>
#include <string>

#include "api_error.hpp"
#include "session_codec.hpp"

namespace quadlab::server {

namespace {

constexpr auto kFrameInterval = std::chrono::microseconds(1'000'000 / kMaxFramesPerSecond);
constexpr auto kStatusInterval = std::chrono::seconds(1);   // status at least this often
constexpr auto kHeartbeatInterval = std::chrono::seconds(15);  // a comment, for proxies that time out idle-looking streams

class EventStream {
 public:
  // Takes over the place `gate` gave this stream.
  EventStream(std::shared_ptr<Session> session, std::optional<std::uint64_t> last_event_id, StreamGate& gate)
      : session_(std::move(session)), gate_(gate), cursor_(session_->open_cursor(last_event_id)) {
    session_->stream_opened();
  }
  ~EventStream() {
    session_->stream_closed();
    gate_.leave();
  }
  EventStream(const EventStream&) = delete;
  EventStream& operator=(const EventStream&) = delete;

  // One call of the content provider: false ends the response (the client is gone).
  bool pump(httplib::DataSink& sink) {
    std::string out;
    if (first_) {
      first_ = false;
      out += "retry: 1000\n\n";  // EventSource reconnects after 1 s, sending Last-Event-ID
    }
    // At most one frame per kFrameInterval: the steps in between gather in the session's ring.
    const bool status_due = SessionClock::now() >= next_status_;
    StreamBatch batch;
    session_->wait_events(cursor_, next_frame_, std::min(next_status_, next_heartbeat_), status_due, batch);
    if (batch.closed) {  // deleted or reaped: end the response cleanly
      sink.done();
      return true;
    }
    for (const Note& n : batch.notes) append_event(out, note_event_name(n), note_event_data(n));
    if (batch.plan) append_event(out, "plan", plan_event_data(*batch.plan, batch.plan_revision));
    if (batch.status) {
      append_event(out, "status", status_to_json(*batch.status).dump());
      next_status_ = SessionClock::now() + kStatusInterval;
    }
    if (!batch.steps.empty()) {
      const std::string id = std::to_string(batch.steps.back().seq);
      append_event(out, "frame", frame_event_data(batch.steps, batch.dropped), &id);
      next_frame_ = SessionClock::now() + kFrameInterval;
    }
    if (SessionClock::now() >= next_heartbeat_) {
      out += ": keep-alive\n\n";
      next_heartbeat_ = SessionClock::now() + kHeartbeatInterval;
    }
    if (out.empty()) return true;
    return sink.write(out.data(), out.size());
  }

 private:
  std::shared_ptr<Session> session_;
  StreamGate& gate_;
  StreamCursor cursor_;
  bool first_ = true;
  SessionClock::time_point next_frame_ = SessionClock::now();
  SessionClock::time_point next_status_ = SessionClock::now() + kStatusInterval;
  SessionClock::time_point next_heartbeat_ = SessionClock::now() + kHeartbeatInterval;
};

}  // namespace

void append_event(std::string& out, const char* event, const std::string& data, const std::string* id) {
  out += "event: ";
  out += event;
  out += '\n';
  if (id != nullptr) {
    out += "id: ";
    out += *id;
    out += '\n';
  }
  out += "data: ";
  out += data;  // single-line JSON: no newline to split into several data: lines
  out += "\n\n";
}

bool StreamGate::enter(int target_streams) {
  if (target_streams >= max_per_target_) return false;
  int n = open_.load();
  while (n < max_total_)
    if (open_.compare_exchange_weak(n, n + 1)) return true;
  return false;
}

void enter_or_refuse(httplib::Response& res, StreamGate& gate, int target_streams, const char* what) {
  if (gate.enter(target_streams)) return;
  res.set_header("Retry-After", "5");
  throw ApiError(ErrorCode::stream_limit,
                 "at most " + std::to_string(gate.max_per_target()) + " streams per " + what + " and " +
                     std::to_string(gate.max_total()) + " in all are open at once; close one or retry");
}

void set_event_stream(httplib::Response& res, httplib::ContentProviderWithoutLength provider) {
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider("text/event-stream", std::move(provider));
}

void serve_events(httplib::Response& res, std::shared_ptr<Session> session, std::optional<std::uint64_t> last_event_id,
                  StreamGate& gate) {
  const int open = session->streams();
  open_event_stream(res, gate, open, "session",
                    [&] { return std::make_shared<EventStream>(std::move(session), last_event_id, gate); });
}

}  // namespace quadlab::server
