#pragma once
// JSON ↔ sweeps (docs/README "Sweeps"): the sweep document, its rows (JSON lines and CSV) and its
// aggregates. The CLI and any HTTP route read sweeps through parse_sweep only.
//
//   {"base": {...partial spec}, "grid": {"controller.R": [[1, 1], [10, 10]], "model.mass": [0.5, 1]},
//    "seeds": 20 | [3, 7, 11], "success_tolerance": 0.1, "lost_distance": 10}
//
// Cells are the grid's combinations in row-major order over the paths sorted by name (the last
// path varies fastest): above, cell 0 is (R = [1, 1], mass 0.5), cell 1 (R = [1, 1], mass 1), ...
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api_error.hpp"
#include "api_limits.hpp"
#include "quadlab/sweep.hpp"

namespace quadlab::server {

// Size limits (kMaxSweepCells, kMaxSweepSeeds, kMaxSweepRuns, kMaxSweepSteps): api_limits.hpp.

struct GridAxis {
  std::string path;                   // "controller.Q[0]"
  std::vector<nlohmann::json> values;
};

struct SweepRequest {
  Sweep sweep;
  std::vector<GridAxis> axes;  // sorted by path; cell c's value index on axis a: see cell_values
};

// A running sweep's labels, kept as parsed (a SweepJob holds them unseen) and encoded when served.
struct SweepLabels {
  std::vector<GridAxis> axes;
  std::size_t cells = 0;
};

// Throws ApiError 422 naming the field: "base.controller.R[1]", "grid[\"controller.Qx\"]",
// "grid[\"model.mass\"][2]", "seeds[3]", "seeds", "grid"...
SweepRequest parse_sweep(const nlohmann::json& document);

// {"controller.R": [1, 1], "model.mass": 0.5}: the grid values of cell c.
nlohmann::json cell_values(const std::vector<GridAxis>& axes, int cell);
nlohmann::json cell_values(const SweepRequest& request, int cell);

// One row as a JSON object (docs: "Rows"); +∞ metrics as null. row_from_json reads it back exactly
// (null as +∞) and throws ApiError naming `path` for anything else.
nlohmann::json row_to_json(const SweepRow& row);
SweepRow row_from_json(const nlohmann::json& v, const std::string& path);
// The JSON-lines line (no newline) and the CSV header and row (numbers shortest round-trip, "inf").
std::string row_to_json_line(const SweepRow& row);
std::string rows_csv_header();
std::string row_to_csv(const SweepRow& row);

// {"runs": R, "cells": [{"cell", "runs", "lost", "successes", "success_rate",
//   "cost": {"mean", "p50", "p95", "max"}, "max_position_error": {...}, ...}, ...]}
nlohmann::json aggregates_to_json(const std::vector<CellAggregate>& cells);
// One cell of that list.
nlohmann::json cell_aggregate_to_json(const CellAggregate& cell);

}  // namespace quadlab::server
