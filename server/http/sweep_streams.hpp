#pragma once
// The two streamed sweep responses (docs/API.md, "Sweeps"):
//  - GET /api/sweeps/{id}/events: progress at least every kSweepProgressEvery while running, a
//    `cell` per finished cell (a late subscriber first gets every cell so far), then `end`.
//  - GET /api/sweeps/{id}/rows: the rows so far, read from the rows file a few hundred lines at a
//    time by a chunked content provider, as a JSON array or as CSV.
#include <chrono>
#include <memory>

#include "httplib_include.hpp"
#include "sse.hpp"
#include "sweep_job.hpp"

namespace quadlab::server {

inline constexpr std::chrono::milliseconds kSweepProgressEvery{200};  // the contract says ≤ 250 ms

// Throws ApiError 503 stream_limit (with Retry-After) when `gate` has no place.
void serve_sweep_events(httplib::Response& res, std::shared_ptr<SweepJob> job, StreamGate& gate);

void serve_sweep_rows(httplib::Response& res, std::shared_ptr<SweepJob> job, bool csv);

}  // namespace quadlab::server
