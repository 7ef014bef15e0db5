// The catalog generator on both shipped catalogs: known side coverages, the same design for the
// same seed, no two parts overlapping (on the meshes, not the generator's boxes), every part
// touching the structure, connectors against two members, and a data set of a catalog carrying it.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "common/input_error.h"
#include "common/json_file.h"
#include "geometry/assembly_checks.h"
#include "geometry/assembly_geometry.h"
#include "geometry/swept_collision.h"
#include "graph/planner/assembly_planner.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/dataset_generation.h"
#include "samples/dataset/dataset_reading.h"
#include "samples/generator/catalog_generator.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

common::PartCatalog written(const std::string& name, const std::filesystem::path& folder) {
  samples::write_shipped_catalog(name, folder);
  return common::read_part_catalog(folder / "catalog.json");
}

const samples::CatalogPartShape& shape_of(const std::vector<samples::CatalogPartShape>& shapes, const std::string& type) {
  for (const auto& s : shapes) {
    if (s.type == type) return s;
  }
  throw std::logic_error("no shape " + type);
}

// The L bracket's outer faces (x = 0, y = 0) are whole sides of its box; its leg ends (4 × 40 of
// 40 × 40) and its L-shaped top and bottom (304 of 1600 mm²) are not. A box is solid all round.
TEST(CatalogGenerator, SideCoverageOfKnownShapes) {
  test::TemporaryFolder folder;
  const auto profiles = samples::catalog_part_shapes(written("aluminium-profiles", folder.path() / "a"));
  const auto& bracket = shape_of(profiles, "angle_bracket");
  EXPECT_NEAR(bracket.side_coverage[0], 1.0, 1e-9);
  EXPECT_NEAR(bracket.side_coverage[2], 1.0, 1e-9);
  EXPECT_NEAR(bracket.side_coverage[1], 0.1, 1e-9);
  EXPECT_NEAR(bracket.side_coverage[3], 0.1, 1e-9);
  EXPECT_NEAR(bracket.side_coverage[4], 304.0 / 1600.0, 1e-9);
  EXPECT_NEAR(bracket.side_coverage[5], 304.0 / 1600.0, 1e-9);
  EXPECT_TRUE(bracket.box.isApprox(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(40))));
  const auto flat = samples::catalog_part_shapes(written("flat-pack", folder.path() / "f"));
  for (double c : shape_of(flat, "corner_block").side_coverage) EXPECT_NEAR(c, 1.0, 1e-9);
  EXPECT_NEAR(shape_of(flat, "side_panel_600").box.sizes().x(), 600.0, 1e-9);
}

TEST(CatalogGenerator, SameSeedSameDesign) {
  test::TemporaryFolder folder;
  const common::PartCatalog catalog = written("flat-pack", folder.path());
  const auto shapes = samples::catalog_part_shapes(catalog);
  const auto a = geometry::assembly_to_json(samples::generate_catalog_assembly(shapes, catalog.grid_mm, 6, 42, "x", "../parts"));
  const auto b = geometry::assembly_to_json(samples::generate_catalog_assembly(shapes, catalog.grid_mm, 6, 42, "x", "../parts"));
  const auto c = geometry::assembly_to_json(samples::generate_catalog_assembly(shapes, catalog.grid_mm, 6, 43, "x", "../parts"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(a["parts"].size(), 6u);
  for (const auto& p : a["parts"]) EXPECT_TRUE(catalog.find(p["type"].get<std::string>()) != nullptr) << p;
}

// On the meshes: no two parts overlap beyond the touching tolerance, the contacts connect every
// part, and each connector touches at least two members.
TEST(CatalogGenerator, PartsNeverInterpenetrateAndAllTouch) {
  for (const std::string name : {"aluminium-profiles", "flat-pack"}) {
    SCOPED_TRACE(name);
    test::TemporaryFolder folder;
    const common::PartCatalog catalog = written(name, folder.path() / "parts");
    const auto shapes = samples::catalog_part_shapes(catalog);
    geometry::SegmentedMeshCache cache(geometry::contacts_only());
    geometry::InterpenetrationChecker overlaps(0.2);
    int connectors = 0;
    for (std::uint64_t seed = 0; seed < 30; ++seed) {
      geometry::Assembly a = samples::generate_catalog_assembly(shapes, catalog.grid_mm, 5 + static_cast<int>(seed % 2), seed, "g", "../parts");
      for (auto& p : a.parts) p.mesh_file = folder.path() / "parts" / std::filesystem::path(p.mesh_ref).filename();
      const auto g = geometry::derive_assembly_geometry(a, cache);
      EXPECT_FALSE(overlaps.parts_interpenetrate(g)) << "seed " << seed;
      EXPECT_EQ(geometry::contact_components(g), 1) << "seed " << seed;
      for (std::size_t p = 0; p < a.parts.size(); ++p) {
        if (!common::fastens(catalog.find(a.parts[p].type)->role)) continue;
        ++connectors;
        std::set<int> touched;
        for (const auto& c : g.contacts) {
          const int pa = g.surface_part[static_cast<std::size_t>(c.surface_a)], pb = g.surface_part[static_cast<std::size_t>(c.surface_b)];
          if (pa == static_cast<int>(p)) touched.insert(pb);
          if (pb == static_cast<int>(p)) touched.insert(pa);
        }
        EXPECT_GE(touched.size(), 2u) << "seed " << seed << ": " << a.parts[p].id;
      }
    }
    EXPECT_GT(connectors, 5);
  }
}

// A catalog whose member has no solid side to mate: refused with a message, never a hang.
TEST(CatalogGenerator, RefusesACatalogWithNothingToMate) {
  test::TemporaryFolder folder;
  common::PartCatalog catalog;
  catalog.name = "spheres";
  catalog.folder = folder.path();
  catalog.types = {{"ball", common::PartRole::member, "ball.obj", 0, "", 0}};
  // An octahedron touches each side of its box in one vertex only.
  const geometry::TriangleMesh ball = test::mesh_of(
      {{20, 0, 20}, {-20, 0, 20}, {0, 20, 20}, {0, -20, 20}, {0, 0, 40}, {0, 0, 0}},
      {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  test::export_mesh(ball, folder.path() / "ball.obj", "obj");
  const auto shapes = samples::catalog_part_shapes(catalog);
  EXPECT_THROW(samples::generate_catalog_assembly(shapes, catalog.grid_mm, 3, 1, "x", "../parts"), common::InputError);
}

// A data set of the flat-pack catalog: its parts/ holds the catalog and its meshes, dataset.json
// names it, the robot fastens with its connectors, and both labels occur.
TEST(CatalogGenerator, ADataSetCarriesItsCatalog) {
  test::TemporaryFolder folder;
  samples::DatasetOptions options;
  options.part_counts = {5};
  options.counts = {16};
  samples::use_catalog(options, written("flat-pack", folder.path() / "catalog"));
  samples::generate_dataset(options, folder.path() / "data");
  const common::PartCatalog read = samples::dataset_catalog(folder.path() / "data");
  EXPECT_EQ(read.type_names(), options.catalog->type_names());
  EXPECT_EQ(read.folder, folder.path() / "data" / "parts");
  const auto description = common::read_json_file(folder.path() / "data" / "dataset.json", "dataset.json");
  EXPECT_EQ(description["generator_version"], samples::kCatalogGeneratorVersion);
  EXPECT_EQ(description["catalog"]["name"], "flat-pack");
  EXPECT_EQ(samples::dataset_robot(folder.path() / "data").bracket_types, std::vector<std::string>{"corner_block"});
  std::set<std::string> labels;
  for (const auto& row : samples::read_manifest(folder.path() / "data")) labels.insert(row.feasible);
  EXPECT_EQ(labels, (std::set<std::string>{"true", "false"}));
  // The same data set on one thread and on two, byte for byte.
  const auto files = [](const std::filesystem::path& root) {
    std::map<std::string, std::string> out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
      if (e.is_regular_file()) out[std::filesystem::relative(e.path(), root).string()] = test::read_text(e.path());
    }
    return out;
  };
  for (const int threads : {1, 2}) {
    options.threads = threads;
    samples::generate_dataset(options, folder.path() / ("threads" + std::to_string(threads)));
  }
  EXPECT_TRUE(files(folder.path() / "threads1") == files(folder.path() / "threads2"));
  EXPECT_TRUE(files(folder.path() / "threads1") == files(folder.path() / "data"));
}

// The flat-pack catalog's sample designs (from its Table 1 run's test split) with its robot, which
// fastens with corner blocks: the planner gives each the label it was generated with.
TEST(CatalogGenerator, FlatPackSamplesKeepTheirLabels) {
  const auto folder = test::source_path("samples/data/catalogs/flat-pack");
  const graph::RobotConfig robot = graph::read_robot_config(folder / "robot.json");
  EXPECT_EQ(robot.bracket_types, std::vector<std::string>{"corner_block"});
  graph::AssemblyPlanner planner(robot);
  for (const auto& [name, feasible] : std::vector<std::pair<std::string, bool>>{{"five_boards_buildable", true}, {"six_boards_blocked", false}}) {
    const geometry::Assembly a = geometry::read_assembly(folder / "designs" / name);
    ASSERT_TRUE(a.label.has_value()) << name;
    EXPECT_EQ(a.label->feasible, feasible) << name;
    EXPECT_EQ(planner.plan(geometry::derive_assembly_geometry(a)).status,
              feasible ? graph::PlanStatus::feasible : graph::PlanStatus::infeasible) << name;
  }
}

}  // namespace
}  // namespace feasiflow
