// The general cell on real assemblies from public repositories (samples/data/real; each SOURCE.md
// says what a person who knows gravity, grippers and clearances concludes, and why): imported as
// published, planned, and the verdict and reasons compared with the person's.
#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/assembly_geometry.h"
#include "geometry/import_scene.h"
#include "graph/planner/assembly_planner.h"
#include "tests/graph/planner/planned_and_checked.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

geometry::AssemblyGeometry imported(const test::TemporaryFolder& folder, const std::string& source, double scale_to_mm,
                                    geometry::UpAxis up = geometry::UpAxis::z) {
  geometry::SceneImportOptions options;
  options.scale_to_mm = scale_to_mm;
  options.up = up;
  geometry::write_imported_scene(geometry::import_scene(test::source_path("samples/data/real/" + source), "real", options), folder.path());
  return geometry::derive_assembly_geometry(geometry::read_assembly(folder.path()));
}

graph::PlanResult plan(const geometry::AssemblyGeometry& g, int arms = 1) { return test::planned_and_checked(g, test::general_cell(arms)); }

std::size_t position(const std::vector<std::string>& sequence, const std::string& part) {
  return static_cast<std::size_t>(std::find(sequence.begin(), sequence.end(), part) - sequence.begin());
}

// Twelve bricks in six two-high stacks on a table slab: the slab first (by suction), each upper
// brick after the one it rests on.
TEST(GeneralCellOnRealAssemblies, BrickStacksGoUpStackByStack) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "brick_stacks", 1.0));
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  for (const auto& sequence : r.sequences) {
    EXPECT_EQ(sequence.front(), "support_place_table");
    for (int lower = 0; lower < 6; ++lower) {
      EXPECT_LT(position(sequence, "element_place_" + std::to_string(lower)), position(sequence, "element_place_" + std::to_string(lower + 6)));
    }
  }
}

// A two-storey frame of blocks: a post pair on the ground, a beam across them, again; every block
// from above.
TEST(GeneralCellOnRealAssemblies, TheBlockFrameGoesUpStoreyByStorey) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "block_frame/lego.obj", 1000.0));
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(r.sequences.size(), 4u);
  for (const auto& steps : r.steps) {
    EXPECT_EQ(steps.front().part, "object_3");
    for (const auto& step : steps) EXPECT_EQ(graph::approach_text(step), "from +z") << step.part;
  }
}

// A semicircular arch of six voussoirs: with one arm the second block tips in off the springer
// before the arch closes; with a second arm holding each block until the next is in, it closes.
TEST(GeneralCellOnRealAssemblies, TheArchNeedsASecondArmUntilItCloses) {
  test::TemporaryFolder folder;
  const auto g = imported(folder, "voussoir_arch/bridge.obj", 1000.0);
  const graph::PlanResult one = plan(g, 1);
  ASSERT_EQ(one.status, graph::PlanStatus::infeasible);
  bool unstable = false;
  for (const auto& list : one.reasons) {
    for (const auto& b : list) unstable = unstable || b.constraint == graph::Constraint::unstable;
  }
  EXPECT_TRUE(unstable);
  const graph::PlanResult two = plan(g, 2);
  ASSERT_EQ(two.status, graph::PlanStatus::feasible);
  for (const auto& steps : two.steps) {
    EXPECT_TRUE(steps.back().held.empty());
    EXPECT_TRUE(std::any_of(steps.begin(), steps.end(), [](const graph::PlanStep& s) { return !s.held.empty(); }));
  }
}

// A hexagonal peg in a through-hole with 0.43 mm clearance, the peg reaching 25 mm below the block:
// stood up as modelled the peg stands on the table, but nothing carries the block (a loose fit holds
// nothing up).
TEST(GeneralCellOnRealAssemblies, ABlockOverALooseThroughPegFalls) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "hex_peg_hole", 1.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{"6gon_peg"}}));
  ASSERT_EQ(r.reasons[0].size(), 1u);
  EXPECT_EQ(r.reasons[0][0].constraint, graph::Constraint::unstable);
  EXPECT_EQ(r.reasons[0][0].parts, std::vector<std::string>{"6gon_box_t5mm"});
}

// A bar V-notched onto two posts, a cross bar above and one hanging below: the notched bar touches
// the posts only on vertical faces, so nothing carries it (or the bars it would carry) and it
// slides down the posts as soon as it is let go.
TEST(GeneralCellOnRealAssemblies, TheNotchedBarSlidesDownItsPosts) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "between_bars", 1000.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{"piece2", "piece3"}}));
  for (const auto& b : r.reasons[0]) {
    if (b.part == "piece4_tri") {
      EXPECT_EQ(b.constraint, graph::Constraint::unstable);
      EXPECT_EQ(b.parts, std::vector<std::string>{"piece4_tri"});
    } else {
      EXPECT_EQ(b.constraint, graph::Constraint::unsupported) << b.part;  // the cross bars rest on bar 4 alone
    }
  }
}

// Every reason in every deepest partial sequence.
std::vector<graph::BlockedPart> all_reasons(const graph::PlanResult& r) {
  std::vector<graph::BlockedPart> out;
  for (const auto& list : r.reasons) out.insert(out.end(), list.begin(), list.end());
  return out;
}

// Six ¼ in dowels through a ½ in plate, flush with its top, standing on the table: the dowels first,
// then the plate lowered over them (a line-to-line fit); with the plate placed first (a fixture) a
// flush dowel cannot be gripped on its way in.
TEST(GeneralCellOnRealAssemblies, TheDowelsStandBeforeThePlateGoesOverThem) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "dowel_plate/pins.glb", 1.0));
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  EXPECT_EQ(r.sequences.size(), 720u);  // the six dowels in any order
  for (const auto& sequence : r.sequences) EXPECT_EQ(sequence.back(), "sides_1_5_2_4_3");
}

// A 4 × 4 × 4 voxel puzzle: pieces 3 and 6 hook each other (each can leave the other only along a
// line the other blocks), so whichever comes second has no straight way in: part_collision.
TEST(GeneralCellOnRealAssemblies, TheVoxelPuzzlesHookedPiecesHaveNoStraightWayIn) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "voxel_puzzle_9", 1000.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_FALSE(r.reasons.empty());
  for (const auto& b : all_reasons(r)) EXPECT_EQ(b.constraint, graph::Constraint::part_collision) << b.part;
}

// Three bars joined by cyclic end laps: the last bar would have to come down into one lap and up
// into the other; only all three sliding at once assemble it.
TEST(GeneralCellOnRealAssemblies, TheReciprocalHalfLapsLockTheLastBar) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "halflap_triangle", 10.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial.size(), 3u);
  for (const auto& list : r.reasons) {
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0].constraint, graph::Constraint::part_collision);
  }
}

// Four 2.4 m posts of 0.1 m square timber and two rings of beams lapped onto them: a post alone
// tips within the 3° margin and every beam rests on posts, so with one arm nothing can go first.
TEST(GeneralCellOnRealAssemblies, TheTimberFramesPostsDoNotStandAlone) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "timber_frame", 1000.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  ASSERT_EQ(r.deepest_partial, (std::vector<std::vector<std::string>>{{}}));
  for (const auto& b : r.reasons[0]) {
    const bool post = b.part == "piece5" || b.part == "piece6" || b.part == "piece7" || b.part == "piece8";
    EXPECT_EQ(b.constraint, post ? graph::Constraint::unstable : graph::Constraint::unsupported) << b.part;
  }
}

// The hexagonal peg block laid on its side (up = x): the peg slides in along its axis and rests on
// the hole's lower flat.
TEST(GeneralCellOnRealAssemblies, ThePegSlidesIntoTheBlockOnItsSide) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "hex_peg_hole", 1.0, geometry::UpAxis::x));
  ASSERT_EQ(r.status, graph::PlanStatus::feasible);
  ASSERT_EQ(r.sequences, (std::vector<std::vector<std::string>>{{"6gon_box_t5mm", "6gon_peg"}}));
  EXPECT_LT(std::abs(r.steps[0][1].from.z()), 1e-9);  // horizontally
}

// A block on a 45° slope at friction 0.5 slides off: it would have to be held for good.
TEST(GeneralCellOnRealAssemblies, ABlockOnASteepSlopeSlidesOff) {
  test::TemporaryFolder folder;
  const graph::PlanResult r = plan(imported(folder, "block_on_slope/slider.obj", 1000.0));
  ASSERT_EQ(r.status, graph::PlanStatus::infeasible);
  const auto reasons = all_reasons(r);
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_EQ(reasons[0].part, "object_2");
  EXPECT_EQ(reasons[0].constraint, graph::Constraint::unstable);
}

}  // namespace
}  // namespace feasiflow
