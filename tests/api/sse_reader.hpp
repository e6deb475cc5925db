#pragma once
// A test-side EventSource: reads a text/event-stream on a thread of its own with httplib's
// content receiver, parses it into events, and lets the test wait for what it expects.
//
//   SseReader events(server, "/api/sessions/" + id + "/events");
//   ASSERT_TRUE(events.wait_for([](const auto& evs) { return count(evs, "frame") >= 10; }));
//   events.stop();  // closes the connection, as a browser tab going away would
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server_fixture.hpp"

namespace quadlab::test {

struct SseEvent {
  std::string event = "message";
  std::string id;
  std::string data;
  std::chrono::steady_clock::time_point at;

  nlohmann::json json() const { return nlohmann::json::parse(data); }
};

class SseReader {
 public:
  using Events = std::vector<SseEvent>;

  SseReader(const TestServer& server, std::string path, httplib::Headers headers = {})
      : cli_(server.client()), path_(std::move(path)), headers_(std::move(headers)) {
    cli_.set_read_timeout(10);
    thread_ = std::thread([this] { run(); });
  }
  ~SseReader() { stop(); }
  SseReader(const SseReader&) = delete;
  SseReader& operator=(const SseReader&) = delete;

  // Waits until pred(events so far) holds; false on timeout.
  bool wait_for(const std::function<bool(const Events&)>& pred,
                std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return pred(events_) || ended_; }) && pred(events_);
  }

  Events events() const {
    std::lock_guard lock(mutex_);
    return events_;
  }

  int status() const { return status_.load(); }

  // Waits until the server ends the response; true when it did so cleanly (the chunked body's
  // last chunk, httplib::Error::Success) before the timeout and without stop() being called.
  bool wait_until_ended(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return ended_; }) && !stopped_by_us_ &&
           end_error_ == httplib::Error::Success;
  }
  bool ended() const {
    std::lock_guard lock(mutex_);
    return ended_;
  }

  // Drops the connection (the receiver refuses the next chunk, and the socket is shut).
  void stop() {
    stopping_ = true;
    cli_.stop();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    const auto result = cli_.Get(
        path_.c_str(), headers_,
        [this](const httplib::Response& res) {
          status_ = res.status;
          return !stopping_.load();
        },
        [this](const char* data, std::size_t n) {
          if (stopping_) return false;
          feed(std::string(data, n));
          return !stopping_.load();
        });
    std::lock_guard lock(mutex_);
    end_error_ = result.error();
    stopped_by_us_ = stopping_.load();
    ended_ = true;
    changed_.notify_all();
  }

  // Events end at a blank line; "field: value" lines; lines starting with ':' are comments.
  void feed(const std::string& chunk) {
    buffer_ += chunk;
    std::size_t end;
    while ((end = buffer_.find("\n\n")) != std::string::npos) {
      const std::string block = buffer_.substr(0, end);
      buffer_.erase(0, end + 2);
      SseEvent ev;
      ev.at = std::chrono::steady_clock::now();
      bool any = false;
      std::size_t pos = 0;
      while (pos <= block.size()) {
        std::size_t nl = block.find('\n', pos);
        if (nl == std::string::npos) nl = block.size();
        const std::string line = block.substr(pos, nl - pos);
        pos = nl + 1;
        if (line.empty() || line[0] == ':') continue;
        const std::size_t colon = line.find(':');
        const std::string field = line.substr(0, colon);
        std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
        if (!value.empty() && value[0] == ' ') value.erase(0, 1);
        if (field == "event") ev.event = value, any = true;
        else if (field == "id") ev.id = value;
        else if (field == "data") ev.data += (ev.data.empty() ? "" : "\n") + value, any = true;
      }
      if (!any) continue;  // retry: or a comment
      std::lock_guard lock(mutex_);
      events_.push_back(std::move(ev));
      changed_.notify_all();
    }
  }

  httplib::Client cli_;
  std::string path_;
  httplib::Headers headers_;
  std::string buffer_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> status_{0};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Events events_;
  bool ended_ = false;
  bool stopped_by_us_ = false;
  httplib::Error end_error_ = httplib::Error::Unknown;
  std::thread thread_;
};

inline int count(const SseReader::Events& events, const std::string& name) {
  int n = 0;
  for (const SseEvent& e : events) n += e.event == name ? 1 : 0;
  return n;
}

inline std::vector<SseEvent> of(const SseReader::Events& events, const std::string& name) {
  std::vector<SseEvent> out;
  for (const SseEvent& e : events)
    if (e.event == name) out.push_back(e);
  return out;
}

// Every step of the stream's frame events, in order.
inline std::vector<nlohmann::json> steps_of(const SseReader::Events& events) {
  std::vector<nlohmann::json> steps;
  for (const SseEvent& e : of(events, "frame")) {
    const nlohmann::json frame = e.json();  // a range-for over e.json()["steps"] would outlive the temporary
    for (const nlohmann::json& s : frame["steps"]) steps.push_back(s);
  }
  return steps;
}

}  // namespace quadlab::test
