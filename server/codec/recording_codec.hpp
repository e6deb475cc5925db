#pragma once
// GET /api/sessions/{id}/recording as JSON or CSV (docs/API.md, "Live sessions"). Up to 100 000
// steps, so both are formatted by hand, as frames are, rather than built as a json tree.
#include <string>

#include "run_recording.hpp"

namespace quadlab::server {

// {"count", "total_steps", "truncated", "max_steps", "n": [...], "t": [...], "z": [[6]...],
//  "u": [[2]...], "z_des": [[6]...]}; non-finite numbers become null.
std::string recording_to_json(const RunRecording& recording);

// The CSV of POST /api/runs (kTrajectoryCsvHeader), one row per recorded step.
std::string recording_to_csv(const RunRecording& recording);

}  // namespace quadlab::server
