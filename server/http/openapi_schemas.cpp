// The schemas of docs/API.md, written as JSON: easier to hold next to the contract than builder
// calls. OpenAPI 3.1, so they are plain JSON Schema 2020-12 (null is a type, exclusiveMinimum a
// number) and any 2020-12 validator reads them as they are. tests/api/test_openapi.cpp checks that every $ref resolves.
#include "openapi.hpp"

#include <string>
#include <variant>

#include "api_error.hpp"
#include "api_limits.hpp"
#include "live_limits.hpp"
#include "quadlab/scenarios.hpp"
#include "session_types.hpp"
#include "spec_codec.hpp"
#include "sweep_codec.hpp"
#include "sweep_job.hpp"
#include "sweep_row_fields.hpp"

namespace quadlab::server {

namespace {

constexpr const char* kSchemas = R"json({
  "Error": {"type": "object", "required": ["error"], "properties": {"error": {"type": "object",
    "required": ["code", "message", "field"], "properties": {
      "code": {"type": "string"},
      "message": {"type": "string"},
      "field": {"type": ["string", "null"], "examples": ["controller.R[1]"]}}}}},
  "Vec6": {"type": "array", "items": {"type": "number"}, "minItems": 6, "maxItems": 6,
    "description": "[x, vx, y, vy, theta, omega]"},
  "Vec2": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2,
    "description": "[u1, u2], N"},
  "Matrix": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}, "description": "row-major"},
  "ThrustLimit": {"oneOf": [{"type": "null"}, {"type": "number"}, {"type": "array", "minItems": 2, "maxItems": 2,
    "items": {"type": ["number", "null"]}}], "description": "null: no limit; a number: both rotors"},
  "Model": {"type": "object", "additionalProperties": false, "properties": {
    "mass": {"type": "number", "exclusiveMinimum": 0},
    "inertia": {"type": "number", "exclusiveMinimum": 0},
    "arm": {"type": "number", "exclusiveMinimum": 0},
    "gravity": {"type": "number", "minimum": 0},
    "dt": {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
    "integrator": {"type": "string"}}},
  "Segment": {"type": "object", "additionalProperties": false, "required": ["from", "to", "Q"], "properties": {
    "from": {"type": "integer", "minimum": 0}, "to": {"type": "integer"},
    "Q": {"$ref": "#/components/schemas/Vec6"}, "target": {"$ref": "#/components/schemas/Vec6"}}},
  "Reference": {"type": "object", "additionalProperties": false, "properties": {
    "type": {"type": "string"},
    "target": {"$ref": "#/components/schemas/Vec6"},
    "radius": {"type": "number", "exclusiveMinimum": 0},
    "period_steps": {"type": "integer", "minimum": 1}, "theta": {"type": "number"}}},
  "Controller": {"type": "object", "additionalProperties": false, "properties": {
    "type": {"type": "string"},
    "Q": {"$ref": "#/components/schemas/Vec6"}, "R": {"$ref": "#/components/schemas/Vec2"},
    "schedule": {"type": "array", "items": {"$ref": "#/components/schemas/Segment"}},
    "u_min": {"$ref": "#/components/schemas/ThrustLimit"}, "u_max": {"$ref": "#/components/schemas/ThrustLimit"},
    "max_iterations": {"type": "integer", "minimum": 1,
      "description": "iLQR; horizon × max_iterations must stay within the work budget"},
    "tolerance": {"type": "number", "exclusiveMinimum": 0},
    "initial_controls": {"type": "string"},
    "mpc": {"$ref": "#/components/schemas/MpcSettings"}}},
  "MpcSettings": {"type": "object", "additionalProperties": false,
    "description": "controller mpc: receding-horizon iLQR; the run's work must stay within the work budget",
    "properties": {
      "horizon": {"type": "integer", "minimum": 0, "description": "steps in the window; 0: to the end (shrinking)"},
      "replan_every": {"type": "integer", "minimum": 1, "description": "steps between re-solves"},
      "max_iterations": {"type": "integer", "minimum": 1,
        "description": "iLQR iterations per warm re-solve (the first solve uses controller.max_iterations)"},
      "delay_steps": {"type": "integer", "minimum": 0,
        "description": "whole runs: a re-solve decided at step n starts from the state predicted at n + delay_steps and takes effect there"}}},
  "Disturbance": {"type": "object", "additionalProperties": false, "properties": {
    "enabled": {"type": "boolean"}, "period_steps": {"type": "integer", "minimum": 1},
    "magnitude": {"type": "number", "minimum": 0}, "seed": {"type": "integer", "minimum": 0}}},
  "Spec": {"type": "object", "additionalProperties": false, "properties": {
    "scenario": {"type": "string"},
    "model": {"$ref": "#/components/schemas/Model"},
    "horizon": {"type": "integer", "minimum": 1},
    "initial_state": {"$ref": "#/components/schemas/Vec6"},
    "reference": {"$ref": "#/components/schemas/Reference"},
    "controller": {"$ref": "#/components/schemas/Controller"},
    "disturbance": {"$ref": "#/components/schemas/Disturbance"},
    "on_end": {"type": "string"}}},
  "SpecPatch": {"allOf": [{"$ref": "#/components/schemas/Spec"}],
    "description": "Any subset of a Spec; merges over the defaults of `scenario` (default hover)."},
  "OpenApiDocument": {"type": "object", "description": "An OpenAPI 3.1 document"},
  "Health": {"type": "object", "properties": {"status": {"type": "string"}, "version": {"type": "string"},
    "sessions": {"type": "integer"}}},
  "ScenarioList": {"type": "object", "properties": {"scenarios": {"type": "array", "items": {"type": "object",
    "properties": {"name": {"type": "string"}, "description": {"type": "string"},
      "spec": {"$ref": "#/components/schemas/Spec"}}}}}},
  "SolverReport": {"type": "object", "properties": {
    "status": {"type": "string"},
    "iterations": {"type": "integer"}, "cost": {"type": "number"}, "solve_ms": {"type": "number"},
    "cost_history": {"type": "array", "items": {"type": "number"}},
    "log": {"type": "array", "items": {"$ref": "#/components/schemas/SolverIteration"}}}},
  "SolverIteration": {"type": "object", "properties": {"iteration": {"type": "integer"}, "cost": {"type": "number"},
    "alpha": {"type": "number"}, "regularization": {"type": "number"}, "ms": {"type": "number"}}},
  "Result": {"type": "object", "required": ["spec", "t", "z", "u", "z_des", "metrics", "solver"], "properties": {
    "spec": {"$ref": "#/components/schemas/Spec"},
    "t": {"type": "array", "items": {"type": "number"}, "description": "N + 1 times, s"},
    "z": {"type": "array", "items": {"$ref": "#/components/schemas/Vec6"}, "description": "N + 1 states"},
    "u": {"type": "array", "items": {"$ref": "#/components/schemas/Vec2"}, "description": "N controls"},
    "z_des": {"type": "array", "items": {"$ref": "#/components/schemas/Vec6"}},
    "metrics": {"type": "object", "properties": {"cost": {"type": "number"},
      "max_position_error": {"type": "number"}, "rms_position_error": {"type": "number"},
      "final_state": {"$ref": "#/components/schemas/Vec6"}, "u_min_seen": {"type": "number"},
      "u_max_seen": {"type": "number"}, "saturated_steps": {"type": "integer"}}},
    "solver": {"$ref": "#/components/schemas/SolverReport"},
    "gains": {"type": "object", "description": "lqr only", "properties": {"K": {"$ref": "#/components/schemas/Matrix"},
      "P": {"$ref": "#/components/schemas/Matrix"}, "spectral_radius": {"type": "number"}}},
    "mpc": {"type": "object", "description": "mpc only: the re-solves after the first plan (which `solver` reports)",
      "required": ["replans", "iterations", "solve_ms"], "properties": {
      "replans": {"type": "integer", "minimum": 0}, "iterations": {"type": "integer", "minimum": 0},
      "solve_ms": {"type": "object", "required": ["p50", "p99", "max"], "description": "wall time per re-solve",
        "properties": {"p50": {"type": "number"}, "p99": {"type": "number"}, "max": {"type": "number"}}}}}}},
  "Push": {"type": "object", "required": ["n", "impulse"], "properties": {
    "n": {"type": "integer", "minimum": 0, "description": "after step n"},
    "impulse": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
      "description": "added to (vx, vy, omega)"}}},
  "CompareRequest": {"type": "object", "additionalProperties": false, "required": ["variants"], "properties": {
    "base": {"$ref": "#/components/schemas/SpecPatch"},
    "variants": {"type": "array", "minItems": 1, "items": {"type": "object",
      "additionalProperties": false, "required": ["name"], "properties": {
        "name": {"type": "string", "minLength": 1},
        "patch": {"$ref": "#/components/schemas/SpecPatch"}}}}}},
  "ComparisonRow": {"allOf": [{"$ref": "#/components/schemas/RunFigures"},
    {"type": "object", "required": ["name"], "properties": {"name": {"type": "string"}}}]},
  "SessionMetrics": {"type": "object", "required": ["steps", "t", "metrics"],
    "description": "the current run's comparison-table row, scored with the session's newest spec over steps 0..steps-1 (at most to the horizon N): J counts the stages flown and, at N, the terminal term",
    "properties": {
      "steps": {"type": "integer", "minimum": 0, "description": "states scored: z_0..z_{steps-1}"},
      "t": {"type": "number", "description": "s, of the last state scored"},
      "metrics": {"oneOf": [{"$ref": "#/components/schemas/RunFigures"}, {"type": "null"}],
        "description": "null before the first step"}}},
  "RunFigures": {"type": "object", "required": ["cost", "max_position_error", "rms_position_error",
      "max_abs_u", "saturated_steps", "settle_time"], "properties": {
    "cost": {"type": ["number", "null"]},
    "max_position_error": {"type": ["number", "null"]}, "rms_position_error": {"type": ["number", "null"]},
    "max_abs_u": {"type": ["number", "null"]}, "saturated_steps": {"type": "integer"},
    "settle_time": {"type": ["number", "null"],
      "description": "s: from then on the position error stays within 0.1 m; null if it ends outside"}}},
  "Comparison": {"type": "object", "required": ["pushes", "runs", "table"], "properties": {
    "pushes": {"type": "array", "items": {"$ref": "#/components/schemas/Push"}},
    "runs": {"type": "array", "items": {"allOf": [{"$ref": "#/components/schemas/Result"}, {"type": "object",
      "required": ["name", "pushes"], "properties": {"name": {"type": "string"},
        "pushes": {"type": "array", "items": {"$ref": "#/components/schemas/Push"}}}}]}},
    "table": {"type": "array", "items": {"$ref": "#/components/schemas/ComparisonRow"}}}},
  "LinearizeRequest": {"type": "object", "additionalProperties": false, "properties": {
    "model": {"$ref": "#/components/schemas/Model"}, "z": {"$ref": "#/components/schemas/Vec6"},
    "u": {"$ref": "#/components/schemas/Vec2"}}},
  "Linearization": {"type": "object", "properties": {"A": {"$ref": "#/components/schemas/Matrix"},
    "B": {"$ref": "#/components/schemas/Matrix"}}},
  "LqrRequest": {"type": "object", "additionalProperties": false, "properties": {
    "model": {"$ref": "#/components/schemas/Model"}, "Q": {"$ref": "#/components/schemas/Vec6"},
    "R": {"$ref": "#/components/schemas/Vec2"}, "z": {"$ref": "#/components/schemas/Vec6"},
    "u": {"$ref": "#/components/schemas/Vec2"}}},
  "LqrSolution": {"type": "object", "properties": {"K": {"$ref": "#/components/schemas/Matrix"},
    "P": {"$ref": "#/components/schemas/Matrix"},
    "eigenvalues": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}, "description": "[re, im]"},
    "spectral_radius": {"type": "number"}, "status": {"type": "string"},
    "iterations": {"type": "integer"}, "residual": {"type": "number"}}},
  "Speed": {"type": "number", "description": "simulated seconds per wall second"},
  "SessionCreate": {"type": "object", "additionalProperties": false, "properties": {
    "spec": {"$ref": "#/components/schemas/SpecPatch"}, "speed": {"$ref": "#/components/schemas/Speed"}}},
  "SessionPatch": {"type": "object", "additionalProperties": false, "properties": {
    "spec": {"$ref": "#/components/schemas/SpecPatch"}, "speed": {"$ref": "#/components/schemas/Speed"}}},
  "SessionCommand": {"type": "object", "required": ["action"], "properties": {
    "action": {"type": "string"},
    "impulse": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
      "description": "[dvx, dvy, domega], required for push"}}},
  "SessionView": {"type": "object", "properties": {"id": {"type": "string"},
    "spec": {"$ref": "#/components/schemas/Spec"},
    "status": {"type": "string"},
    "speed": {"$ref": "#/components/schemas/Speed"},
    "t": {"type": "number"}, "step": {"type": "integer"}, "revision": {"type": "integer"},
    "plan_revision": {"type": "integer", "description": "the revision the flying plan answers"},
    "realtime_factor": {"type": "number", "description": "simulated over wall time in the last ~1 s window; 0 while paused"},
    "tracking": {"type": "string", "description": "on_plan, off_plan (more than 0.5 m from the flying plan) or lost (more than 6 m from the plan or the reference, a full turn from the reference attitude, or out of the state range)"},
    "tracking_error": {"type": ["number", "null"], "description": "m, position error from the flying plan at the last step"},
    "streams": {"type": "integer", "description": "open event streams"},
    "solves": {"type": "object", "description": "re-solves since the session started",
      "properties": {"started": {"type": "integer"}, "completed": {"type": "integer"},
        "superseded": {"type": "integer"}, "failed": {"type": "integer"}}},
    "last_solve": {"type": ["object", "null"], "properties": {"status": {"type": "string"},
      "iterations": {"type": "integer"}, "solve_ms": {"type": "number"}, "cost": {"type": "number"}}}}},
  "SessionRecording": {"type": "object",
    "required": ["count", "total_steps", "truncated", "max_steps", "n", "t", "z", "u", "z_des"],
    "description": "every step of the current run (since the last reset or loop), from step 0, one entry per step in each array",
    "properties": {
      "count": {"type": "integer", "minimum": 0, "description": "steps in this body: n = 0..count-1"},
      "total_steps": {"type": "integer", "minimum": 0, "description": "steps the run has had; more than count when truncated"},
      "truncated": {"type": "boolean", "description": "the run is longer than max_steps: only its first max_steps steps are here"},
      "max_steps": {"type": "integer", "description": "steps a recording keeps"},
      "n": {"type": "array", "items": {"type": "integer"}},
      "t": {"type": "array", "items": {"type": ["number", "null"]}, "description": "s"},
      "z": {"type": "array", "items": {"$ref": "#/components/schemas/Vec6"}},
      "u": {"type": "array", "items": {"$ref": "#/components/schemas/Vec2"}},
      "z_des": {"type": "array", "items": {"$ref": "#/components/schemas/Vec6"}}}},
  "SessionCreated": {"allOf": [{"$ref": "#/components/schemas/SessionView"}, {"type": "object",
    "properties": {"events_url": {"type": "string"}}}]},
  "SweepRequest": {"type": "object", "additionalProperties": false, "required": ["base", "seeds"],
    "description": "The document `quadlab sweep FILE` reads: cells are the grid's combinations, each flown once per seed",
    "properties": {
      "base": {"$ref": "#/components/schemas/SpecPatch"},
      "grid": {"type": "object", "description": "spec path (controller.R, model.mass, controller.Q[0]) → the values it takes",
        "additionalProperties": {"type": "array", "minItems": 1}},
      "seeds": {"oneOf": [{"type": "integer", "minimum": 1}, {"type": "array", "minItems": 1, "uniqueItems": true,
        "items": {"type": "integer", "minimum": 0}}], "description": "a count n (seeds 1..n) or the list of disturbance seeds"},
      "success_tolerance": {"type": "number", "exclusiveMinimum": 0},
      "lost_distance": {"type": "number", "exclusiveMinimum": 0}}},
  "SweepState": {"type": "string"},
  "SweepCreated": {"type": "object", "required": ["id", "state", "runs", "cells", "url", "events_url", "rows_url"],
    "properties": {"id": {"type": "string"}, "state": {"$ref": "#/components/schemas/SweepState"},
      "runs": {"type": "integer"}, "cells": {"type": "integer"}, "url": {"type": "string"},
      "events_url": {"type": "string"}, "rows_url": {"type": "string"}}},
  "SweepSummary": {"type": "object", "required": ["mean", "p50", "p95", "max"], "description": "null: +∞ (a run blew up)",
    "properties": {"mean": {"type": ["number", "null"]}, "p50": {"type": ["number", "null"]},
      "p95": {"type": ["number", "null"]}, "max": {"type": ["number", "null"]}}},
  "SweepCell": {"type": "object", "required": ["cell", "runs", "lost", "successes", "success_rate", "values"],
    "properties": {"cell": {"type": "integer"}, "runs": {"type": "integer"}, "lost": {"type": "integer"},
      "successes": {"type": "integer"}, "success_rate": {"type": "number"},
      "values": {"type": "object", "description": "the cell's value on each axis: {path: value}"}}},
  "SweepAggregates": {"type": "object", "required": ["runs", "cells"], "properties": {"runs": {"type": "integer"},
    "cells": {"type": "array", "items": {"$ref": "#/components/schemas/SweepCell"}}}},
  "SweepView": {"type": "object", "required": ["id", "state", "done", "total", "elapsed_s", "eta_s", "axes", "aggregates"],
    "properties": {"id": {"type": "string"}, "state": {"$ref": "#/components/schemas/SweepState"},
      "done": {"type": "integer", "description": "rows delivered, in run order"}, "total": {"type": "integer"},
      "elapsed_s": {"type": "number"}, "eta_s": {"type": "number"},
      "axes": {"type": "array", "items": {"type": "object", "required": ["path", "values"],
        "properties": {"path": {"type": "string"}, "values": {"type": "array"}}}},
      "aggregates": {"$ref": "#/components/schemas/SweepAggregates"},
      "error": {"type": "string", "description": "failed only"}}},
  "SweepRow": {"type": "object", "description": "one run; null metrics are +∞",
    "required": [], "properties": {}},
  "SweepRows": {"type": "array", "items": {"$ref": "#/components/schemas/SweepRow"}}
})json";

template <class E>
nlohmann::json names() {
  nlohmann::json list = nlohmann::json::array();
  for (std::string_view name : names_of<E>()) list.push_back(name);
  return list;
}

// The enums and bounds come from their one definition in the code.
void fill_from_code(nlohmann::json& s) {
  auto prop = [&s](const char* schema, const char* property) -> nlohmann::json& { return s[schema]["properties"][property]; };
  s["Error"]["properties"]["error"]["properties"]["code"]["enum"] = names<ErrorCode>();
  prop("Model", "integrator")["enum"] = names<Integrator>();
  prop("Reference", "type")["enum"] = names<ReferenceType>();
  prop("Controller", "type")["enum"] = names<ControllerType>();
  prop("Controller", "initial_controls")["enum"] = names<InitialControls>();
  prop("Controller", "max_iterations")["description"] = "iLQR; horizon × max_iterations ≤ " + std::to_string(kIlqrWorkBudget);
  nlohmann::json scenario_names = nlohmann::json::array();
  for (const Scenario& sc : quadlab::scenarios()) scenario_names.push_back(sc.name);
  prop("Spec", "scenario")["enum"] = scenario_names;
  prop("Spec", "on_end")["enum"] = names<OnEnd>();
  prop("Spec", "horizon")["maximum"] = kMaxHorizon;
  prop("Controller", "max_iterations")["maximum"] = kMaxIlqrIterations;
  prop("MpcSettings", "max_iterations")["maximum"] = kMaxIlqrIterations;
  prop("CompareRequest", "variants")["maxItems"] = kMaxCompareVariants;
  prop("CompareRequest", "variants")["items"]["properties"]["name"]["maxLength"] = kMaxVariantName;
  for (const char* key : {"horizon", "replan_every", "delay_steps"}) prop("MpcSettings", key)["maximum"] = kMaxHorizon;
  prop("SolverReport", "status")["enum"] = names<SolveStatus>();
  prop("LqrSolution", "status")["enum"] = names<SolveStatus>();
  prop("SessionCommand", "action")["enum"] = names<SessionAction>();
  prop("SessionView", "status")["enum"] = names<SessionState>();
  prop("SessionView", "tracking")["enum"] = names<Tracking>();
  s["SessionView"]["properties"]["last_solve"]["properties"]["status"]["enum"] = names<SolveStatus>();
  prop("SessionRecording", "max_steps")["description"] =
      "steps a recording keeps (" + std::to_string(SessionSettings{}.record_capacity) + " by default)";
  s["SweepState"]["enum"] = names<SweepState>();
  for (const SweepRowField& field : kSweepRowFields) {
    const std::string name(field.name);
    s["SweepRow"]["required"].push_back(name);
    prop("SweepRow", name.c_str()) = std::visit(
        Overloaded{[](double SweepRow::*) { return nlohmann::json{{"type", nlohmann::json::array({"number", "null"})}}; },
                   [](bool SweepRow::*) { return nlohmann::json{{"type", "boolean"}}; },
                   [](SolveStatus SweepRow::*) { return nlohmann::json{{"type", "string"}, {"enum", names<SolveStatus>()}}; },
                   [](auto) { return nlohmann::json{{"type", "integer"}}; }},
        field.member);
  }
  for (std::string_view metric : names_of<SweepMetric>()) {
    prop("SweepCell", std::string(metric).c_str()) = {{"$ref", "#/components/schemas/SweepSummary"}};
    s["SweepCell"]["required"].push_back(std::string(metric));
  }
  prop("SweepRequest", "seeds")["oneOf"][0]["maximum"] = kMaxSweepSeeds;
  prop("SweepRequest", "seeds")["oneOf"][1]["maxItems"] = kMaxSweepSeeds;
  s["Speed"]["minimum"] = kMinSpeed;
  s["Speed"]["maximum"] = kMaxSpeed;
}

}  // namespace

nlohmann::json openapi_schemas() {
  nlohmann::json schemas = nlohmann::json::parse(kSchemas);
  fill_from_code(schemas);
  return schemas;
}

}  // namespace quadlab::server
