#pragma once
// Live sessions as JSON (docs/API.md, "Live sessions"): the view, the events a stream sends, and
// the bodies of PATCH and commands. Frames are the hot path (every stream, up to 60 a second), so
// they are formatted by hand.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "flight_plan.hpp"
#include "frame_buffer.hpp"
#include "run_recording.hpp"
#include "session_types.hpp"

namespace quadlab::server {

nlohmann::json view_to_json(const SessionView& view);

// The `plan` event, announced under `revision`.
std::string plan_event_data(const FlightPlan& plan, std::uint64_t revision);

// {"steps": [{"n", "t", "z", "u", "z_des"}...], "dropped": d}; non-finite numbers become null.
std::string frame_event_data(const std::vector<StepRecord>& steps, std::uint64_t dropped);

// {"status", "t", "step", "speed", "realtime_factor", "revision"}
nlohmann::json status_to_json(const StatusSnapshot& status);

// GET .../metrics: {"steps", "t", "metrics": the comparison row (compare_codec.hpp)}; with no step
// yet {"steps": 0, "t": 0, "metrics": null}.
nlohmann::json flown_row_to_json(const std::optional<FlownRow>& row);

// A note as an SSE event: its name (`solver` or `error`) and data.
const char* note_event_name(const Note& note);
std::string note_event_data(const Note& note);

// Session bodies: "speed" within kMinSpeed..kMaxSpeed; {"action", "impulse"?}. Throw ApiError 422
// naming the field.
double read_speed(const nlohmann::json& v);
SessionCommand read_command(const nlohmann::json& body);

}  // namespace quadlab::server
