// POST /api/runs: the result's shape for each controller, merging over scenario defaults, CSV,
// reproducible pushes, and the solve cap (429).
#include <atomic>
#include <sstream>

#include "raw_http.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

json run_ok(httplib::Client& cli, const json& spec) {
  const auto res = post_json(cli, "/api/runs", spec);
  EXPECT_TRUE(res);
  if (!res) return nullptr;
  EXPECT_EQ(res->status, 200) << res->body.substr(0, 300);
  return body_json(res);
}

void expect_shape(const json& r, std::size_t N) {
  ASSERT_EQ(r["t"].size(), N + 1);
  ASSERT_EQ(r["z"].size(), N + 1);
  ASSERT_EQ(r["u"].size(), N);
  ASSERT_EQ(r["z_des"].size(), N + 1);
  for (const json& z : r["z"]) ASSERT_EQ(z.size(), 6u);
  for (const json& u : r["u"]) ASSERT_EQ(u.size(), 2u);
  EXPECT_DOUBLE_EQ(r["t"][1].get<double>() - r["t"][0].get<double>(), r["spec"]["model"]["dt"].get<double>());
  EXPECT_EQ(r["metrics"]["final_state"], r["z"].back());
  for (const char* key : {"cost", "max_position_error", "rms_position_error", "u_min_seen", "u_max_seen", "saturated_steps"})
    EXPECT_TRUE(r["metrics"][key].is_number()) << key;
}

TEST_F(ServerTest, HoverRunsLqrWithGains) {
  const json r = run_ok(cli_, {{"scenario", "hover"}, {"initial_state", {0.5, 0, -0.5, 0, 0.1, 0}}});
  expect_shape(r, 1000);
  EXPECT_EQ(r["spec"]["controller"]["type"], "lqr");
  EXPECT_EQ(r["solver"]["status"], "converged");
  ASSERT_TRUE(r.contains("gains"));
  EXPECT_EQ(r["gains"]["K"].size(), 2u);
  EXPECT_EQ(r["gains"]["K"][0].size(), 6u);
  EXPECT_EQ(r["gains"]["P"].size(), 6u);
  EXPECT_LT(r["gains"]["spectral_radius"].get<double>(), 1.0);
  // LQR brings the vehicle back to the origin.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r["z"].back()[i].get<double>(), 0.0, 1e-2) << i;
}

TEST_F(ServerTest, CircleRunsTvlqrWithoutGains) {
  const json r = run_ok(cli_, {{"scenario", "circle"}});
  expect_shape(r, 1000);
  EXPECT_EQ(r["spec"]["controller"]["type"], "tvlqr");
  EXPECT_FALSE(r.contains("gains"));
  EXPECT_LT(r["metrics"]["max_position_error"].get<double>(), 0.05);
}

TEST_F(ServerTest, FlipRunsIlqrWithALog) {
  const json r = run_ok(cli_, {{"scenario", "flip"}});
  expect_shape(r, 1000);
  const json& solver = r["solver"];
  EXPECT_EQ(solver["status"], "converged");
  ASSERT_GE(solver["log"].size(), 2u);
  ASSERT_EQ(solver["cost_history"].size(), solver["log"].size());
  EXPECT_LT(solver["cost_history"].back().get<double>(), solver["cost_history"][0].get<double>());
  for (const char* key : {"iteration", "cost", "alpha", "regularization", "ms"})
    EXPECT_TRUE(solver["log"][0][key].is_number()) << key;
  EXPECT_NEAR(r["z"].back()[4].get<double>(), 2 * M_PI, 0.2);  // it flipped
}

// Controller mpc: the first window's solver report, and the re-solves' stats. The circle's
// defaults re-plan a 100-step window every step: 999 re-solves of one iteration each.
TEST_F(ServerTest, CircleRunsMpcWithReSolveStats) {
  const json r = run_ok(cli_, {{"scenario", "circle"}, {"controller", {{"type", "mpc"}}}});
  expect_shape(r, 1000);
  EXPECT_EQ(r["spec"]["controller"]["type"], "mpc");
  EXPECT_EQ(r["spec"]["controller"]["mpc"],
            json({{"horizon", 100}, {"replan_every", 1}, {"max_iterations", 1}, {"delay_steps", 0}}));
  EXPECT_EQ(r["solver"]["status"], "converged");
  ASSERT_TRUE(r.contains("mpc"));
  const json& m = r["mpc"];
  EXPECT_EQ(m["replans"], 999);
  EXPECT_EQ(m["iterations"], 999);
  const json& ms = m["solve_ms"];
  EXPECT_GT(ms["p50"].get<double>(), 0.0);
  EXPECT_LE(ms["p50"].get<double>(), ms["p99"].get<double>());
  EXPECT_LE(ms["p99"].get<double>(), ms["max"].get<double>());
  EXPECT_LT(r["metrics"]["max_position_error"].get<double>(), 0.05);
  EXPECT_FALSE(r.contains("gains"));
  // Other controllers have no mpc object; a partial controller.mpc merges key by key.
  EXPECT_FALSE(run_ok(cli_, {{"scenario", "circle"}})["mpc"].is_object());
  const json d = run_ok(cli_, {{"scenario", "hover"}, {"horizon", 100},
                               {"controller", {{"type", "mpc"}, {"mpc", {{"replan_every", 10}, {"delay_steps", 3}}}}}});
  EXPECT_EQ(d["spec"]["controller"]["mpc"]["horizon"], 100);
  EXPECT_EQ(d["mpc"]["replans"], 9);  // steps 10, …, 90
}

TEST_F(ServerTest, PartialSpecMergesOverTheScenario) {
  const json r = run_ok(cli_, {{"scenario", "hover"}, {"horizon", 50}, {"controller", {{"R", {2, 3}}, {"u_max", 4}}}});
  const json& c = r["spec"]["controller"];
  EXPECT_EQ(c["R"], json({2.0, 3.0}));
  EXPECT_EQ(c["Q"], json({100.0, 10.0, 100.0, 10.0, 10.0, 1.0}));  // the hover default
  EXPECT_EQ(c["u_max"], json({4.0, 4.0}));
  EXPECT_TRUE(c["u_min"].is_null());
  EXPECT_EQ(r["spec"]["horizon"], 50);
  EXPECT_EQ(r["u"].size(), 50u);
}

TEST_F(ServerTest, EmptyBodyRunsHover) {
  const auto res = cli_.Post("/api/runs", "", "application/json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_EQ(body_json(res)["spec"]["scenario"], "hover");
}

// `curl -X POST` sends no Content-Length: no body, answered at once rather than after a timeout.
TEST_F(ServerTest, PostWithoutLengthRunsHoverAtOnce) {
  const auto started = std::chrono::steady_clock::now();
  const RawResponse res = raw_request(server_.port(), "POST /api/runs HTTP/1.1\r\n" + test_host() + "Connection: close\r\n\r\n");
  EXPECT_EQ(res.status, 200);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
}

TEST_F(ServerTest, PushesAreReproducibleBySeed) {
  const auto with_seed = [&](int seed) {
    return run_ok(cli_, {{"horizon", 300}, {"disturbance", {{"enabled", true}, {"seed", seed}}}})["z"];
  };
  const json a = with_seed(7), b = with_seed(7), c = with_seed(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, run_ok(cli_, {{"horizon", 300}})["z"]);
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

void expect_csv_matches(const std::string& csv, const json& r) {
  const auto rows = parse_csv(csv);
  const std::size_t N = r["u"].size();
  ASSERT_EQ(rows.size(), N + 2);  // header + N + 1 steps
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,x,vx,y,vy,theta,omega,u1,u2,x_des,vx_des,y_des,vy_des,theta_des,omega_des");
  for (std::size_t n = 0; n <= N; ++n) {
    const auto& row = rows[n + 1];
    ASSERT_EQ(row.size(), 15u) << n;
    EXPECT_EQ(std::stod(row[0]), r["t"][n].get<double>());
    for (int i = 0; i < 6; ++i) EXPECT_EQ(std::stod(row[1 + i]), r["z"][n][i].get<double>());
    for (int i = 0; i < 6; ++i) EXPECT_EQ(std::stod(row[9 + i]), r["z_des"][n][i].get<double>());
    if (n < N)
      for (int i = 0; i < 2; ++i) EXPECT_EQ(std::stod(row[7 + i]), r["u"][n][i].get<double>());
    else
      EXPECT_TRUE(row[7].empty() && row[8].empty());
  }
}

TEST_F(ServerTest, CsvByQueryOrAcceptHasOneRowPerStep) {
  const json spec = {{"scenario", "circle"}, {"horizon", 120}};
  const json r = run_ok(cli_, spec);
  const auto by_query = cli_.Post("/api/runs?format=csv", spec.dump(), "application/json");
  ASSERT_TRUE(by_query);
  ASSERT_EQ(by_query->status, 200);
  EXPECT_EQ(by_query->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  expect_csv_matches(by_query->body, r);
  const auto by_accept = cli_.Post("/api/runs", {{"Accept", "text/csv"}}, spec.dump(), "application/json");
  ASSERT_TRUE(by_accept);
  EXPECT_EQ(by_accept->body, by_query->body);
}

TEST_F(ServerTest, UnknownFormatIs422) {
  expect_error(cli_.Post("/api/runs?format=xml", "{}", "application/json"), 422, "invalid_field", "format");
}

TEST(Runs, ConcurrentSolvesPastTheCapAre429) {
  auto config = TestServer::default_config();
  config.max_solves = 1;
  TestServer server(config);
  std::atomic<bool> slow_done{false};
  std::thread slow([&] {
    httplib::Client cli = server.client();
    // ~a second of iLQR: 4000 steps, up to 200 iterations.
    // The short requests below can hold the one slot when this arrives: retry until it runs.
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const auto res = post_json(cli, "/api/runs", {{"scenario", "flip"}, {"horizon", 4000}, {"controller", {{"max_iterations", 200}, {"tolerance", 1e-12}}}});
      if (!res || res->status != 429) break;
    }
    slow_done = true;
  });
  httplib::Client cli = server.client();
  bool saw_429 = false;
  while (!slow_done && !saw_429) {
    const auto res = post_json(cli, "/api/runs", {{"horizon", 1}});
    ASSERT_TRUE(res);
    if (res->status == 429) {
      saw_429 = true;
      expect_error(res, 429, "too_many_requests", nullptr);
      EXPECT_EQ(res->get_header_value("Retry-After"), "1");
    }
  }
  slow.join();
  EXPECT_TRUE(saw_429);
  const auto after = post_json(cli, "/api/runs", {{"horizon", 1}});
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

}  // namespace
}  // namespace quadlab::test
