#pragma once
// GET /api/sessions/{id}/events: a session's text/event-stream (docs/API.md, "Live sessions").
#include <cstdint>
#include <memory>
#include <optional>

// session.hpp (Eigen) before httplib.h: see session_routes.hpp.
#include "session.hpp"

#include <httplib.h>

namespace quadlab::server {

inline constexpr int kMaxFramesPerSecond = 60;

// Makes `res` stream `session`'s events, resuming after the frame id `last_event_id` when given.
// The stream holds the session alive and counts as one of its open streams until it ends.
void serve_events(httplib::Response& res, std::shared_ptr<Session> session, std::optional<std::uint64_t> last_event_id);

}  // namespace quadlab::server
