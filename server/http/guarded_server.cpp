#include "guarded_server.hpp"

#include <malloc.h>

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "waiting_room.hpp"

namespace quadlab::server {

namespace {

// The connection whose request this worker thread is serving (for the logger), and the pool of
// this thread (for process_and_close_socket, which httplib calls without one).
thread_local Connection* current_connection = nullptr;
thread_local ConnectionPool* current_pool = nullptr;
thread_local bool reject_connection = false;
thread_local ConnectionClock::time_point serving_since;
thread_local bool trim_after_request = false;

// A whole run's response is megabytes of JSON built from many small blocks. glibc keeps freed
// blocks in the arena of the thread that freed them, and 64 workers touch up to 16 arenas: four
// rounds of eight 7.4 MB runs left 812 MB resident, more each round, before the server trimmed
// after such responses (57 MB since; tests/load/response_memory.py).
constexpr std::size_t kTrimAfterBytes = std::size_t{1} << 20;

// httplib reads and writes a request through this: first what the waiting room read ahead, then
// the socket, never past the request's deadline or its byte limit.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(Connection& c, const std::atomic<bool>& stop) : c_(c), stop_(stop) {}

  bool is_readable() const override { return !c_.unread().empty() || c_.wait_readable(stop_); }
  bool is_writable() const override { return c_.wait_writable(stop_); }

  ssize_t read(char* ptr, size_t size) override {
    if (read_ >= c_.limits().max_request_bytes) return -1;
    size = std::min(size, c_.limits().max_request_bytes - read_);
    for (;;) {
      const std::string_view ahead = c_.unread();
      if (!ahead.empty()) {
        const std::size_t n = std::min(size, ahead.size());
        std::copy_n(ahead.data(), n, ptr);
        c_.consume(n);
        read_ += n;
        return static_cast<ssize_t>(n);
      }
      if (c_.at_eof()) return 0;
      c_.read_available(64 * 1024);  // kept for this request's next reads and the next request
      if (c_.unread().empty() && !c_.at_eof() && !c_.wait_readable(stop_)) return -1;  // deadline
    }
  }

  ssize_t write(const char* ptr, size_t size) override {
    return c_.send_all(std::string_view(ptr, size), stop_) ? static_cast<ssize_t>(size) : -1;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.peer_ip();
    port = c_.peer_port();
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip.clear();
    port = 0;
  }
  socket_t socket() const override { return c_.fd(); }

 private:
  Connection& c_;
  const std::atomic<bool>& stop_;
  std::size_t read_ = 0;
};

}  // namespace

// httplib's task queue for the accepted sockets, with the workers and the waiting room behind it.
class ConnectionPool final : public httplib::TaskQueue {
 public:
  ConnectionPool(GuardedServer& server, int threads)
      : server_(server), room_(server.limits(), [this](std::shared_ptr<Connection> c) { submit(std::move(c)); }) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
    server_.pool_ = this;
  }
  ~ConnectionPool() override { shutdown(); }

  // From the listener: one accepted socket. Past the connection cap it is refused right here.
  void enqueue(std::function<void()> accept) override {
    if (open_.fetch_add(1) >= server_.limits().max_connections) {
      current_pool = this;
      reject_connection = true;
      accept();  // process_and_close_socket: 503, close
      reject_connection = false;
      return;
    }
    push(std::move(accept));
  }

  void shutdown() override {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
    }
    stop_ = true;
    server_.pool_ = nullptr;
    room_.stop();
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  std::atomic<std::size_t>* open_counter() { return &open_; }
  std::size_t open() const { return open_.load(); }
  const std::atomic<bool>& stopping() const { return stop_; }

  // Serves requests on `c` while whole ones are here, then parks it (on this worker thread).
  void serve(std::shared_ptr<Connection> c) {
    const ConnectionLimits& limits = server_.limits();
    for (;;) {
      c->read_available(limits.max_head_bytes + limits.max_read_ahead_body + 1);
      const RequestHead head = scan_head(c->unread(), limits);
      const bool ready = head.state == RequestHead::State::ready &&
                         (c->unread().size() >= head.head_bytes + head.body_bytes || c->at_eof());
      if (!ready || stop_) break;  // the waiting room answers what is too large, late or gone
      const bool last = stop_ || c->requests_served() + 1 >= limits.max_requests_per_connection;
      if (!server_.serve_one(*c, last)) {
        c->begin_linger();
        break;
      }
      c->next_request();
    }
    if (!stop_ && !(c->at_eof() && c->unread().empty())) room_.park(std::move(c));
  }

 private:
  void submit(std::shared_ptr<Connection> c) {
    push([this, c = std::move(c)]() mutable { serve(std::move(c)); });
  }

  void push(std::function<void()> job) {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(job));
    }
    cv_.notify_one();
  }

  void work() {
    current_pool = this;
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping, and every accepted socket has been seen
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();
    }
  }

  GuardedServer& server_;
  std::atomic<std::size_t> open_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  WaitingRoom room_;  // last: stopped (in shutdown) before the workers it hands connections to
};

GuardedServer::GuardedServer(int threads, ConnectionLimits limits) : threads_(threads), limits_(limits) {
  new_task_queue = [this] { return new ConnectionPool(*this, threads_); };
  httplib::Server::set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    // After a request that could not be read (400, 413, 414) the rest of the stream cannot be
    // trusted to start a request either.
    const bool unreadable = res.status == 400 || res.status == 413 || res.status == 414;
    if (current_connection != nullptr && (unreadable || res.get_header_value("Connection") == "close"))
      current_connection->close_after = true;
    trim_after_request = res.body.size() >= kTrimAfterBytes;
    if (access_log_) access_log_(req, res);
  });
}

GuardedServer::~GuardedServer() = default;

GuardedServer& GuardedServer::set_logger(httplib::Logger logger) {
  access_log_ = std::move(logger);
  return *this;
}

std::size_t GuardedServer::open_connections() const {
  const ConnectionPool* pool = pool_.load();
  return pool == nullptr ? 0 : pool->open();
}

ConnectionClock::time_point GuardedServer::request_started() { return serving_since; }

bool GuardedServer::serve_one(Connection& c, bool last) {
  ConnectionStream stream(c, current_pool->stopping());
  serving_since = ConnectionClock::now();
  current_connection = &c;
  bool connection_closed = false;
  const bool written = process_request(stream, last, connection_closed, nullptr);
  current_connection = nullptr;
  if (trim_after_request) {  // the request and response are gone now: give their pages back
    trim_after_request = false;
    ::malloc_trim(0);
  }
  return written && !connection_closed && !c.close_after && !last;
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  ConnectionPool* pool = current_pool;
  auto c = std::make_shared<Connection>(sock, pool->open_counter(), limits_);
  if (reject_connection) {
    c->send_now(error_response(ErrorCode::connection_limit, "Service Unavailable", "too many open connections"));
    return false;
  }
  pool->serve(std::move(c));
  return true;
}

}  // namespace quadlab::server
