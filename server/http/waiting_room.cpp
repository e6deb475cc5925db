#include "waiting_room.hpp"

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <stdexcept>

namespace quadlab::server {

namespace {

constexpr int kTickMs = 50;  // deadlines are looked at this often

const std::string& timeout_response() {
  static const std::string r =
      error_response(ErrorCode::request_timeout, "Request Timeout", "the request did not arrive in time");
  return r;
}

const std::string& head_too_large_response() {
  static const std::string r = error_response(ErrorCode::headers_too_large, "Request Header Fields Too Large",
                                              "the request line and headers are over 32 KiB or 100 headers");
  return r;
}

}  // namespace

WaitingRoom::WaitingRoom(const ConnectionLimits& limits, Dispatch serve) : limits_(limits), serve_(std::move(serve)) {
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_ < 0 || wake_ < 0) throw std::runtime_error("waiting room: no epoll");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = wake_;
  ::epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &ev);
  thread_ = std::thread([this] { loop(); });
}

WaitingRoom::~WaitingRoom() {
  stop();
  ::close(wake_);
  ::close(epoll_);
}

void WaitingRoom::park(std::shared_ptr<Connection> c) {
  {
    std::lock_guard lock(mutex_);
    if (stopped_) return;  // c closes as it goes out of scope
    inbox_.push_back(std::move(c));
  }
  const std::uint64_t one = 1;
  (void)!::write(wake_, &one, sizeof one);
}

void WaitingRoom::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopped_) return;
    stopped_ = true;
  }
  stop_flag_ = true;
  const std::uint64_t one = 1;
  (void)!::write(wake_, &one, sizeof one);
  thread_.join();
  waiting_.clear();
  inbox_.clear();
}

void WaitingRoom::loop() {
  epoll_event events[64];
  while (!stop_flag_.load()) {
    const int n = ::epoll_wait(epoll_, events, 64, kTickMs);
    for (int i = 0; i < n; ++i) {
      if (events[i].data.fd == wake_) {
        std::uint64_t count;
        (void)!::read(wake_, &count, sizeof count);
        admit_inbox();
      } else {
        on_readable(events[i].data.fd);
      }
    }
    sweep_deadlines();
  }
}

void WaitingRoom::admit_inbox() {
  std::vector<std::shared_ptr<Connection>> arrived;
  {
    std::lock_guard lock(mutex_);
    arrived.swap(inbox_);
  }
  for (auto& c : arrived) {
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.fd = c->fd();
    if (::epoll_ctl(epoll_, EPOLL_CTL_ADD, c->fd(), &ev) != 0) continue;  // closes c
    buffered_ += c->unread().size();
    waiting_[c->fd()] = c;
    decide(c);  // what it already holds may be a whole request (a worker parked it mid-pipeline)
  }
}

void WaitingRoom::on_readable(int fd) {
  const auto it = waiting_.find(fd);
  if (it == waiting_.end()) return;
  const std::shared_ptr<Connection> c = it->second;
  const std::size_t before = c->unread().size();
  c->read_available(limits_.max_head_bytes + limits_.max_read_ahead_body + 1);
  buffered_ += c->unread().size() - before;
  decide(c);
}

void WaitingRoom::sweep_deadlines() {
  const auto now = ConnectionClock::now();
  std::vector<std::shared_ptr<Connection>> due;
  for (const auto& [fd, c] : waiting_)
    if (now >= c->deadline()) due.push_back(c);
  for (const auto& c : due) {
    if (c->lingering() || !c->request_started())
      remove(c->fd());  // lingered long enough, or idle past the keep-alive timeout: close
    else
      refuse(c, timeout_response());
  }
}

void WaitingRoom::decide(const std::shared_ptr<Connection>& c) {
  if (c->lingering()) {
    if (c->at_eof()) remove(c->fd());
    return;
  }
  const RequestHead head = scan_head(c->unread(), limits_);
  switch (head.state) {
    case RequestHead::State::too_large:
    case RequestHead::State::too_many_headers:
      return refuse(c, head_too_large_response());
    case RequestHead::State::incomplete:
      if (c->at_eof()) remove(c->fd());  // gone mid-head (or idle): nothing to answer
      return;
    case RequestHead::State::ready:
      break;
  }
  const bool body_here = c->unread().size() >= head.head_bytes + head.body_bytes;
  if (body_here || c->at_eof() || buffered_ > limits_.read_ahead_budget) {
    const std::shared_ptr<Connection> keep = c;
    remove(c->fd());
    serve_(keep);
  }
}

void WaitingRoom::refuse(const std::shared_ptr<Connection>& c, const std::string& response) {
  // One try: this thread waits for no client (a small answer fits any socket buffer it has not filled).
  if (!c->send_now(response)) return remove(c->fd());
  buffered_ -= c->unread().size();
  c->begin_linger();
}

void WaitingRoom::remove(int fd) {
  const auto it = waiting_.find(fd);
  if (it == waiting_.end()) return;
  ::epoll_ctl(epoll_, EPOLL_CTL_DEL, fd, nullptr);
  buffered_ -= it->second->unread().size();
  waiting_.erase(it);
}

}  // namespace quadlab::server
