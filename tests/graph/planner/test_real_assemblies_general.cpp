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

}  // namespace
}  // namespace feasiflow
