// GET /api/health and GET /api/scenarios[/{name}].
#include <cmath>
#include <vector>

#include "quadlab/scenarios.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

TEST_F(ServerTest, HealthSaysOkWithVersionAndSessionCount) {
  const auto res = cli_.Get("/api/health");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
  const auto j = body_json(res);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["version"].is_string());
  EXPECT_EQ(j["sessions"], 0);
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

// Every field of a spec's JSON against the library's Spec struct (not the server's codec).
void expect_spec_is(const nlohmann::json& j, const Spec& s, const std::string& name) {
  const auto vec = [](const auto& v) {
    std::vector<double> out(v.data(), v.data() + v.size());
    return nlohmann::json(out);
  };
  const auto limit = [](const Vec2& v) {  // ±∞ is "no limit": null, and null for both sides unlimited
    if (!std::isfinite(v[0]) && !std::isfinite(v[1])) return nlohmann::json(nullptr);
    nlohmann::json out = nlohmann::json::array();
    for (int i = 0; i < 2; ++i) out.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nlohmann::json(nullptr));
    return out;
  };
  SCOPED_TRACE(name);
  EXPECT_EQ(j["scenario"], s.scenario);
  EXPECT_EQ(j["horizon"], s.horizon);
  EXPECT_EQ(j["model"]["mass"], s.model.mass);
  EXPECT_EQ(j["model"]["inertia"], s.model.inertia);
  EXPECT_EQ(j["model"]["arm"], s.model.arm);
  EXPECT_EQ(j["model"]["gravity"], s.model.gravity);
  EXPECT_EQ(j["model"]["dt"], s.model.dt);
  EXPECT_EQ(j["model"]["integrator"], s.model.integrator == Integrator::rk4 ? "rk4" : "euler");
  EXPECT_EQ(j["initial_state"], vec(s.initial_state));
  const char* references[] = {"setpoint", "circle", "schedule"};
  EXPECT_EQ(j["reference"]["type"], references[static_cast<int>(s.reference.type)]);
  EXPECT_EQ(j["reference"]["target"], vec(s.reference.target));
  EXPECT_EQ(j["reference"]["radius"], s.reference.radius);
  EXPECT_EQ(j["reference"]["period_steps"], s.reference.period_steps);
  EXPECT_EQ(j["reference"]["theta"], s.reference.theta);
  const nlohmann::json& c = j["controller"];
  const char* controllers[] = {"lqr", "tvlqr", "ilqr", "mpc"};
  EXPECT_EQ(c["type"], controllers[static_cast<int>(s.controller.type)]);
  EXPECT_EQ(c["Q"], vec(s.controller.Q));
  EXPECT_EQ(c["R"], vec(s.controller.R));
  ASSERT_EQ(c["schedule"].size(), s.controller.schedule.size());
  for (std::size_t k = 0; k < s.controller.schedule.size(); ++k) {
    EXPECT_EQ(c["schedule"][k]["from"], s.controller.schedule[k].from);
    EXPECT_EQ(c["schedule"][k]["to"], s.controller.schedule[k].to);
    EXPECT_EQ(c["schedule"][k]["Q"], vec(s.controller.schedule[k].Q));
    EXPECT_EQ(c["schedule"][k]["target"], vec(s.controller.schedule[k].target));
  }
  EXPECT_EQ(c["u_min"], limit(s.controller.u_min));
  EXPECT_EQ(c["u_max"], limit(s.controller.u_max));
  EXPECT_EQ(c["max_iterations"], s.controller.max_iterations);
  EXPECT_EQ(c["tolerance"], s.controller.tolerance);
  EXPECT_EQ(c["initial_controls"], s.controller.initial_controls == InitialControls::hover ? "hover" : "zeros");
  EXPECT_EQ(c["mpc"]["horizon"], s.controller.mpc.horizon);
  EXPECT_EQ(c["mpc"]["replan_every"], s.controller.mpc.replan_every);
  EXPECT_EQ(c["mpc"]["max_iterations"], s.controller.mpc.max_iterations);
  EXPECT_EQ(c["mpc"]["delay_steps"], s.controller.mpc.delay_steps);
  EXPECT_EQ(c["mpc"].size(), 4u);
  EXPECT_EQ(j["disturbance"]["enabled"], s.disturbance.enabled);
  EXPECT_EQ(j["disturbance"]["period_steps"], s.disturbance.period_steps);
  EXPECT_EQ(j["disturbance"]["magnitude"], s.disturbance.magnitude);
  EXPECT_EQ(j["disturbance"]["seed"], s.disturbance.seed);
  EXPECT_EQ(j["on_end"], s.on_end == OnEnd::loop ? "loop" : "hold");
}

TEST_F(ServerTest, ScenariosListsEveryScenarioWithItsSpec) {
  const auto res = cli_.Get("/api/scenarios");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const auto list = body_json(res)["scenarios"];
  ASSERT_EQ(list.size(), scenarios().size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i]["name"], scenarios()[i].name);
    EXPECT_EQ(list[i]["description"], scenarios()[i].description);
    expect_spec_is(list[i]["spec"], scenarios()[i].spec, scenarios()[i].name);
  }
}

TEST_F(ServerTest, ScenarioByNameIsItsDefaultSpecAndRoundTrips) {
  for (const Scenario& s : scenarios()) {
    const auto res = cli_.Get("/api/scenarios/" + s.name);
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const nlohmann::json spec = body_json(res);
    expect_spec_is(spec, s.spec, s.name);
    // Sending the default spec back changes nothing.
    const auto run = post_json(cli_, "/api/runs", spec);
    ASSERT_TRUE(run);
    ASSERT_EQ(run->status, 200) << s.name << ": " << run->body.substr(0, 200);
    EXPECT_EQ(body_json(run)["spec"], spec) << s.name;
  }
}

}  // namespace
}  // namespace quadlab::test

namespace quadlab::test {
namespace {

// httplib's default SO_REUSEPORT would let a second server share the port unnoticed.
TEST(Serve, ASecondServerCannotTakeTheSamePort) {
  TestServer first;
  server::App second(TestServer::default_config());
  EXPECT_FALSE(second.http().bind_to_port("127.0.0.1", first.port()));
}

}  // namespace
}  // namespace quadlab::test
