#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"
#include "samples/generator/assembly_generator.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using Sequences = std::set<std::vector<std::string>>;

struct PlacedPart {
  std::string id, type;
  double angle_deg, x, y, z;
};

// Writes an assembly of catalog parts into folder and derives its geometry.
geometry::AssemblyGeometry catalog_assembly(const test::TemporaryFolder& folder, const std::vector<PlacedPart>& parts) {
  samples::write_part_catalog(folder.path() / "parts");
  std::string json = "{\"name\": \"t\", \"parts\": [";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PlacedPart& p = parts[i];
    json += std::string(i ? "," : "") + "{\"id\": \"" + p.id + "\", \"type\": \"" + p.type + "\", \"mesh\": \"../parts/" + p.type +
            ".obj\", \"pose\": " + test::pose_json(p.angle_deg, p.x, p.y, p.z) + "}";
  }
  test::write_text(folder.path() / "a/assembly.json", json + "]}");
  return geometry::derive_assembly_geometry(geometry::read_assembly(folder.path() / "a"));
}

// Every returned sequence passes the independent step-by-step check.
void expect_sequences_verified(graph::AssemblyPlanner& planner, const geometry::AssemblyGeometry& g,
                               const graph::PlanResult& r) {
  ASSERT_EQ(r.sequences.size(), r.steps.size());
  for (const auto& steps : r.steps) {
    const auto problem = planner.check_sequence(g, steps);
    EXPECT_FALSE(problem.has_value()) << *problem;
  }
}

const graph::BlockedPart* reason_for(const graph::PlanResult& r, const std::string& part) {
  for (const auto& list : r.reasons) {
    for (const auto& b : list) {
      if (b.part == part) return &b;
    }
  }
  return nullptr;
}

// The L joint, by hand: the bracket sits in the inner corner and is pinched across its outer
// faces, so it cannot go in once both profiles are there (a finger would be inside a profile).
// Every other order works: p0 b0 p1, p1 b0 p0, b0 p0 p1, b0 p1 p0.
TEST(AssemblyPlanner, LJointHasTheFourSequencesWorkedOutByHand) {
  const auto g = test::sample_geometry("l_joint");
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(Sequences(r.sequences.begin(), r.sequences.end()),
            (Sequences{{"p0", "b0", "p1"}, {"p1", "b0", "p0"}, {"b0", "p0", "p1"}, {"b0", "p1", "p0"}}));
  expect_sequences_verified(planner, g, r);
}

// The frame: rails p0 (front) and p1 (back) joined end-to-side to uprights p2 (left) and p3
// (right), a bracket in each inner corner (b0: p0/p2, b1: p0/p3, b2: p1/p2, b3: p1/p3), all on
// the table, so nothing needs holding. By the rules worked out for the L joint, a part can follow
// when it touches a placed part, and a bracket cannot go in once both profiles of its corner are
// placed (a finger would be inside a profile). Every order obeying them, and no other, is a
// sequence: 256 of the 8! orders.
TEST(AssemblyPlanner, FrameHasExactlyTheSequencesItsRulesAllow) {
  const auto g = test::sample_geometry("frame");
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  const std::set<std::pair<std::string, std::string>> joints{{"p0", "p2"}, {"p0", "p3"}, {"p1", "p2"}, {"p1", "p3"}};
  const std::map<std::string, std::pair<std::string, std::string>> corner{
      {"b0", {"p0", "p2"}}, {"b1", {"p0", "p3"}}, {"b2", {"p1", "p2"}}, {"b3", {"p1", "p3"}}};
  auto touch = [&](const std::string& a, const std::string& b) {
    if (joints.count({a, b}) || joints.count({b, a})) return true;
    const auto ca = corner.find(a), cb = corner.find(b);
    return (ca != corner.end() && (ca->second.first == b || ca->second.second == b)) ||
           (cb != corner.end() && (cb->second.first == a || cb->second.second == a));
  };
  std::vector<std::string> order{"b0", "b1", "b2", "b3", "p0", "p1", "p2", "p3"};
  std::set<std::vector<std::string>> allowed;
  do {
    bool ok = true;
    for (std::size_t i = 0; i < order.size() && ok; ++i) {
      const auto placed_begin = order.begin(), placed_end = order.begin() + static_cast<std::ptrdiff_t>(i);
      ok = i == 0 || std::any_of(placed_begin, placed_end, [&](const std::string& q) { return touch(order[i], q); });
      const auto c = corner.find(order[i]);
      if (ok && c != corner.end()) {
        ok = std::find(placed_begin, placed_end, c->second.first) == placed_end || std::find(placed_begin, placed_end, c->second.second) == placed_end;
      }
    }
    if (ok) allowed.insert(order);
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(allowed.size(), 256u);
  EXPECT_EQ(std::set<std::vector<std::string>>(r.sequences.begin(), r.sequences.end()), allowed);
  EXPECT_EQ(r.sequences.size(), 256u);
  expect_sequences_verified(planner, g, r);
}

TEST(AssemblyPlanner, FloatingPartIsNotConnected) {
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(test::sample_geometry("floating_part"));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  EXPECT_EQ(r.deepest_partial.front().size(), 3u);
  const auto* b = reason_for(r, "p2");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->constraint, graph::Constraint::not_connected);
}

// Three profiles lying across a base profile with 5 mm gaps between them: a 10 mm finger fits
// beside none of them once a neighbour is placed. (Holding is not limited here.)
TEST(AssemblyPlanner, ProfileBoxedInBetweenTwoOthersIsAGripperCollision) {
  test::TemporaryFolder folder;
  const auto g = catalog_assembly(folder, {{"d", "profile_300", 90, 0, 0, 0},
                                           {"a", "profile_200", 0, 0, -45, 40},
                                           {"b", "profile_200", 0, 0, 0, 40},
                                           {"c", "profile_200", 0, 0, 45, 40}});
  graph::RobotConfig robot;
  robot.holding_limit = 4;
  graph::AssemblyPlanner planner(robot);
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  bool b_blocked_by_both = false;
  for (std::size_t d = 0; d < r.deepest_partial.size(); ++d) {
    for (const auto& blocked : r.reasons[d]) {
      EXPECT_EQ(blocked.constraint, graph::Constraint::gripper_collision) << blocked.part;
      if (blocked.part == "b") b_blocked_by_both = blocked.parts == std::vector<std::string>{"a", "c"};
    }
  }
  EXPECT_TRUE(b_blocked_by_both);
  // With 4 mm fingers there is room.
  robot.finger_thickness_mm = 4.0;
  graph::AssemblyPlanner thin(robot);
  EXPECT_EQ(thin.plan(g).status, graph::PlanStatus::feasible);
}

// Three profiles lying across a base, each resting on it alone: none is on the table nor fastened
// (one contact, no bracket). One of them can be the first part, on the fixture; the other two
// would both need holding.
TEST(AssemblyPlanner, TwoUnfastenedProfilesExceedTheHoldingLimit) {
  test::TemporaryFolder folder;
  const auto g = catalog_assembly(folder, {{"d", "profile_300", 90, 0, 0, 0},
                                           {"a", "profile_200", 0, 0, 100, 40},
                                           {"b", "profile_200", 0, 0, 0, 40},
                                           {"c", "profile_200", 0, 0, -100, 40}});
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  const auto* b = reason_for(r, "b");
  const auto* a = reason_for(r, "a");
  ASSERT_TRUE(a != nullptr || b != nullptr);
  const auto* any = b != nullptr ? b : a;
  EXPECT_EQ(any->constraint, graph::Constraint::holding_limit);
  EXPECT_EQ(any->parts.size(), 2u);
  graph::RobotConfig two_held;
  two_held.holding_limit = 2;
  graph::AssemblyPlanner relaxed(two_held);
  EXPECT_EQ(relaxed.plan(g).status, graph::PlanStatus::feasible);
}

// Profiles butting against a base on the table rest on the table: no holding is needed, unless
// the robot config says the table holds nothing.
TEST(AssemblyPlanner, TheTableHoldsPartsUnlessConfiguredOtherwise) {
  test::TemporaryFolder folder;
  const auto g = catalog_assembly(folder, {{"d", "profile_300", 90, 0, 0, 0},
                                           {"a", "profile_200", 0, 120, 60, 0},
                                           {"b", "profile_200", 0, -120, -60, 0}});
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  EXPECT_EQ(planner.plan(g).status, graph::PlanStatus::feasible);
  graph::RobotConfig no_table;
  no_table.table_holds_parts = false;
  graph::AssemblyPlanner strict(no_table);
  const graph::PlanResult r = strict.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  EXPECT_EQ(r.reasons.front().front().constraint, graph::Constraint::holding_limit);
}

// A profile under a bridge: once the bridge is on, it can only slide in along its own axis,
// held at the end that sticks out.
TEST(AssemblyPlanner, PartUnderABridgeSlidesInAlongItsAxis) {
  test::TemporaryFolder folder;
  const auto g = catalog_assembly(folder, {{"p", "profile_300", 0, 0, 0, 0},
                                           {"d1", "profile_200", 0, 0, 55, 0},
                                           {"d2", "profile_200", 0, 0, -55, 0},
                                           {"e", "profile_200", 90, 0, 0, 40}});
  graph::RobotConfig robot;
  robot.holding_limit = 4;
  robot.grasp_offsets = {0.0, -0.3, 0.3};
  graph::AssemblyPlanner planner(robot);
  const graph::PlanResult r = planner.plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  expect_sequences_verified(planner, g, r);
  int after_bridge = 0;
  for (const auto& steps : r.steps) {
    const auto p_at = std::find_if(steps.begin(), steps.end(), [](const auto& s) { return s.part == "p"; });
    const auto e_at = std::find_if(steps.begin(), steps.end(), [](const auto& s) { return s.part == "e"; });
    if (e_at < p_at) {
      ++after_bridge;
      EXPECT_TRUE(p_at->approach == graph::Approach::plus_axial || p_at->approach == graph::Approach::minus_axial)
          << graph::to_string(p_at->approach);
    }
  }
  EXPECT_GT(after_bridge, 0);
  robot.approach_directions = {graph::ApproachDirection::top};
  graph::AssemblyPlanner top_only(robot);
  for (const auto& sequence : top_only.plan(g).sequences) {
    EXPECT_LT(std::find(sequence.begin(), sequence.end(), "p"), std::find(sequence.begin(), sequence.end(), "e"));
  }
}

TEST(AssemblyPlanner, IndependentCheckRejectsAnInvalidSequence) {
  const auto g = test::sample_geometry("l_joint");
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  const graph::PlanResult r = planner.plan(g);
  std::vector<graph::PlanStep> steps = r.steps.front();  // p0 b0 p1
  std::swap(steps[1], steps[2]);                          // p0 p1 b0: the bracket's fingers hit
  const auto problem = planner.check_sequence(g, steps);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("finger hits"), std::string::npos) << *problem;
}

TEST(AssemblyPlanner, BudgetGivesUnknown) {
  graph::RobotConfig robot;
  robot.state_budget = 2;
  graph::AssemblyPlanner planner(robot);
  EXPECT_EQ(planner.plan(test::sample_geometry("frame")).status, graph::PlanStatus::unknown);
}

}  // namespace
}  // namespace feasiflow

namespace feasiflow {
namespace {

// On generated designs of 5 and 6 parts, every sequence the search returns passes the
// independent step-by-step check, and infeasible designs name a reason for every remaining part.
TEST(AssemblyPlanner, GeneratedDesignsVerify) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  geometry::SegmentedMeshCache cache(geometry::contacts_only());
  graph::AssemblyPlanner planner(graph::RobotConfig{});
  int feasible = 0, infeasible = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    geometry::Assembly a = samples::generate_assembly(5 + static_cast<int>(seed % 2), 7000 + seed, "g", "../parts");
    for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
    const auto g = geometry::derive_assembly_geometry(a, cache);
    const graph::PlanResult r = planner.plan(g);
    if (r.status == graph::PlanStatus::feasible) {
      ++feasible;
      for (std::size_t s = 0; s < r.steps.size() && s < 40; ++s) {
        const auto problem = planner.check_sequence(g, r.steps[s]);
        EXPECT_FALSE(problem.has_value()) << "seed " << seed << ": " << *problem;
      }
    } else {
      ++infeasible;
      ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
      ASSERT_FALSE(r.deepest_partial.empty());
      for (std::size_t d = 0; d < r.deepest_partial.size(); ++d) {
        EXPECT_EQ(r.reasons[d].size(), a.parts.size() - r.deepest_partial[d].size());
        // One reason for every part the partial sequence leaves out.
        for (const auto& b : r.reasons[d]) {
          EXPECT_EQ(std::find(r.deepest_partial[d].begin(), r.deepest_partial[d].end(), b.part), r.deepest_partial[d].end());
        }
      }
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
}

// A verdict-only plan (what the data set generator asks of its candidate variants) gives the full
// plan's verdict and blocking counts and nothing else, under either cell, whatever came before.
TEST(AssemblyPlanner, AVerdictOnlyPlanIsTheFullPlansVerdict) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  geometry::SegmentedMeshCache cache(geometry::contacts_only());
  for (const char* cell : {"paper", "general"}) {
    graph::AssemblyPlanner full(graph::robot_config_named(cell)), verdict(graph::robot_config_named(cell));
    std::set<graph::PlanStatus> seen;
    for (std::uint64_t seed = 0; seed < 12; ++seed) {
      geometry::Assembly a = samples::generate_assembly(5 + static_cast<int>(seed % 2), 7100 + seed, "g", "../parts");
      for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
      const auto g = geometry::derive_assembly_geometry(a, cache);
      const graph::PlanResult quick = verdict.plan(g, graph::PlanDetail::verdict), whole = full.plan(g);
      EXPECT_EQ(quick.status, whole.status) << cell << " seed " << seed;
      seen.insert(whole.status);
      const auto counts = [](const graph::BlockingCounts& b) {
        return std::vector<int>{b.approaches, b.blocked_approaches, b.grasps, b.blocked_grasps, b.parts_that_cannot_go_last};
      };
      EXPECT_EQ(counts(quick.blocking), counts(whole.blocking)) << cell << " seed " << seed;
      EXPECT_TRUE(quick.sequences.empty() && quick.steps.empty() && quick.deepest_partial.empty() && quick.reasons.empty());
      EXPECT_FALSE(whole.sequences.empty() && whole.deepest_partial.empty()) << cell << " seed " << seed;
      // The full plan after a verdict-only one of the same design is the full plan.
      const graph::PlanResult again = verdict.plan(g);
      EXPECT_EQ(again.sequences, whole.sequences) << cell << " seed " << seed;
      EXPECT_EQ(again.deepest_partial, whole.deepest_partial) << cell << " seed " << seed;
    }
    EXPECT_EQ(seen.size(), 2u) << cell << ": both verdicts among the designs";
  }
}

}  // namespace
}  // namespace feasiflow
