#pragma once
// The study's five tasks as default specs (ERRATA.md gives the references and schedules).
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "quadlab/problem.hpp"
#include "quadlab/spec.hpp"

namespace quadlab {

struct Scenario {
  std::string name;
  std::string description;
  Spec spec;
};

namespace detail {

inline Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

// Hover and circle weights: position errors cost most, velocities and spin are damped.
inline Spec lqr_base() {
  Spec s;
  s.horizon = 1000;
  s.controller.type = ControllerType::lqr;
  s.controller.Q = vec6(100, 10, 100, 10, 10, 1);
  s.controller.R = Vec2::Ones();
  // MPC: a 1 s sliding window re-solved every step with one warm iteration (≈0.1 ms a step).
  s.controller.mpc = {.horizon = 100, .replan_every = 1, .max_iterations = 1, .delay_steps = 0};
  return s;
}

inline Spec hover() {
  Spec s = lqr_base();
  s.scenario = "hover";
  return s;
}

inline Spec circle(const char* name, double theta) {
  Spec s = lqr_base();
  s.scenario = name;
  s.controller.type = ControllerType::tvlqr;
  s.reference.type = ReferenceType::circle;
  s.reference.theta = theta;
  s.initial_state = circle_point(s.reference, s.model.dt, 0);  // on the circle, at (1, 0)
  s.on_end = OnEnd::loop;
  return s;
}

// The iLQR tasks: N = 1000 from rest at the origin, R = identity, weight schedules from ERRATA.
inline Spec ilqr_task(const char* name, std::vector<Segment> schedule) {
  Spec s;
  s.scenario = name;
  s.horizon = 1000;
  s.reference.type = ReferenceType::schedule;
  s.controller.type = ControllerType::ilqr;
  s.controller.Q = vec6(5, 2, 5, 2, 2, 2);
  s.controller.R = Vec2::Ones();
  s.controller.schedule = std::move(schedule);
  // MPC: a shrinking horizon to N (the plain iLQR problem's tail), re-solved every 10 steps.
  s.controller.mpc = {.horizon = 0, .replan_every = 10, .max_iterations = 2, .delay_steps = 0};
  return s;
}

inline Spec vertical() {
  const double pi = std::numbers::pi;
  return ilqr_task("vertical", {
                                   {0, 400, vec6(5, 2, 5, 2, 2, 2), Vec6::Zero()},
                                   {400, 500, vec6(100, 2, 100, 2, 200, 2), vec6(3, 0, 3, 0, pi / 2, 0)},
                                   {500, 600, vec6(200, 2, 200, 2, 100, 2), Vec6::Zero()},
                                   {600, 1000, vec6(5, 2, 5, 2, 2, 2), Vec6::Zero()},
                               });
}

inline Spec flip() {
  const double pi = std::numbers::pi;
  return ilqr_task("flip", {
                               {0, 400, vec6(5, 2, 5, 2, 2, 2), Vec6::Zero()},
                               {400, 500, vec6(100, 2, 100, 2, 200, 2), vec6(1.5, 0, 3, 0, pi, 0)},
                               {500, 1000, vec6(20, 2, 20, 2, 100, 2), vec6(3, 0, 0, 0, 2 * pi, 0)},
                           });
}

}  // namespace detail

inline const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = {
      {"hover", "LQR holds the vehicle at the origin (study Part 2); turn the pushes on to test it.", detail::hover()},
      {"circle", "TV-LQR tracks a 1 m circle in 10 s at θ = 0 (study Part 3).", detail::circle("circle", 0.0)},
      {"circle_pi4", "The circle asking for θ = π/4, which cannot be held (study §3.5).",
       detail::circle("circle_pi4", std::numbers::pi / 4)},
      {"vertical", "iLQR: stand vertical (θ = π/2) at (3, 3) around t = 4.5 s, then return (study §4.1).",
       detail::vertical()},
      {"flip", "iLQR: a full flip over (1.5, 3), ending at (3, 0) with θ = 2π (study §4.2).", detail::flip()},
  };
  return all;
}

inline std::optional<Spec> scenario_spec(std::string_view name) {
  for (const Scenario& s : scenarios())
    if (s.name == name) return s.spec;
  return std::nullopt;
}

}  // namespace quadlab
