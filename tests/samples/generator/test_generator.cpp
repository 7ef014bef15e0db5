#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "common/input_error.h"
#include "geometry/assembly_geometry.h"
#include "geometry/swept_collision.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/generator/assembly_generator.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

TEST(Generator, SameSeedSameDesign) {
  const auto a = geometry::assembly_to_json(samples::generate_assembly(6, 42, "x", "../parts"));
  const auto b = geometry::assembly_to_json(samples::generate_assembly(6, 42, "x", "../parts"));
  const auto c = geometry::assembly_to_json(samples::generate_assembly(6, 43, "x", "../parts"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a["parts"].size(), 6u);
}

// Checked on the meshes, not on the generator's boxes: no two parts overlap beyond the touching
// tolerance, and the contact graph is connected.
TEST(Generator, PartsNeverInterpenetrateAndAllTouch) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  geometry::SegmentedMeshCache cache(geometry::contacts_only());
  geometry::SweptCollisionChecker checker(0.2);
  std::map<std::string, int> solid;
  for (const auto& part : samples::part_catalog()) solid[part.type] = checker.add_solid(part.mesh);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    geometry::Assembly a = samples::generate_assembly(5 + static_cast<int>(seed % 3), seed, "g", "../parts");
    for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      for (std::size_t j = i + 1; j < a.parts.size(); ++j) {
        EXPECT_FALSE(checker.sweep_hits(solid[a.parts[i].type], a.parts[i].pose, Eigen::Vector3d::Zero(),
                                        solid[a.parts[j].type], a.parts[j].pose))
            << "seed " << seed << ": " << a.parts[i].id << " overlaps " << a.parts[j].id;
      }
    }
    const auto g = geometry::derive_assembly_geometry(a, cache);
    std::vector<std::set<int>> touching(a.parts.size());
    for (const auto& c : g.contacts) {
      touching[g.surface_part[c.surface_a]].insert(g.surface_part[c.surface_b]);
      touching[g.surface_part[c.surface_b]].insert(g.surface_part[c.surface_a]);
    }
    std::set<int> reached{0};
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      for (int q : touching[p]) {
        if (reached.insert(q).second) stack.push_back(q);
      }
    }
    EXPECT_EQ(reached.size(), a.parts.size()) << "seed " << seed;
  }
}

}  // namespace
}  // namespace feasiflow
