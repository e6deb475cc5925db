#include "solve_bodies.hpp"

#include <cmath>

#include "json_fields.hpp"
#include "quadlab/lqr.hpp"
#include "quadlab/scenarios.hpp"
#include "result_codec.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

namespace {

// The operating point: z within the state range every spec obeys, u finite.
struct Point {
  ModelParams params;
  Vec6 z = Vec6::Zero();
  Vec2 u;
};

Point read_point(const json& body) {
  Point p;
  if (body.contains("model")) p.params = model_from_json(body["model"]);
  p.u = PlanarQuadrotor(p.params).hover();
  if (body.contains("z")) p.z = f::vec6(body["z"], "z");
  if (body.contains("u")) p.u = f::vec2(body["u"], "u");
  for (int i = 0; i < 6; ++i)
    if (std::abs(p.z[i]) > kStateLimit) throw invalid_field(f::element("z", i), within_state_range());
  for (int i = 0; i < 2; ++i)
    if (std::abs(p.u[i]) > kStateLimit) throw invalid_field(f::element("u", i), within_state_range());
  return p;
}

}  // namespace

json linearize(const json& body) {
  f::expect_object(body, "", {"model", "z", "u"});
  const Point p = read_point(body);
  return jacobians_to_json(PlanarQuadrotor(p.params).linearize(p.z, p.u));
}

json lqr(const json& body) {
  f::expect_object(body, "", {"model", "Q", "R", "z", "u"});
  const Point p = read_point(body);
  const ControllerSpec defaults = scenario_spec("hover")->controller;
  const Vec6 Q = body.contains("Q") ? f::vec6(body["Q"], "Q") : defaults.Q;
  const Vec2 R = body.contains("R") ? f::vec2(body["R"], "R") : defaults.R;
  for (int i = 0; i < 6; ++i)
    if (Q[i] < 0) throw invalid_field(f::element("Q", i), "must be ≥ 0 (Q is positive semi-definite)");
  for (int i = 0; i < 2; ++i)
    if (!(R[i] > 0)) throw invalid_field(f::element("R", i), "must be > 0 (R is positive definite)");
  const Jacobians J = PlanarQuadrotor(p.params).linearize(p.z, p.u);
  return lqr_to_json(solve_dare(J.A, J.B, Q.asDiagonal(), R.asDiagonal()));
}

}  // namespace quadlab::server
