#pragma once
// The JSON of live sessions' events (docs/API.md, "Live sessions"). Frames are the hot path (every
// stream, up to 60 a second), so they are formatted by hand; plans are serialized once per solve.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "frame_buffer.hpp"
#include "session.hpp"

namespace quadlab::server {

// The `plan` event's object without its opening `{"revision":R,` (the revision it is announced
// under can change after the solve: a speed-only PATCH re-announces the same plan).
std::string plan_event_tail(const FlightPlan& plan);

// {"steps": [{"n", "t", "z", "u", "z_des"}...], "dropped": d}; non-finite numbers become null.
std::string frame_event_data(const std::vector<StepRecord>& steps, std::uint64_t dropped);

// {"status", "t", "step", "speed", "realtime_factor", "revision"}
nlohmann::json status_to_json(const StatusSnapshot& status);

const char* controller_name(ControllerType type);

}  // namespace quadlab::server
