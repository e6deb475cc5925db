// Sweeps as JSON. A grid value is read into the base spec at its path as merge_spec reads any
// partial spec (sweep_grid.hpp), so every value passes the same validation as a spec sent to
// POST /api/runs, and its errors are re-named under grid["path"][i].
#include "sweep_codec.hpp"

#include <set>
#include <variant>

#include "json_fields.hpp"
#include "number_format.hpp"
#include "spec_codec.hpp"
#include "sweep_grid.hpp"
#include "sweep_row_fields.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

namespace {

std::string prefixed(const std::string& prefix, const std::string& field) {
  return field.empty() ? prefix : prefix + "." + field;
}

std::vector<std::uint64_t> parse_seeds(const json& v) {
  std::vector<std::uint64_t> seeds;
  if (v.is_array()) {
    if (v.empty()) throw invalid_field("seeds", "must list at least one seed");
    if (v.size() > static_cast<std::size_t>(kMaxSweepSeeds))
      throw invalid_field("seeds", "may list at most " + std::to_string(kMaxSweepSeeds) + " seeds");
    std::set<std::uint64_t> seen;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::uint64_t s = f::unsigned_integer(v[i], f::element("seeds", i));
      if (!seen.insert(s).second) throw invalid_field(f::element("seeds", i), "repeats seed " + std::to_string(s));
      seeds.push_back(s);
    }
    return seeds;
  }
  const int n = f::integer(v, "seeds");
  if (n < 1 || n > kMaxSweepSeeds)
    throw invalid_field("seeds", "must be a count from 1 to " + std::to_string(kMaxSweepSeeds) + " or a list of seeds");
  for (int s = 1; s <= n; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
  return seeds;
}

double positive(const json& v, const std::string& path) {
  const double x = f::number(v, path);
  if (!(x > 0)) throw invalid_field(path, "must be positive");
  return x;
}

json summary_to_json(const Summary& s) { return {{"mean", s.mean}, {"p50", s.p50}, {"p95", s.p95}, {"max", s.max}}; }

double metric_from_json(const json& v, const std::string& path) {
  return v.is_null() ? INFINITY : f::number(v, path);
}

// Cells: every combination, checked together (e.g. horizon × max_iterations). An axis whose path
// lies inside another's (controller.Q[0] inside controller) is copied first, so the outer one
// wins, as when both are written into one partial spec.
void make_cells(SweepRequest& req, const Spec& base, const std::vector<GridPath>& paths,
                const std::vector<std::vector<Spec>>& applied, long long cells) {
  long long steps_total = 0;
  req.sweep.cells.reserve(static_cast<std::size_t>(cells));
  for (int c = 0; c < cells; ++c) {
    Spec cell = base;
    int rest = c;
    for (std::size_t a = req.axes.size(); a-- > 0;) {  // sorted paths: an outer one comes first
      const auto n = static_cast<int>(applied[a].size());
      paths[a].copy(applied[a][static_cast<std::size_t>(rest % n)], cell);
      rest /= n;
    }
    try {
      validate(cell);
    } catch (const ApiError& e) {
      throw invalid_field("grid", "cell " + std::to_string(c) + " " + cell_values(req, c).dump() + ": " +
                                      (e.field.empty() ? "" : e.field + " ") + e.what());
    }
    req.sweep.cells.push_back(std::move(cell));
    steps_total += static_cast<long long>(req.sweep.cells.back().horizon) * static_cast<long long>(req.sweep.seeds.size());
    if (steps_total > kMaxSweepSteps)
      throw invalid_field("seeds", "Σ horizon × seeds over the cells is over " + std::to_string(kMaxSweepSteps) + " steps");
  }
}

}  // namespace

SweepRequest parse_sweep(const json& doc) {
  f::expect_object(doc, "", {"base", "grid", "seeds", "success_tolerance", "lost_distance"});
  if (!doc.contains("base")) throw invalid_field("base", "is required");
  if (!doc.contains("seeds")) throw invalid_field("seeds", "is required");
  SweepRequest req;
  Spec base;
  try {
    base = spec_from_json(doc["base"]);
  } catch (const ApiError& e) {
    throw ApiError(e.status, e.code, e.what(), prefixed("base", e.field));
  }
  req.sweep.seeds = parse_seeds(doc["seeds"]);
  if (doc.contains("success_tolerance"))
    req.sweep.settings.success_tolerance = positive(doc["success_tolerance"], "success_tolerance");
  if (doc.contains("lost_distance")) req.sweep.settings.lost_distance = positive(doc["lost_distance"], "lost_distance");

  // Axes: paths and sizes first (so an oversized grid is refused before any value is checked),
  // then each value alone over the base.
  std::vector<GridPath> paths;
  long long cells = 1;
  if (doc.contains("grid")) {
    const json& grid = doc["grid"];
    if (!grid.is_object()) throw invalid_field("grid", "must be an object of spec path → list of values");
    for (const auto& [path, values] : grid.items()) {  // nlohmann objects iterate in key order
      const std::string field = grid_field(path);
      if (path == "scenario" || path == "disturbance.seed")
        throw invalid_field(field, path == "scenario" ? "cannot vary: sweep one scenario, via base"
                                                      : "cannot vary: the seeds are the sweep's \"seeds\"");
      paths.emplace_back(path, base);
      if (!values.is_array() || values.empty()) throw invalid_field(field, "must be a non-empty list of values");
      cells *= static_cast<long long>(values.size());
      if (cells > kMaxSweepCells)
        throw invalid_field("grid", "has more than " + std::to_string(kMaxSweepCells) + " cells (the product of the lists' lengths)");
      req.axes.push_back({path, values.get<std::vector<json>>()});
    }
  }
  std::vector<std::vector<Spec>> applied(req.axes.size());  // per axis, the base with each value
  for (std::size_t a = 0; a < req.axes.size(); ++a) {
    const std::string field = grid_field(req.axes[a].path);
    for (std::size_t i = 0; i < req.axes[a].values.size(); ++i) {
      try {
        applied[a].push_back(paths[a].apply(base, req.axes[a].values[i]));
      } catch (const ApiError& e) {
        throw invalid_field(f::element(field, i), (e.field.empty() ? "" : e.field + " ") + e.what());
      }
    }
  }
  if (cells * static_cast<long long>(req.sweep.seeds.size()) > kMaxSweepRuns)
    throw invalid_field("seeds", "cells × seeds is over " + std::to_string(kMaxSweepRuns) + " runs");
  make_cells(req, base, paths, applied, cells);
  return req;
}

json cell_values(const std::vector<GridAxis>& axes, int cell) {
  json out = json::object();
  int rest = cell;
  for (std::size_t a = axes.size(); a-- > 0;) {
    const int n = static_cast<int>(axes[a].values.size());
    out[axes[a].path] = axes[a].values[rest % n];
    rest /= n;
  }
  return out;
}

json cell_values(const SweepRequest& req, int cell) { return cell_values(req.axes, cell); }

// Each field's encoding follows its member's type (sweep_row_fields.hpp).

json row_to_json(const SweepRow& r) {
  json out = json::object();
  for (const SweepRowField& field : kSweepRowFields) {
    out[std::string(field.name)] = std::visit(
        Overloaded{[&](double SweepRow::*m) { return std::isfinite(r.*m) ? json(r.*m) : json(nullptr); },
                   [&](SolveStatus SweepRow::*m) { return json(name_of(r.*m)); },
                   [&](auto m) { return json(r.*m); }},
        field.member);
  }
  return out;
}

SweepRow row_from_json(const json& v, const std::string& path) {
  if (!v.is_object()) throw invalid_field(path, "must be a JSON object");
  for (const auto& item : v.items()) {
    bool known = false;
    for (const SweepRowField& field : kSweepRowFields) known = known || field.name == item.key();
    if (!known) throw invalid_field(f::member(path, item.key()), "unknown field");
  }
  for (const SweepRowField& field : kSweepRowFields)
    if (!v.contains(field.name)) throw invalid_field(f::member(path, std::string(field.name)), "is required");
  SweepRow r;
  for (const SweepRowField& field : kSweepRowFields) {
    const std::string name(field.name);
    const std::string at = f::member(path, name);
    const json& value = v[name];
    std::visit(Overloaded{[&](int SweepRow::*m) { r.*m = f::integer(value, at); },
                          [&](std::uint64_t SweepRow::*m) { r.*m = f::unsigned_integer(value, at); },
                          [&](double SweepRow::*m) { r.*m = metric_from_json(value, at); },
                          [&](bool SweepRow::*m) { r.*m = f::boolean(value, at); },
                          [&](SolveStatus SweepRow::*m) { r.*m = f::enum_value<SolveStatus>(value, at); }},
               field.member);
    if (name == "cell" && r.cell < 0) throw invalid_field(at, "must be non-negative");
  }
  return r;
}

std::string row_to_json_line(const SweepRow& r) { return row_to_json(r).dump(); }

std::string rows_csv_header() {
  std::string out;
  for (const SweepRowField& field : kSweepRowFields) (out += out.empty() ? "" : ",") += field.name;
  return out + '\n';
}

std::string row_to_csv(const SweepRow& r) {
  std::string out;
  for (const SweepRowField& field : kSweepRowFields) {
    if (!out.empty()) out += ',';
    std::visit(Overloaded{[&](double SweepRow::*m) { append_number(out, r.*m); },
                          [&](bool SweepRow::*m) { out += r.*m ? "true" : "false"; },
                          [&](SolveStatus SweepRow::*m) { out += name_of(r.*m); },
                          [&](auto m) { out += std::to_string(r.*m); }},
               field.member);
  }
  return out + '\n';
}

json cell_aggregate_to_json(const CellAggregate& c) {
  json cell = {{"cell", c.cell}, {"runs", c.runs}, {"lost", c.lost}, {"successes", c.successes},
               {"success_rate", c.success_rate}};
  for (int m = 0; m < kSweepMetrics; ++m) {
    const auto metric = static_cast<SweepMetric>(m);
    cell[std::string(name_of(metric))] = summary_to_json(c[metric]);
  }
  return cell;
}

json aggregates_to_json(const std::vector<CellAggregate>& cells) {
  json list = json::array();
  long long runs = 0;
  for (const CellAggregate& c : cells) {
    list.push_back(cell_aggregate_to_json(c));
    runs += c.runs;
  }
  return {{"runs", runs}, {"cells", list}};
}

}  // namespace quadlab::server
