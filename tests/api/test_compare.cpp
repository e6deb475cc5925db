// POST /api/compare and `quadlab compare`: every variant flies the listed pushes (read back from
// each run's own states), the table is each run's metrics, and bad documents name the field.

#include "quadlab/model.hpp"
#include "cli_runner.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

const json kPushedCircle = {{"scenario", "circle"},
                            {"horizon", 300},
                            {"disturbance", {{"enabled", true}, {"magnitude", 0.7}, {"period_steps", 50}, {"seed", 5}}}};

json three_controllers() {
  return {{"base", kPushedCircle},
          {"variants",
           {{{"name", "LQR"}, {"patch", {{"controller", {{"type", "lqr"}}}}}},
            {{"name", "TV-LQR"}, {"patch", {{"controller", {{"type", "tvlqr"}}}}}},
            {{"name", "iLQR"}, {"patch", {{"controller", {{"type", "ilqr"}}}}}}}}};
}

Vec6 row6(const json& v) {
  Vec6 z;
  for (int k = 0; k < 6; ++k) z[k] = v[k].get<double>();
  return z;
}

// The pushes a run's own trajectory shows: z_{n+1} − F(z_n, u_n), on (vx, vy, ω), where not 0.
json observed_pushes(const json& run) {
  ModelParams params;
  params.mass = run["spec"]["model"]["mass"];
  params.inertia = run["spec"]["model"]["inertia"];
  params.arm = run["spec"]["model"]["arm"];
  params.dt = run["spec"]["model"]["dt"];
  params.gravity = run["spec"]["model"]["gravity"];
  const PlanarQuadrotor model(params);
  json out = json::array();
  for (std::size_t n = 0; n < run["u"].size(); ++n) {
    const Vec2 u(run["u"][n][0].get<double>(), run["u"][n][1].get<double>());
    const Vec6 d = row6(run["z"][n + 1]) - model.step(row6(run["z"][n]), u);
    if (d.norm() > 1e-9) out.push_back({{"n", n}, {"impulse", {d[kVx], d[kVy], d[kOmega]}}});
  }
  return out;
}

TEST_F(ServerTest, CompareFliesEveryVariantOnTheSamePushes) {
  const auto res = post_json(cli_, "/api/compare", three_controllers());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body.substr(0, 300);
  const json c = body_json(res);
  ASSERT_EQ(c["runs"].size(), 3u);
  ASSERT_EQ(c["pushes"].size(), 6u);  // after steps 0, 50, ..., 250
  for (const json& run : c["runs"]) {
    EXPECT_EQ(run["pushes"], c["pushes"]) << run["name"];
    const json seen = observed_pushes(run);
    ASSERT_EQ(seen.size(), c["pushes"].size()) << run["name"];
    for (std::size_t i = 0; i < seen.size(); ++i) {
      EXPECT_EQ(seen[i]["n"], c["pushes"][i]["n"]);
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(seen[i]["impulse"][k].get<double>(), c["pushes"][i]["impulse"][k].get<double>(), 1e-9);
    }
  }
  EXPECT_EQ(c["runs"][0]["spec"]["controller"]["type"], "lqr");
  EXPECT_EQ(c["runs"][2]["spec"]["controller"]["type"], "ilqr");
}

TEST_F(ServerTest, CompareTableIsEachRunsMetricsAndMatchesPostRuns) {
  const json c = body_json(post_json(cli_, "/api/compare", three_controllers()));
  ASSERT_EQ(c["table"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& row = c["table"][i];
    const json& m = c["runs"][i]["metrics"];
    EXPECT_EQ(row["name"], c["runs"][i]["name"]);
    EXPECT_EQ(row["cost"], m["cost"]);
    EXPECT_EQ(row["max_position_error"], m["max_position_error"]);
    EXPECT_EQ(row["rms_position_error"], m["rms_position_error"]);
    EXPECT_EQ(row["saturated_steps"], m["saturated_steps"]);
    EXPECT_EQ(row["max_abs_u"].get<double>(),
              std::max(-m["u_min_seen"].get<double>(), m["u_max_seen"].get<double>()));
    // The same spec flown alone by POST /api/runs: the same run, to the last digit.
    const json alone = body_json(post_json(cli_, "/api/runs", c["runs"][i]["spec"]));
    EXPECT_EQ(alone["metrics"], m) << row["name"];
    // Settle time: the first t after which the position error stays within 0.1 m.
    const json& z = c["runs"][i]["z"];
    const json& zd = c["runs"][i]["z_des"];
    std::size_t settle = z.size();
    while (settle > 0 && std::hypot(z[settle - 1][0].get<double>() - zd[settle - 1][0].get<double>(),
                                    z[settle - 1][2].get<double>() - zd[settle - 1][2].get<double>()) <= 0.1)
      --settle;
    if (settle == z.size())
      EXPECT_TRUE(row["settle_time"].is_null()) << row["name"];
    else
      EXPECT_EQ(row["settle_time"], c["runs"][i]["t"][settle]) << row["name"];
  }
}

TEST_F(ServerTest, BadComparisonsNameTheField) {
  const json lqr = {{"name", "a"}, {"patch", {{"controller", {{"type", "lqr"}}}}}};
  json nine = json::array();
  for (int i = 0; i < 9; ++i) nine.push_back({{"name", std::to_string(i)}});
  json heavy = json::array();  // 3 × 20000 steps × 100 iterations = 1.5× the budget
  for (int i = 0; i < 3; ++i)
    heavy.push_back({{"name", std::to_string(i)}, {"patch", {{"controller", {{"type", "ilqr"}, {"max_iterations", 100}}}}}});
  const std::pair<json, const char*> cases[] = {
      {json{{"base", kPushedCircle}}, "variants"},
      {json{{"variants", json::array()}}, "variants"},
      {json{{"variants", nine}}, "variants"},
      {json{{"variants", {{{"patch", json::object()}}}}}, "variants[0].name"},
      {json{{"variants", {lqr, lqr}}}, "variants[1].name"},
      {json{{"variants", {{{"name", ""}}}}}, "variants[0].name"},
      {json{{"variants", {{{"name", "x"}, {"colour", 1}}}}}, "variants[0].colour"},
      {json{{"variants", {{{"name", "x"}, {"patch", 3}}}}}, "variants[0].patch"},
      {json{{"variants", {{{"name", "x"}, {"patch", {{"controller", {{"R", {1, -1}}}}}}}}}}, "variants[0].patch.controller.R[1]"},
      {json{{"variants", {{{"name", "x"}, {"patch", {{"disturbance", {{"seed", 9}}}}}}}}}, "variants[0].patch.disturbance"},
      {json{{"variants", {lqr, {{"name", "y"}, {"patch", {{"horizon", 20}}}}}}}, "variants[1].patch.horizon"},
      {json{{"variants", {{{"name", "x"}, {"patch", {{"model", {{"dt", 0.02}}}}}}}}}, "variants[0].patch.model.dt"},
      {json{{"base", {{"model", {{"mass", -1}}}}}, {"variants", {lqr}}}, "base.model.mass"},
      {json{{"variants", {lqr}}, {"extra", 1}}, "extra"},
      {json{{"base", {{"horizon", 20000}}}, {"variants", heavy}}, "variants"},
      {json{{"base", {{"horizon", 60000}}}, {"variants", {lqr, {{"name", "b"}}}}}, "variants"},
  };
  for (const auto& [doc, field] : cases) {
    SCOPED_TRACE(doc.dump().substr(0, 200));
    expect_error(post_json(cli_, "/api/compare", doc), 422, "invalid_field", field);
  }
}

TEST_F(ServerTest, CliCompareIsTheApiComparison) {
  const json doc = three_controllers();
  const CliResult as_json = run_quadlab("compare - --format json", doc.dump());
  EXPECT_EQ(as_json.exit_code, 0) << as_json.err;
  const json cli = json::parse(as_json.out);
  const json api = body_json(post_json(cli_, "/api/compare", doc));
  EXPECT_EQ(cli["table"], api["table"]);
  EXPECT_EQ(cli["pushes"], api["pushes"]);

  const CliResult as_table = run_quadlab("compare -", doc.dump());
  EXPECT_EQ(as_table.exit_code, 0) << as_table.err;
  const std::string& table = as_table.out;
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4) << table;  // a header and three variants
  EXPECT_EQ(table.rfind("variant", 0), 0u) << table;
  EXPECT_NE(table.find("\nTV-LQR "), std::string::npos) << table;

  const CliResult bad = run_quadlab("compare -", R"({"variants": []})");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err.rfind("error: variants: ", 0), 0u) << bad.err;
}

}  // namespace
}  // namespace quadlab::test
