#include <gtest/gtest.h>

#include <algorithm>
#include <array>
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

// A design's geometry is the same whatever the order of its parts: every surface distance and
// contact, keyed by part id and the surface's place in its part, is equal with the parts listed in
// reverse (before, a tie in sample counts fell back on the surfaces' index and changed mean
// distances by up to 17 mm, log q by up to 18 nats).
TEST(Generator, GeometryDoesNotDependOnThePartsOrder) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  geometry::SegmentedMeshCache cache;
  // Per pair of surfaces (named part id / place in its part): min distance, mean distance, contact area.
  const auto keyed = [&](const geometry::Assembly& a) {
    const geometry::AssemblyGeometry g = geometry::derive_assembly_geometry(a, cache);
    const auto name = [&](int s) {
      const geometry::PartGeometry& part = g.parts[static_cast<std::size_t>(g.surface_part[static_cast<std::size_t>(s)])];
      return part.id + "/" + std::to_string(std::find(part.surfaces.begin(), part.surfaces.end(), s) - part.surfaces.begin());
    };
    std::map<std::pair<std::string, std::string>, std::array<double, 3>> values;
    for (const auto& d : g.distances) {
      auto& v = values[std::minmax(name(d.surface_a), name(d.surface_b))];
      v[0] = d.min_mm;
      v[1] = d.mean_mm;
    }
    for (const auto& c : g.contacts) values[std::minmax(name(c.surface_a), name(c.surface_b))][2] = c.area_mm2;
    return values;
  };
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    geometry::Assembly a = samples::generate_assembly(5 + static_cast<int>(seed % 2), seed, "g", "../parts");
    for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / samples::catalog_mesh_file_name(p.type);
    geometry::Assembly reversed = a;
    std::reverse(reversed.parts.begin(), reversed.parts.end());
    const auto forward = keyed(a), backward = keyed(reversed);
    ASSERT_EQ(forward.size(), backward.size()) << "seed " << seed;
    for (const auto& [pair, v] : forward) {
      const auto it = backward.find(pair);
      ASSERT_NE(it, backward.end()) << pair.first << " " << pair.second;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], it->second[k], 1e-4 * std::max(1.0, v[k])) << "seed " << seed << " " << pair.first << " " << pair.second << " " << k;
    }
  }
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
