#pragma once
// JSON of the sweeps the server runs (docs/API.md, "Sweeps"): their view, their events and the
// labels a SweepJob is given. Each cell aggregate carries "values", its place on the grid.
#include <memory>

#include <nlohmann/json.hpp>

#include "sweep_codec.hpp"
#include "sweep_job.hpp"

namespace quadlab::server {

// The grid's axes, for a SweepJob to keep.
std::shared_ptr<const SweepLabels> sweep_labels(const SweepRequest& request);

// A cell aggregate with "values": {path: value}.
nlohmann::json labelled_cell(const SweepLabels& labels, const CellAggregate& cell);

// {"runs", "cells": [labelled cells]}
nlohmann::json labelled_aggregates(const SweepLabels& labels, const std::vector<CellAggregate>& cells);

// GET /api/sweeps/{id}: {"id", "state", "done", "total", "elapsed_s", "eta_s", "axes",
// "aggregates", "error"?}; `snapshot` holds every finished cell (snapshot(0)).
nlohmann::json sweep_view_to_json(const SweepJob& job, const SweepSnapshot& snapshot);

// The progress event: {"done", "total", "elapsed_s", "eta_s", "state"}.
nlohmann::json sweep_progress_to_json(const SweepSnapshot& snapshot);

}  // namespace quadlab::server
