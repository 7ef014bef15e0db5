// The planner on what real designs bring: a support plane that is not z = 0, parts the fingers do
// not fit, a crossing at a part's centre, and designs where no part can go first.
#include <gtest/gtest.h>

#include <set>

#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

struct BoxPart {
  std::string id;
  Eigen::Vector3d lo, hi;  // world (mm); each part's frame is the world frame
};

// Writes boxes as parts of an assembly (optionally with a table height) and derives its geometry.
geometry::AssemblyGeometry box_assembly(const test::TemporaryFolder& folder, const std::vector<BoxPart>& parts,
                                        const std::string& table_z = "") {
  std::string json = "{\"name\": \"boxes\"" + (table_z.empty() ? "" : ", \"table_z\": " + table_z) + ", \"parts\": [";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    test::export_mesh(test::box_mesh(parts[i].lo, parts[i].hi), folder.path() / (parts[i].id + ".obj"), "obj");
    json += std::string(i ? "," : "") + "{\"id\": \"" + parts[i].id + "\", \"mesh\": \"" + parts[i].id + ".obj\", \"pose\": " +
            test::pose_json(0, 0, 0, 0) + "}";
  }
  test::write_text(folder.path() / "assembly.json", json + "]}");
  return geometry::derive_assembly_geometry(geometry::read_assembly(folder.path()));
}

std::set<std::vector<std::string>> sequences(const graph::PlanResult& r) { return {r.sequences.begin(), r.sequences.end()}; }

// A design lifted 100 mm (a CAD origin below it) plans as it does on the table: the lowest point
// is the table unless the file says otherwise.
TEST(PlannerOnRealParts, TheLowestPointIsTheTableByDefault) {
  test::TemporaryFolder on_table, lifted;
  const std::vector<BoxPart> stack{{"base", {0, 0, 0}, {200, 40, 40}}, {"top", {0, 0, 40}, {200, 40, 80}}};
  std::vector<BoxPart> up = stack;
  for (auto& p : up) p.lo.z() += 100, p.hi.z() += 100;
  const auto a = box_assembly(on_table, stack), b = box_assembly(lifted, up);
  EXPECT_DOUBLE_EQ(a.table_z_mm, 0.0);
  EXPECT_DOUBLE_EQ(b.table_z_mm, 100.0);
  EXPECT_DOUBLE_EQ(b.parts[0].world_mesh.vertices_mm.col(2).minCoeff(), 0.0);
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const auto ra = planner.plan(a), rb = planner.plan(b);
  ASSERT_EQ(ra.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(ra), sequences(rb));
  EXPECT_EQ(sequences(ra), (std::set<std::vector<std::string>>{{"base", "top"}, {"top", "base"}}));
}

// A table given above the design's lowest point: the part reaching 5 mm through it can never be
// placed, and the verdict says so for it.
TEST(PlannerOnRealParts, APartThroughTheTableIsBelowTable) {
  test::TemporaryFolder folder;
  const auto g = box_assembly(folder, {{"sunk", {0, 0, -5}, {200, 40, 40}}, {"top", {0, 0, 40}, {200, 40, 80}}}, "0");
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_FALSE(r.reasons.empty());
  std::set<std::string> named;
  for (const auto& list : r.reasons) {
    for (const auto& b : list) {
      named.insert(b.part);
      if (b.part == "sunk") {
        EXPECT_EQ(b.constraint, graph::Constraint::below_table);
      }
    }
  }
  EXPECT_EQ(named.count("sunk"), 1u);
}

// A 10 mm cube under 20 mm wide fingers has no grasp: the reason is no_grasp, not a finger below
// the table 300 mm above it.
TEST(PlannerOnRealParts, APartTheFingersDoNotFitHasNoGrasp) {
  test::TemporaryFolder folder;
  const auto g = box_assembly(folder, {{"pin", {0, 0, 300}, {10, 10, 310}}, {"stand", {-100, -5, 0}, {110, 15, 300}}});
  graph::RobotConfig robot;
  robot.approach_directions = {graph::ApproachDirection::top};
  graph::AssemblyPlanner planner(robot);
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  bool pin_named = false;
  for (const auto& list : r.reasons) {
    for (const auto& b : list) {
      if (b.part != "pin") continue;
      pin_named = true;
      EXPECT_EQ(b.constraint, graph::Constraint::no_grasp);
    }
  }
  EXPECT_TRUE(pin_named);
}

TEST(PlannerOnRealParts, WhenNoPartCanGoFirstEveryPartHasItsReason) {
  test::TemporaryFolder folder;
  // Both parts 10 mm long: no grasp for either.
  const auto g = box_assembly(folder, {{"a", {0, 0, 0}, {10, 10, 10}}, {"b", {0, 0, 10}, {10, 10, 20}}});
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{}}));
  ASSERT_EQ(r.reasons.size(), 1u);
  ASSERT_EQ(r.reasons[0].size(), 2u);
  for (const auto& b : r.reasons[0]) EXPECT_EQ(b.constraint, graph::Constraint::no_grasp) << b.part;
}

// A cross lap: beam "under" along x on the table, beam "over" (20 mm high) across it at both
// centres. A centre grasp of either beam puts a finger into the other — infeasible with the
// default centre grasp; with grasps every 50 mm along the length the fingers hold each beam beside
// the crossing, so either goes first ("under" then slides in below "over" along its axis, from the
// side its fingers do not cross "over").
TEST(PlannerOnRealParts, GraspsAlongTheLengthClearACrossingAtTheCentre) {
  test::TemporaryFolder folder;
  const auto g = box_assembly(folder, {{"under", {-150, -20, 0}, {150, 20, 40}}, {"over", {-20, -150, 40}, {20, 150, 60}}});
  graph::AssemblyPlanner centre_only(graph::RobotConfig{});
  const graph::PlanResult r = centre_only.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  for (const auto& list : r.reasons) {
    for (const auto& b : list) EXPECT_EQ(b.constraint, graph::Constraint::gripper_collision) << b.part;
  }
  graph::RobotConfig robot;
  robot.grasp_spacing_mm = 50.0;
  graph::AssemblyPlanner along_length(robot);
  const graph::PlanResult s = along_length.plan(g);
  ASSERT_EQ(s.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(s), (std::set<std::vector<std::string>>{{"under", "over"}, {"over", "under"}}));
  for (const auto& steps : s.steps) {
    EXPECT_NE(steps[1].grasp_description.find("mm from its centre"), std::string::npos) << steps[1].grasp_description;
    EXPECT_FALSE(along_length.check_sequence(g, steps).has_value());
  }
}

}  // namespace
}  // namespace feasiflow
