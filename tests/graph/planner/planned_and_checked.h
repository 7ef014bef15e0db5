// The general-cell tests' one planning step: plan, then re-check the first sequences independently.
#pragma once

#include <gtest/gtest.h>

#include "graph/planner/assembly_planner.h"

namespace feasiflow::test {

// The general cell with `arms` arms.
inline graph::RobotConfig general_cell(int arms = 1) {
  graph::RobotConfig robot = graph::robot_config_named("general");
  robot.general.arms = arms;
  return robot;
}

// Plans g; the first ten sequences must pass check_sequence (which builds a planner of its own
// each time).
inline graph::PlanResult planned_and_checked(const geometry::AssemblyGeometry& g, const graph::RobotConfig& robot) {
  graph::AssemblyPlanner planner(robot);
  graph::PlanResult r = planner.plan(g);
  for (std::size_t s = 0; s < r.steps.size() && s < 10; ++s) {
    const auto problem = planner.check_sequence(g, r.steps[s]);
    EXPECT_FALSE(problem.has_value()) << *problem;
  }
  return r;
}

}  // namespace feasiflow::test
