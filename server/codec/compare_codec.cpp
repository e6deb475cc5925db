// Comparisons as JSON: each variant is merge_spec(base, patch), so a variant's fields get the
// same validation as a spec's, named under "variants[i].patch".
#include "compare_codec.hpp"

#include <cstdio>
#include <set>

#include "json_fields.hpp"
#include "result_codec.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

namespace {

// Re-throws e with its field under `prefix`.
[[noreturn]] void rethrow_under(const ApiError& e, const std::string& prefix) {
  throw ApiError(e.status, e.code, e.what(), e.field.empty() ? prefix : prefix + "." + e.field);
}

bool same_pushes(const DisturbanceSpec& a, const DisturbanceSpec& b) {
  return a.enabled == b.enabled && a.magnitude == b.magnitude && a.period_steps == b.period_steps && a.seed == b.seed;
}

// What every variant must share with the base so that the pushes land on the same steps.
void require_base_pushes(const Spec& base, const Spec& v, const std::string& patch) {
  const char* why = "must be the base's: every variant flies the base's pushes (set it in base)";
  if (!same_pushes(v.disturbance, base.disturbance)) throw invalid_field(f::member(patch, "disturbance"), why);
  if (v.horizon != base.horizon) throw invalid_field(f::member(patch, "horizon"), why);
  if (v.model.dt != base.model.dt) throw invalid_field(f::member(patch, "model.dt"), why);
}

CompareVariant parse_variant(const Spec& base, const json& v, std::size_t i, std::set<std::string>& names) {
  const std::string at = f::element("variants", i);
  f::expect_object(v, at, {"name", "patch"});
  if (!v.contains("name")) throw invalid_field(f::member(at, "name"), "is required");
  CompareVariant out;
  out.name = f::string(v["name"], f::member(at, "name"));
  if (out.name.empty() || out.name.size() > kMaxVariantName)
    throw invalid_field(f::member(at, "name"), "must be 1 to " + std::to_string(kMaxVariantName) + " characters");
  if (!names.insert(out.name).second) throw invalid_field(f::member(at, "name"), "repeats \"" + out.name + "\"");
  const std::string patch = f::member(at, "patch");
  const json empty = json::object();
  const json& p = v.contains("patch") ? v["patch"] : empty;
  if (!p.is_object()) throw invalid_field(patch, "must be an object (a partial spec)");
  try {
    out.spec = merge_spec(base, p);
  } catch (const ApiError& e) {
    rethrow_under(e, patch);
  }
  require_base_pushes(base, out.spec, patch);
  return out;
}

json push_to_json(const Push& p) { return {{"n", p.n}, {"impulse", {p.impulse[0], p.impulse[1], p.impulse[2]}}}; }

json row_to_json(const std::string& name, const ComparisonRow& r) {
  json row = comparison_row_to_json(r);
  row["name"] = name;
  return row;
}

// Together the variants may take what one POST /api/runs may (about 2 s of a core), and the
// answer carries every step of every run, so their steps are capped as one run's are.
void require_bounded(const CompareRequest& req) {
  double work = 0.0;
  long long steps = 0;
  for (const CompareVariant& v : req.variants) {
    work += work_share(v.spec);
    steps += v.spec.horizon;
  }
  if (steps > kMaxHorizon)
    throw invalid_field("variants", "together fly " + std::to_string(steps) + " steps; at most " +
                                        std::to_string(kMaxHorizon) + " (variants × horizon) per comparison");
  if (work > 1.0) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "together need %.2f× the work budget of one run (docs/API.md, \"Limits\"); compare fewer or "
                  "cheaper variants",
                  work);
    throw invalid_field("variants", text);
  }
}

}  // namespace

json comparison_row_to_json(const ComparisonRow& r) {
  return {{"cost", r.cost},
          {"max_position_error", r.max_position_error},
          {"rms_position_error", r.rms_position_error},
          {"max_abs_u", r.max_abs_u},
          {"saturated_steps", r.saturated_steps},
          {"settle_time", r.settle_time ? json(*r.settle_time) : json(nullptr)}};
}

CompareRequest parse_compare(const json& doc) {
  f::expect_object(doc, "", {"base", "variants"});
  CompareRequest req;
  try {
    req.base = spec_from_json(doc.contains("base") ? doc["base"] : json::object());
  } catch (const ApiError& e) {
    rethrow_under(e, "base");
  }
  if (!doc.contains("variants")) throw invalid_field("variants", "is required");
  const json& variants = doc["variants"];
  if (!variants.is_array() || variants.empty() || variants.size() > kMaxCompareVariants)
    throw invalid_field("variants", "must be a list of 1 to " + std::to_string(kMaxCompareVariants) + " variants");
  std::set<std::string> names;
  for (std::size_t i = 0; i < variants.size(); ++i) req.variants.push_back(parse_variant(req.base, variants[i], i, names));
  require_bounded(req);
  return req;
}

json comparison_to_json
(const CompareRequest& req, const std::vector<RunResult>& runs) {
  json pushes = json::array();
  for (const Push& p : push_schedule(req.base.disturbance, req.base.horizon)) pushes.push_back(push_to_json(p));
  json out = {{"pushes", pushes}, {"runs", json::array()}, {"table", json::array()}};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const CompareVariant& v = req.variants[i];
    json run = result_to_json(v.spec, runs[i]);
    run["name"] = v.name;
    run["pushes"] = json::array();
    for (const Push& p : push_schedule(v.spec.disturbance, v.spec.horizon)) run["pushes"].push_back(push_to_json(p));
    out["runs"].push_back(std::move(run));
    out["table"].push_back(row_to_json(v.name, comparison_row(runs[i])));
  }
  return out;
}

std::string comparison_table_text(const CompareRequest& req, const std::vector<RunResult>& runs) {
  std::size_t width = 7;
  for (const CompareVariant& v : req.variants) width = std::max(width, v.name.size());
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %12s %12s %12s %10s %9s %10s\n", static_cast<int>(width), "variant", "cost",
                "max err (m)", "rms err (m)", "max|u| (N)", "saturated", "settle (s)");
  out += line;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ComparisonRow r = comparison_row(runs[i]);
    char settle[32] = "never";
    if (r.settle_time) std::snprintf(settle, sizeof settle, "%.2f", *r.settle_time);
    std::snprintf(line, sizeof line, "%-*s %12.6g %12.4g %12.4g %10.4g %9d %10s\n", static_cast<int>(width),
                  req.variants[i].name.c_str(), r.cost, r.max_position_error, r.rms_position_error, r.max_abs_u,
                  r.saturated_steps, settle);
    out += line;
  }
  return out;
}

}  // namespace quadlab::server
