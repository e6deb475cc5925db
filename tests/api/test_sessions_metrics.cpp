// GET /api/sessions/{id}/metrics: the live run's comparison-table row with the server's own
// definitions. A finished run's row is POST /api/compare's row for the same spec and pushes; a
// partial one is checked against the cost and errors summed by hand from the recording.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "session_helpers.hpp"

namespace quadlab::test {
namespace {

// Hover with pushes, short enough to fly past its horizon within a second at top speed.
json short_hover(const char* controller) {
  return {{"scenario", "hover"},
          {"horizon", 300},
          {"controller", {{"type", controller}}},
          {"disturbance", {{"enabled", true}, {"period_steps", 50}, {"magnitude", 0.5}, {"seed", 4}}}};
}

std::string metrics_path(const std::string& id, const std::string& query = "") {
  return session_path(id) + "/metrics" + query;
}

json get_metrics(httplib::Client& cli, const std::string& id, const std::string& query = "") {
  const auto res = cli.Get(metrics_path(id, query).c_str());
  EXPECT_TRUE(res && res->status == 200) << (res ? res->body : httplib::to_string(res.error()));
  return body_json(res);
}

void expect_close(const json& got, const json& want, const char* key) {
  const double g = got[key].get<double>(), w = want[key].get<double>();
  EXPECT_NEAR(g, w, 1e-9 * std::max(1.0, std::abs(w))) << key;
}

class SessionMetricsTest : public ServerTest {};

TEST_F(SessionMetricsTest, AFinishedRunScoresAsTheSameRunCompared) {
  for (const char* controller : {"lqr", "ilqr"}) {
    const json view = create_session(cli_, short_hover(controller), 8.0);
    ASSERT_FALSE(view.is_null());
    const std::string id = view["id"];
    ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() > 320; }, 10000ms)) << controller;
    const json live = get_metrics(cli_, id);
    EXPECT_EQ(live["steps"], 301) << "z_0..z_N, not the held steps after N";
    EXPECT_DOUBLE_EQ(live["t"].get<double>(), 3.0);

    const json doc = {{"base", short_hover(controller)}, {"variants", {{{"name", "same"}}}}};
    const auto res = post_json(cli_, "/api/compare", doc);
    ASSERT_TRUE(res && res->status == 200);
    const json row = body_json(res)["table"][0];
    for (const char* key : {"cost", "max_position_error", "rms_position_error", "max_abs_u"})
      expect_close(live["metrics"], row, key);
    EXPECT_EQ(live["metrics"]["saturated_steps"], row["saturated_steps"]);
    EXPECT_EQ(live["metrics"]["settle_time"].is_null(), row["settle_time"].is_null());
    if (!row["settle_time"].is_null()) expect_close(live["metrics"], row, "settle_time");
  }
}

TEST_F(SessionMetricsTest, APartialRunCountsTheStagesFlownAndNoTerminalTerm) {
  const json view = create_session(cli_, short_hover("lqr"), 1.0);
  ASSERT_FALSE(view.is_null());
  const std::string id = view["id"];
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() >= 60; }));
  ASSERT_EQ(command(cli_, id, {{"action", "pause"}})->status, 200);
  const json r = body_json(cli_.Get((session_path(id) + "/recording").c_str()));
  const json spec = get_view(cli_, id)["spec"];
  const int K = 40;
  const json m = get_metrics(cli_, id, "?steps=" + std::to_string(K));
  ASSERT_EQ(m["steps"], K);
  EXPECT_EQ(m["t"], r["t"][K - 1]);

  // By hand: J = Σ_{n < K−1} ½(z̄ᵀQz̄ + ūᵀRū), ū = u − m·g/2; errors over z_0..z_{K−1}.
  const double hover = spec["model"]["mass"].get<double>() * spec["model"]["gravity"].get<double>() / 2;
  double J = 0.0, max_e = 0.0, sum_e2 = 0.0, max_u = 0.0;
  for (int n = 0; n < K; ++n) {
    const json &z = r["z"][n], &zd = r["z_des"][n], &u = r["u"][n];
    const double e2 = std::pow(z[0].get<double>() - zd[0].get<double>(), 2) + std::pow(z[2].get<double>() - zd[2].get<double>(), 2);
    max_e = std::max(max_e, std::sqrt(e2));
    sum_e2 += e2;
    if (n == K - 1) break;  // its control has no next state yet
    for (int k = 0; k < 6; ++k) J += 0.5 * spec["controller"]["Q"][k].get<double>() * std::pow(z[k].get<double>() - zd[k].get<double>(), 2);
    for (int k = 0; k < 2; ++k) {
      J += 0.5 * spec["controller"]["R"][k].get<double>() * std::pow(u[k].get<double>() - hover, 2);
      max_u = std::max(max_u, std::abs(u[k].get<double>()));
    }
  }
  const json want = {{"cost", J}, {"max_position_error", max_e}, {"rms_position_error", std::sqrt(sum_e2 / K)}, {"max_abs_u", max_u}};
  for (const char* key : {"cost", "max_position_error", "rms_position_error", "max_abs_u"}) expect_close(m["metrics"], want, key);
  EXPECT_EQ(m["metrics"]["saturated_steps"], 0);

  // More steps than recorded: every recorded one.
  EXPECT_EQ(get_metrics(cli_, id, "?steps=999999")["steps"], r["count"]);
}

TEST_F(SessionMetricsTest, BadStepsAndUnknownSessionsAreRefused) {
  const json view = create_session(cli_, short_hover("lqr"));
  ASSERT_FALSE(view.is_null());
  const std::string id = view["id"];
  for (const char* bad : {"0", "-3", "abc", "1.5", ""})
    expect_error(cli_.Get(metrics_path(id, std::string("?steps=") + bad).c_str()), 422, "invalid_field", "steps");
  expect_error(cli_.Get(metrics_path("s-nope").c_str()), 404, "not_found", nullptr);
}

}  // namespace
}  // namespace quadlab::test
