#pragma once
// HTTP routes of the live sessions: /api/sessions, /api/sessions/{id}, .../commands, .../events.
#include "httplib_include.hpp"
#include "session_manager.hpp"

namespace quadlab::server {

class SolveGate;
class StreamGate;

void register_session_routes(httplib::Server& server, SessionManager& sessions, SolveGate& solves, StreamGate& streams);

}  // namespace quadlab::server
