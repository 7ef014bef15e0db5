#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/number_checks.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::apps {

namespace {

struct PlanOptions {
  std::string assembly;
  std::string robot;
  bool json = false;
  long budget = 0;
  geometry::GeometryOptions geometry = geometry::contacts_only();
};

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

void print_text(const std::string& name, const graph::PlanResult& r) {
  std::cout << name << ": " << graph::to_string(r.status);
  if (r.status == graph::PlanStatus::feasible) {
    std::cout << ", " << r.sequences.size() << (r.sequences_truncated ? "+" : "") << " sequences\n";
    for (std::size_t s = 0; s < r.steps.size() && s < 10; ++s) {
      std::vector<std::string> steps;
      for (const auto& step : r.steps[s]) steps.push_back(step.part + " (" + graph::approach_text(step) + (step.held.empty() ? "" : ", holding " + joined(step.held, ", ")) + ")");
      std::cout << "  " << joined(steps, " → ") << "\n";
    }
    if (r.steps.size() > 10) std::cout << "  … " << r.steps.size() - 10 << " more (--json lists all)\n";
    return;
  }
  std::cout << " (" << r.states_visited << " states searched)\n";
  for (std::size_t d = 0; d < r.deepest_partial.size(); ++d) {
    if (r.deepest_partial[d].empty()) std::cout << "  no part can go first:\n";
    else std::cout << "  stuck after " << joined(r.deepest_partial[d], " → ") << ":\n";
    for (const auto& b : r.reasons[d]) {
      std::cout << "    " << b.part << ": " << graph::to_string(b.constraint) << (b.parts.empty() ? "" : " (" + joined(b.parts, ", ") + ")") << "\n";
    }
  }
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand(
      "plan", "Search every assembly sequence of a design with the robot model (the feasibility oracle). "
              "Exit code 0: feasible, 3: infeasible, 4: unknown (state budget spent), 2: bad input.");
  sub->add_option("assembly", o->assembly, "assembly folder or its assembly.json")->required();
  sub->add_option("--robot", o->robot, "the robot cell: paper, general, or a cell file (samples/data/robots/; docs/robot-cells.md)");
  sub->add_flag("--json", o->json, "print the result as JSON: status, feasible, sequences, steps, reasons");
  sub->add_option("--budget", o->budget, "states to search at most before answering unknown (default: the robot config's)")
      ->check(whole_number(1));
  add_geometry_options(sub, o->geometry, false);
  return {sub, [o] {
            graph::RobotConfig robot = o->robot.empty() ? graph::RobotConfig{} : graph::robot_config_named(o->robot);
            if (o->budget > 0) robot.state_budget = o->budget;
            const geometry::Assembly assembly = geometry::read_assembly(o->assembly);
            const geometry::AssemblyGeometry geometry = geometry::derive_assembly_geometry(assembly, o->geometry);
            log_geometry_warnings(geometry);
            graph::AssemblyPlanner planner(robot);
            const graph::PlanResult result = planner.plan(geometry);
            if (o->json) std::cout << graph::plan_to_json(result).dump(2) << "\n";
            else print_text(assembly.name, result);
            switch (result.status) {
              case graph::PlanStatus::feasible: return 0;
              case graph::PlanStatus::infeasible: return 3;
              case graph::PlanStatus::unknown: break;
            }
            return 4;
          }};
}

}  // namespace feasiflow::apps
