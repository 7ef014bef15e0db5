// The general cell on controls anyone judges at a glance: a stack, a lintel on posts, a peg in a
// hole with clearance, a boxed cube with a lid — feasible in the obvious orders — and a ring
// captive on a dumbbell, a part hovering in the air, a tall thin part on a narrow base — infeasible
// with the right reason. Every sequence passes the independent re-check.
#include <gtest/gtest.h>

#include <set>

#include "geometry/assembly_geometry.h"
#include "graph/planner/assembly_planner.h"
#include "common/input_error.h"
#include "graph/planner/static_equilibrium.h"
#include "tests/graph/planner/planned_and_checked.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using Sequences = std::set<std::vector<std::string>>;

struct MeshPart {
  std::string id;
  geometry::TriangleMesh mesh;  // world frame (mm)
  bool fixture = false;
};

geometry::TriangleMesh quads_mesh(const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 4>>& quads) {
  std::vector<Eigen::Vector3i> faces;
  for (const auto& q : quads) {
    faces.emplace_back(q[0], q[1], q[2]);
    faces.emplace_back(q[0], q[2], q[3]);
  }
  return test::mesh_of(v, faces);
}

// A plate [x0,x1]×[y0,y1]×[z0,z1] with a rectangular opening [hx0,hx1]×[hy0,hy1]: through it
// (floor_z = z0), or a cup whose floor is at floor_z.
geometry::TriangleMesh plate_with_opening(Eigen::Vector3d lo, Eigen::Vector3d hi, Eigen::Vector2d hole_lo, Eigen::Vector2d hole_hi, double floor_z) {
  const double xs[4] = {lo.x(), hi.x(), hi.x(), lo.x()}, ys[4] = {lo.y(), lo.y(), hi.y(), hi.y()};
  const double hxs[4] = {hole_lo.x(), hole_hi.x(), hole_hi.x(), hole_lo.x()}, hys[4] = {hole_lo.y(), hole_lo.y(), hole_hi.y(), hole_hi.y()};
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 4; ++i) v.emplace_back(xs[i], ys[i], lo.z());      // 0–3 outer bottom
  for (int i = 0; i < 4; ++i) v.emplace_back(xs[i], ys[i], hi.z());      // 4–7 outer top
  for (int i = 0; i < 4; ++i) v.emplace_back(hxs[i], hys[i], floor_z);   // 8–11 opening bottom
  for (int i = 0; i < 4; ++i) v.emplace_back(hxs[i], hys[i], hi.z());    // 12–15 opening top
  std::vector<std::array<int, 4>> q;
  const bool cup = floor_z > lo.z();
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    q.push_back({4 + i, 4 + j, 12 + j, 12 + i});  // top ring
    q.push_back({i, j, 4 + j, 4 + i});            // outer wall
    q.push_back({8 + j, 8 + i, 12 + i, 12 + j});  // opening wall, facing in
    if (!cup) q.push_back({i, 8 + i, 8 + j, j});  // bottom ring
  }
  if (cup) {
    q.push_back({8, 9, 10, 11});  // floor, up
    q.push_back({0, 3, 2, 1});    // bottom, down
  }
  return quads_mesh(v, q);
}

// A column of rectangular slabs along z, centred on (cx, cy): slab k spans half-sizes half[k] from
// z[k] to z[k + 1].
geometry::TriangleMesh stepped_column(double cx, double cy, const std::vector<Eigen::Vector2d>& half, const std::vector<double>& z) {
  std::vector<Eigen::Vector3d> v;
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  // Ring k at height z[k] with half-size h: vertices 4·(2k) (lower slab's size) and 4·(2k+1).
  auto corner = [&](const Eigen::Vector2d& h, int i, double at) { return Eigen::Vector3d(cx + sx[i] * h.x(), cy + sy[i] * h.y(), at); };
  std::vector<std::array<int, 4>> q;
  for (std::size_t k = 0; k < half.size(); ++k) {
    const int base = static_cast<int>(v.size());
    for (int i = 0; i < 4; ++i) v.push_back(corner(half[k], i, z[k]));
    for (int i = 0; i < 4; ++i) v.push_back(corner(half[k], i, z[k + 1]));
    for (int i = 0; i < 4; ++i) q.push_back({base + i, base + (i + 1) % 4, base + 4 + (i + 1) % 4, base + 4 + i});
  }
  // Bottom, top, and the annuli between slabs (facing up where the lower slab is wider).
  q.push_back({0, 3, 2, 1});
  const int last = 8 * static_cast<int>(half.size() - 1) + 4;
  q.push_back({last, last + 1, last + 2, last + 3});
  for (std::size_t k = 0; k + 1 < half.size(); ++k) {
    const int lower = 8 * static_cast<int>(k) + 4, upper = 8 * static_cast<int>(k + 1);
    const bool lower_wider = half[k].x() > half[k + 1].x();
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      if (lower_wider) q.push_back({lower + i, lower + j, upper + j, upper + i});
      else q.push_back({upper + i, upper + j, lower + j, lower + i});
    }
  }
  return quads_mesh(v, q);
}

geometry::TriangleMesh block(Eigen::Vector3d lo, Eigen::Vector3d hi) { return test::box_mesh(lo, hi); }

geometry::AssemblyGeometry assembly_of(const test::TemporaryFolder& folder, const std::vector<MeshPart>& parts) {
  std::string json = "{\"name\": \"control\", \"table_z\": 0, \"parts\": [";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    EXPECT_EQ(geometry::boundary_edge_count(parts[i].mesh), 0) << parts[i].id;
    EXPECT_GT(geometry::enclosed_volume(parts[i].mesh), 0.0) << parts[i].id;
    test::export_mesh(parts[i].mesh, folder.path() / (parts[i].id + ".obj"), "obj");
    json += std::string(i ? "," : "") + "{\"id\": \"" + parts[i].id + "\", \"mesh\": \"" + parts[i].id + ".obj\", \"pose\": " +
            test::pose_json(0, 0, 0, 0) + (parts[i].fixture ? ", \"fixture\": true" : "") + "}";
  }
  test::write_text(folder.path() / "assembly.json", json + "]}");
  return geometry::derive_assembly_geometry(geometry::read_assembly(folder.path()));
}

using test::general_cell;

graph::PlanResult plan(const geometry::AssemblyGeometry& g, const graph::RobotConfig& robot = general_cell()) {
  return test::planned_and_checked(g, robot);
}

Sequences sequences(const graph::PlanResult& r) { return {r.sequences.begin(), r.sequences.end()}; }

// Every reason given for part, over all deepest partial sequences.
std::vector<graph::BlockedPart> reasons_for(const graph::PlanResult& r, const std::string& part) {
  std::vector<graph::BlockedPart> out;
  for (const auto& list : r.reasons) {
    for (const auto& b : list) {
      if (b.part == part) out.push_back(b);
    }
  }
  return out;
}

TEST(StaticEquilibrium, ABlockStandsOnTheTableAndTipsWhenItsCentreOverhangs) {
  // Body 0: the table (fixed); body 1: a block touching it over [0,10]×[0,10] at z = 0.
  std::vector<graph::ContactForcePoint> footprint;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {10, 0}, {10, 10}, {0, 10}}) {
    footprint.push_back({0, 1, {x, y, 0}, {0, 0, 1}});
  }
  const std::vector<graph::RigidBody> inside{{1.0, {0, 0, 0}, true}, {1.0, {5, 5, 20}, false}};
  const std::vector<graph::RigidBody> outside{{1.0, {0, 0, 0}, true}, {1.0, {12, 5, 20}, false}};
  EXPECT_TRUE(graph::static_equilibrium(inside, footprint, {}, {Eigen::Vector3d(0, 0, -1)}).stands);
  const graph::EquilibriumResult tips = graph::static_equilibrium(outside, footprint, {}, {Eigen::Vector3d(0, 0, -1)});
  EXPECT_FALSE(tips.stands);
  EXPECT_EQ(tips.moving, std::vector<int>{1});
  // Held, it needs no balance; fastened to the table by a joint, it stands too.
  const std::vector<graph::RigidBody> held{{1.0, {0, 0, 0}, true}, {1.0, {12, 5, 20}, true}};
  EXPECT_TRUE(graph::static_equilibrium(held, footprint, {}, {Eigen::Vector3d(0, 0, -1)}).stands);
  EXPECT_TRUE(graph::static_equilibrium(outside, footprint, {{0, 1, {5, 5, 0}}}, {Eigen::Vector3d(0, 0, -1)}).stands);
}

TEST(StaticEquilibrium, FrictionHoldsABlockOnASlopeUpToItsAngle) {
  // A slope of 20° (tan 0.36) holds a block at μ = 0.5 but not at μ = 0.3: gravity tilted by the
  // slope's angle against a level contact is the same problem.
  std::vector<graph::ContactForcePoint> footprint;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}) footprint.push_back({0, 1, {x, y, 0}, {0, 0, 1}});
  const std::vector<graph::RigidBody> bodies{{1.0, {0, 0, 0}, true}, {1.0, {0, 0, 2}, false}};
  const double slope = 20.0 * M_PI / 180.0;
  const Eigen::Vector3d gravity(std::sin(slope), 0, -std::cos(slope));
  graph::EquilibriumOptions options;
  options.friction = 0.5;
  EXPECT_TRUE(graph::static_equilibrium(bodies, footprint, {}, {gravity}, options).stands);
  options.friction = 0.3;
  EXPECT_FALSE(graph::static_equilibrium(bodies, footprint, {}, {gravity}, options).stands);
  // Frictionless contacts (a clearance fit) hold nothing sideways.
  for (auto& c : footprint) c.frictionless = true;
  options.friction = 0.5;
  EXPECT_FALSE(graph::static_equilibrium(bodies, footprint, {}, {gravity}, options).stands);
}

TEST(GeneralCell, AStackOnABasePlateGoesUpFromTheBottom) {
  test::TemporaryFolder folder;
  const auto g = assembly_of(folder, {{"plate", block({0, 0, 0}, {200, 200, 10})},
                                      {"lower", block({75, 75, 10}, {125, 125, 60})},
                                      {"upper", block({75, 75, 60}, {125, 125, 110})}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(r), (Sequences{{"plate", "lower", "upper"}}));
  // The 10 mm plate lying on the table is picked by its suction cup; without one a parallel jaw
  // cannot take it (across its thickness a finger would go into the table, across its width the
  // stroke is too short) — unless it is a fixture the cell places.
  graph::RobotConfig no_suction = general_cell();
  no_suction.general.suction.enabled = false;
  const graph::PlanResult s = plan(g, no_suction);
  ASSERT_EQ(s.status, graph::PlanStatus::infeasible);
  for (const auto& b : reasons_for(s, "plate")) EXPECT_EQ(b.constraint, graph::Constraint::finger_hits_table);
  test::TemporaryFolder fixed;
  const auto h = assembly_of(fixed, {{"plate", block({0, 0, 0}, {200, 200, 10}), true},
                                     {"lower", block({75, 75, 10}, {125, 125, 60})},
                                     {"upper", block({75, 75, 60}, {125, 125, 110})}});
  const graph::PlanResult t = plan(h, no_suction);
  ASSERT_EQ(t.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(t), (Sequences{{"plate", "lower", "upper"}}));
  EXPECT_EQ(t.steps[0][0].approach, graph::Approach::fixture);
}

TEST(GeneralCell, ALintelGoesOnItsTwoPostsLast) {
  test::TemporaryFolder folder;
  const auto g = assembly_of(folder, {{"left", block({0, 0, 0}, {40, 40, 200})},
                                      {"right", block({160, 0, 0}, {200, 40, 200})},
                                      {"lintel", block({0, 0, 200}, {200, 40, 240})}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(r), (Sequences{{"left", "right", "lintel"}, {"right", "left", "lintel"}}));
  // On one post alone the lintel tips: that is the reason given after one post.
  test::TemporaryFolder one;
  const auto h = assembly_of(one, {{"left", block({0, 0, 0}, {40, 40, 200})}, {"lintel", block({0, 0, 200}, {200, 40, 240})}});
  const graph::PlanResult s = plan(h);
  ASSERT_EQ(s.status, graph::PlanStatus::infeasible);
  const auto lintel = reasons_for(s, "lintel");
  ASSERT_FALSE(lintel.empty());
  EXPECT_EQ(lintel[0].constraint, graph::Constraint::unstable);
  EXPECT_EQ(lintel[0].parts, std::vector<std::string>{"lintel"});
}

TEST(GeneralCell, ASquarePegGoesThroughAHoleWithHalfAMillimetreClearance) {
  test::TemporaryFolder folder;
  // The plate's 20 mm hole, the peg 19 mm: 0.5 mm all round. The peg stands on the table through it.
  const auto g = assembly_of(folder, {{"plate", plate_with_opening({0, 0, 0}, {100, 100, 20}, {40, 40}, {60, 60}, 0)},
                                      {"peg", block({40.5, 40.5, 0}, {59.5, 59.5, 60})}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(r), (Sequences{{"plate", "peg"}, {"peg", "plate"}}));
  for (const auto& steps : r.steps) {
    for (const auto& step : steps) EXPECT_EQ(graph::approach_text(step), "from +z") << step.part;
  }
}

TEST(GeneralCell, ACubeGoesIntoItsBoxBeforeTheLid) {
  test::TemporaryFolder folder;
  const auto g = assembly_of(folder, {{"box", plate_with_opening({0, 0, 0}, {100, 100, 60}, {10, 10}, {90, 90}, 10)},
                                      {"cube", block({20, 20, 10}, {80, 80, 50})},
                                      {"lid", block({0, 0, 60}, {100, 100, 70})}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(sequences(r), (Sequences{{"box", "cube", "lid"}}));
}

TEST(GeneralCell, ARingCaptiveOnADumbbellCannotGoOn) {
  test::TemporaryFolder folder;
  // A dumbbell standing on the table (80 mm end plates, a 20 mm bar) and a ring round its bar,
  // resting on the lower end plate; the ring's 30 mm hole passes neither end plate.
  const auto g = assembly_of(folder, {{"dumbbell", stepped_column(0, 0, {{40, 40}, {10, 10}, {40, 40}}, {0, 20, 120, 140})},
                                      {"ring", plate_with_opening({-30, -30, 20}, {30, 30, 30}, {-15, -15}, {15, 15}, 20)}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{"dumbbell"}}));
  const auto ring = reasons_for(r, "ring");
  ASSERT_EQ(ring.size(), 1u);
  EXPECT_EQ(ring[0].constraint, graph::Constraint::part_collision);
  EXPECT_EQ(ring[0].parts, std::vector<std::string>{"dumbbell"});
}

TEST(GeneralCell, APartHoveringInTheAirIsUnsupported) {
  test::TemporaryFolder folder;
  const auto g = assembly_of(folder, {{"plate", block({0, 0, 0}, {100, 100, 10})}, {"block", block({25, 25, 60}, {75, 75, 110})}});
  const graph::PlanResult r = plan(g);
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  const auto hovering = reasons_for(r, "block");
  ASSERT_FALSE(hovering.empty());
  for (const auto& b : hovering) EXPECT_EQ(b.constraint, graph::Constraint::unsupported);
}

TEST(GeneralCell, ATallThinPartOnANarrowBaseIsUnstableHeldOrNot) {
  test::TemporaryFolder folder;
  // 300 mm tall on a 10 mm square foot: it balances, but tips once gravity leans by the 3° margin;
  // a second arm could hold it, but not at the end.
  const auto g = assembly_of(folder, {{"base", block({-20, -20, 0}, {20, 20, 20})}, {"pole", block({-5, -5, 20}, {5, 5, 320})}});
  for (int arms : {1, 2}) {
    const graph::PlanResult r = plan(g, general_cell(arms));
    ASSERT_EQ(r.status, graph::PlanStatus::infeasible) << arms;
    ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{"base"}})) << arms;
    const auto pole = reasons_for(r, "pole");
    ASSERT_EQ(pole.size(), 1u);
    EXPECT_EQ(pole[0].constraint, graph::Constraint::unstable);
    EXPECT_EQ(pole[0].parts, std::vector<std::string>{"pole"});
  }
  // Without the margin it stands.
  graph::RobotConfig exact = general_cell();
  exact.general.tilt_margin_deg = 0.0;
  EXPECT_EQ(plan(g, exact).status, graph::PlanStatus::feasible);
}

// With a second arm the lintel may go on one post and be held there while the other post slides in
// under it from the side; the finished frame stands with no arm holding.
TEST(GeneralCell, ASecondArmHoldsTheLintelWhileTheOtherPostGoesIn) {
  test::TemporaryFolder folder;
  const auto g = assembly_of(folder, {{"left", block({0, 0, 0}, {40, 40, 200})},
                                      {"right", block({160, 0, 0}, {200, 40, 200})},
                                      {"lintel", block({0, 0, 200}, {200, 40, 240})}});
  const graph::PlanResult r = plan(g, general_cell(2));
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_TRUE(sequences(r).count({"left", "lintel", "right"}));
  EXPECT_TRUE(sequences(r).count({"left", "right", "lintel"}));
  for (const auto& steps : r.steps) {
    if (steps[1].part != "lintel") continue;
    EXPECT_EQ(steps[1].held, std::vector<std::string>{"lintel"});
    EXPECT_TRUE(steps[2].held.empty());
    EXPECT_NE(graph::approach_text(steps[2]), "from +z");
  }
}

TEST(RobotCells, TheShippedFilesAreTheBuiltInCells) {
  const auto paper = graph::read_robot_config(test::source_path("samples/data/robots/paper.json"));
  EXPECT_EQ(graph::robot_config_to_json(paper), graph::robot_config_to_json(graph::RobotConfig{}));
  const auto general = graph::read_robot_config(test::source_path("samples/data/robots/general.json"));
  EXPECT_EQ(general.cell, graph::CellKind::general);
  EXPECT_EQ(graph::robot_config_to_json(general), graph::robot_config_to_json(graph::robot_config_named("general")));
  // The general cell written and read back is itself; a paper field in it is refused by name.
  EXPECT_EQ(graph::robot_config_to_json(graph::parse_robot_config(graph::robot_config_to_json(general), "x")), graph::robot_config_to_json(general));
  nlohmann::json bad = graph::robot_config_to_json(general);
  bad["holding_limit"] = 1;
  EXPECT_THROW(graph::parse_robot_config(bad, "x"), common::InputError);
  bad = graph::robot_config_to_json(general);
  bad["gripper"]["stroke_max_mm"] = -1;
  EXPECT_THROW(graph::parse_robot_config(bad, "x"), common::InputError);
}

}  // namespace
}  // namespace feasiflow
