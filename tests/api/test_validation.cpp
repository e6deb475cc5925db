// Every validation rule of the spec, through POST /api/runs: a 422 invalid_field naming the field.
// (test_cli.cpp checks that the CLI gives the same answers for the same input.)
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

struct Case {
  const char* body;   // sent as written, so that 1e999 and "NaN" reach the server untouched
  const char* field;  // nullptr: no single field at fault (field is null)
};

// Flip's schedule with one segment changed, for the schedule cases.
#define FLIP_SCHEDULE(third) \
  R"({"scenario": "flip", "controller": {"schedule": [{"from": 0, "to": 400, "Q": [5,2,5,2,2,2]}, )" \
  R"({"from": 400, "to": 500, "Q": [100,2,100,2,200,2]}, )" third "]}}"

const Case kCases[] = {
    // the model
    {R"({"model": {"mass": -0.6}})", "model.mass"},
    {R"({"model": {"mass": 0}})", "model.mass"},
    {R"({"model": {"inertia": 0}})", "model.inertia"},
    {R"({"model": {"arm": -0.2}})", "model.arm"},
    {R"({"model": {"dt": 0}})", "model.dt"},
    {R"({"model": {"dt": -0.01}})", "model.dt"},
    {R"({"model": {"gravity": -9.81}})", "model.gravity"},
    {R"({"model": {"integrator": "midpoint"}})", "model.integrator"},
    // NaN and Inf in every spelling JSON allows
    {R"({"model": {"mass": "NaN"}})", "model.mass"},
    {R"({"model": {"mass": 1e999}})", "model.mass"},
    {R"({"model": {"dt": -1e999}})", "model.dt"},
    {R"({"initial_state": [0, 0, "Infinity", 0, 0, 0]})", "initial_state[2]"},
    {R"({"controller": {"R": [1, "nan"]}})", "controller.R[1]"},
    {R"({"controller": {"tolerance": 1e400}})", "controller.tolerance"},
    // the horizon
    {R"({"horizon": 0})", "horizon"},
    {R"({"horizon": -5})", "horizon"},
    {R"({"horizon": 100001})", "horizon"},
    {R"({"horizon": 1e12})", "horizon"},
    {R"({"horizon": 10.5})", "horizon"},
    {R"({"horizon": "1000"})", "horizon"},
    // weights
    {R"({"controller": {"R": [1, 0]}})", "controller.R[1]"},
    {R"({"controller": {"R": [-1, 1]}})", "controller.R[0]"},
    {R"({"controller": {"R": [1]}})", "controller.R"},
    {R"({"controller": {"R": 1}})", "controller.R"},
    {R"({"controller": {"Q": [1, 1, 1, -1, 1, 1]}})", "controller.Q[3]"},
    {R"({"controller": {"Q": [1, 1, 1, 1, 1]}})", "controller.Q"},
    {R"({"controller": {"Q": [1, 1, 1, 1, 1, 1, 1]}})", "controller.Q"},
    // the schedule
    {FLIP_SCHEDULE(R"({"from": 500, "to": 400, "Q": [20,2,20,2,100,2]})"), "controller.schedule[2].to"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 500, "Q": [20,2,20,2,100,2]})"), "controller.schedule[2].to"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1001, "Q": [20,2,20,2,100,2]})"), "controller.schedule[2].to"},
    {FLIP_SCHEDULE(R"({"from": -1, "to": 1000, "Q": [20,2,20,2,100,2]})"), "controller.schedule[2].from"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1000, "Q": [20,2,20,2,-100,2]})"), "controller.schedule[2].Q[4]"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1000, "Q": [20,2,20,2,100]})"), "controller.schedule[2].Q"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1000, "Q": [20,2,20,2,100,2], "target": [3,0,0]})"),
     "controller.schedule[2].target"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1000})"), "controller.schedule[2].Q"},
    {FLIP_SCHEDULE(R"({"from": 500, "to": 1000, "Q": [20,2,20,2,100,2], "weight": 1})"),
     "controller.schedule[2].weight"},
    {FLIP_SCHEDULE(R"(7)"), "controller.schedule[2]"},
    {R"({"scenario": "flip", "horizon": 900})", "controller.schedule[2].to"},
    {R"({"controller": {"schedule": {"from": 0}}})", "controller.schedule"},
    // thrust limits
    {R"({"controller": {"u_min": 5, "u_max": 1}})", "controller.u_min"},
    {R"({"controller": {"u_min": [0, 4], "u_max": [5, 3]}})", "controller.u_min"},
    {R"({"controller": {"u_min": [0, 1, 2]}})", "controller.u_min"},
    {R"({"controller": {"u_max": "none"}})", "controller.u_max"},
    // names: scenario, fields at any depth, controller type, enums
    {R"({"scenario": "loop_the_loop"})", "scenario"},
    {R"({"scenario": 3})", "scenario"},
    {R"({"colour": "red"})", "colour"},
    {R"({"model": {"mas": 0.6}})", "model.mas"},
    {R"({"controller": {"gain": 1}})", "controller.gain"},
    {R"({"reference": {"radius": 1, "centre": [0, 0]}})", "reference.centre"},
    {R"({"disturbance": {"enabled": true, "size": 1}})", "disturbance.size"},
    {R"({"controller": {"type": "pid"}})", "controller.type"},
    {R"({"reference": {"type": "spiral"}})", "reference.type"},
    {R"({"controller": {"initial_controls": "random"}})", "controller.initial_controls"},
    {R"({"on_end": "explode"})", "on_end"},
    // wrong types
    {R"({"model": 0.6})", "model"},
    {R"({"initial_state": "origin"})", "initial_state"},
    {R"({"initial_state": [0, 0, 0, 0, 0]})", "initial_state"},
    {R"({"initial_state": [0, 0, 0, 0, 0, null]})", "initial_state[5]"},
    {R"({"disturbance": {"enabled": 1}})", "disturbance.enabled"},
    {R"({"model": {"mass": true}})", "model.mass"},
    {R"([])", nullptr},
    {R"("hover")", nullptr},
    // iLQR settings and the work budget
    {R"({"scenario": "flip", "controller": {"max_iterations": 0}})", "controller.max_iterations"},
    {R"({"scenario": "flip", "controller": {"max_iterations": 1001}})", "controller.max_iterations"},
    {R"({"scenario": "flip", "controller": {"tolerance": 0}})", "controller.tolerance"},
    {R"({"scenario": "flip", "controller": {"tolerance": -1e-6}})", "controller.tolerance"},
    {R"({"scenario": "flip", "horizon": 100000, "controller": {"max_iterations": 1000}})", "controller.max_iterations"},
    // MPC settings and its work budget
    {R"({"controller": {"mpc": {"horizon": -1}}})", "controller.mpc.horizon"},
    {R"({"controller": {"mpc": {"replan_every": 0}}})", "controller.mpc.replan_every"},
    {R"({"controller": {"mpc": {"replan_every": 1.5}}})", "controller.mpc.replan_every"},
    {R"({"controller": {"mpc": {"max_iterations": 0}}})", "controller.mpc.max_iterations"},
    {R"({"controller": {"mpc": {"max_iterations": 1001}}})", "controller.mpc.max_iterations"},
    {R"({"controller": {"mpc": {"delay_steps": -1}}})", "controller.mpc.delay_steps"},
    {R"({"controller": {"mpc": {"delay": 1}}})", "controller.mpc.delay"},
    {R"({"controller": {"mpc": 100}})", "controller.mpc"},
    {R"({"horizon": 100000, "controller": {"type": "mpc", "mpc": {"horizon": 100, "replan_every": 1}}})",
     "controller.mpc.max_iterations"},
    {R"({"scenario": "flip", "controller": {"type": "mpc", "mpc": {"replan_every": 1, "max_iterations": 10}}})",
     "controller.mpc.max_iterations"},
    {R"({"scenario": "flip", "horizon": 100000, "controller": {"type": "mpc"}})", "controller.max_iterations"},
    // pushes
    {R"({"disturbance": {"period_steps": 0}})", "disturbance.period_steps"},
    {R"({"disturbance": {"magnitude": -1}})", "disturbance.magnitude"},
    {R"({"disturbance": {"seed": -1}})", "disturbance.seed"},
    {R"({"disturbance": {"seed": 1.5}})", "disturbance.seed"},
    // the reference
    {R"({"reference": {"radius": 0}})", "reference.radius"},
    {R"({"reference": {"radius": -1}})", "reference.radius"},
    {R"({"reference": {"period_steps": 0}})", "reference.period_steps"},
    {R"({"reference": {"target": [0, 0, 0, 0, 0, 1e7]}})", "reference.target[5]"},
};

TEST_F(ServerTest, EveryValidationRuleNamesItsField) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.body);
    expect_error(cli_.Post("/api/runs", c.body, "application/json"), 422, "invalid_field", c.field);
  }
}

TEST_F(ServerTest, BudgetMessageSaysWhatToLower) {
  const auto res = cli_.Post("/api/runs", R"({"scenario": "flip", "horizon": 100000, "controller": {"max_iterations": 1000}})",
                             "application/json");
  const std::string message = body_json(res)["error"]["message"];
  EXPECT_NE(message.find("budget"), std::string::npos) << message;
}

TEST_F(ServerTest, MpcBudgetMessageCountsTheReSolves) {
  const auto res = cli_.Post("/api/runs", R"({"scenario": "flip", "controller": {"type": "mpc", "mpc": {"replan_every": 1, "max_iterations": 10}}})",
                             "application/json");
  const std::string message = body_json(res)["error"]["message"];
  EXPECT_NE(message.find("budget"), std::string::npos) << message;
  EXPECT_NE(message.find("replan_every"), std::string::npos) << message;
}

TEST_F(ServerTest, ValidRangeEdgesAreAccepted) {
  const char* bodies[] = {
      R"({"horizon": 1})",
      R"({"controller": {"Q": [0, 0, 0, 0, 0, 0]}})",
      R"({"model": {"gravity": 0}})",
      R"({"disturbance": {"enabled": true, "magnitude": 0, "period_steps": 1, "seed": 18446744073709551615}})",
      R"({"horizon": 5.0})",
      R"({"controller": {"u_min": null, "u_max": [null, 10]}})",
      R"({"scenario": "flip", "horizon": 1000, "controller": {"max_iterations": 1}})",
      R"({"scenario": "flip", "controller": {"type": "mpc", "mpc": {"horizon": 0, "replan_every": 1, "max_iterations": 3}}})",
      R"({"horizon": 100000, "controller": {"type": "mpc", "mpc": {"horizon": 100, "replan_every": 20, "max_iterations": 1}}})",
  };
  for (const char* body : bodies) {
    const auto res = cli_.Post("/api/runs", body, "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << body << " → " << res->body.substr(0, 300);
  }
}

}  // namespace
}  // namespace quadlab::test
