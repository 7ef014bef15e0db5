#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <vector>

#include "apps/commands.h"
#include "apps/design_names.h"
#include "apps/geometry_options.h"
#include "apps/number_checks.h"
#include "common/output_schema.h"
#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"

namespace feasiflow::apps {

namespace {

struct PlanOptions {
  std::vector<std::string> assemblies;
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
      "plan", "Search every assembly sequence of each design with the robot model (the feasibility oracle). "
              "Exit code 0: all feasible, 3: any infeasible, else 4: any unknown (state budget spent), 2: bad input.");
  sub->add_option("assemblies", o->assemblies, "assembly folders or assembly.json files")->required();
  sub->add_option("--robot", o->robot, "the robot cell: paper (default), general, or a cell file (samples/data/robots/; docs/robot-cells.md)");
  sub->add_flag("--json", o->json, "print JSON (docs/formats.md, schema feasiflow.plan): per design its name, path, status, feasible, sequences, steps, reasons");
  sub->add_option("--budget", o->budget, "states to search at most per design before answering unknown (default: the robot cell's)")
      ->check(whole_number(1));
  add_geometry_options(sub, o->geometry, false);
  return {sub, [o] {
            graph::RobotConfig robot = o->robot.empty() ? graph::RobotConfig{} : graph::robot_config_named(o->robot);
            if (o->budget > 0) robot.state_budget = o->budget;
            // Every design read first: a bad one is reported before any verdict is printed.
            std::vector<geometry::Assembly> assemblies;
            for (const std::string& path : o->assemblies) assemblies.push_back(geometry::read_assembly(path));
            std::vector<std::string> names;
            for (const geometry::Assembly& a : assemblies) names.push_back(a.name);
            // Two designs of one name are told apart by their paths.
            const std::vector<std::string> shown = design_display_names(names, o->assemblies);
            graph::AssemblyPlanner planner(robot);
            nlohmann::json designs = nlohmann::json::array();
            bool any_infeasible = false, any_unknown = false;
            for (std::size_t i = 0; i < assemblies.size(); ++i) {
              const geometry::AssemblyGeometry geometry = geometry::derive_assembly_geometry(assemblies[i], o->geometry);
              log_geometry_warnings(geometry);
              const graph::PlanResult result = planner.plan(geometry);
              any_infeasible = any_infeasible || result.status == graph::PlanStatus::infeasible;
              any_unknown = any_unknown || result.status == graph::PlanStatus::unknown;
              if (o->json) {
                nlohmann::json d = graph::plan_to_json(result);
                d["design"] = assemblies[i].name;
                d["path"] = o->assemblies[i];
                designs.push_back(std::move(d));
                continue;
              }
              print_text(shown[i], result);
            }
            if (o->json) std::cout << common::with_schema("plan", {{"robot", graph::robot_config_to_json(robot)}, {"designs", designs}}).dump(2) << "\n";
            return any_infeasible ? 3 : any_unknown ? 4 : 0;
          }};
}

}  // namespace feasiflow::apps
