#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "geometry/assembly_geometry.h"
#include "graph/assembly_graph.h"
#include "graph/graph_output.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/grace_import.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

graph::AssemblyGraph sample_graph(const std::string& name) {
  return graph::build_assembly_graph(test::sample_geometry(name));
}

// Contacts as "part/part:area" strings, sorted, rounded to 0.01 mm².
std::vector<std::string> contact_list(const graph::AssemblyGraph& g) {
  std::vector<std::string> out;
  for (const auto& e : g.surface_edges) {
    if (!e.contact) continue;
    std::string a = g.parts[g.surfaces[e.a].part].id, b = g.parts[g.surfaces[e.b].part].id;
    if (b < a) std::swap(a, b);
    char area[32];
    std::snprintf(area, sizeof area, "%.2f", e.contact_area_mm2);
    out.push_back(a + "/" + b + ":" + area);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The L joint, by hand: p1's end cap on p0's slotted side face (the cap's cross-section outside
// p0's 8 mm slot band: 2·(40·16 − 116 − 2·20) = 968 mm²), and the bracket's two outer faces
// (40×40) on the slotted faces of p0 and p1 (40 × 32 mm outside the slot opening).
TEST(AssemblyGraph, LJointContactsAreTheOnesListedByHand) {
  const graph::AssemblyGraph g = sample_graph("l_joint");
  EXPECT_EQ(g.parts.size(), 3u);
  EXPECT_EQ(g.surfaces.size(), 6u + 6u + 8u);
  EXPECT_EQ(contact_list(g), (std::vector<std::string>{"b0/p0:1280.00", "b0/p1:1280.00", "p0/p1:968.00"}));
  for (const auto& e : g.surface_edges) {
    if (e.contact) {
      EXPECT_NEAR(e.contact_gap_mm, 0.0, 1e-9);
      EXPECT_NEAR(e.min_distance_mm, 0.0, 1e-4);
      EXPECT_NEAR(e.normal_alignment, -1.0, 1e-9);
    }
  }
  EXPECT_EQ(g.same_part_edges.size(), 15u + 15u + 28u);
}

TEST(AssemblyGraph, FrameHasTwelveContacts) {
  const graph::AssemblyGraph g = sample_graph("frame");
  EXPECT_EQ(g.parts.size(), 8u);
  EXPECT_EQ(g.surfaces.size(), 4u * 6u + 4u * 8u);
  const auto contacts = contact_list(g);
  ASSERT_EQ(contacts.size(), 12u);
  EXPECT_EQ(std::count_if(contacts.begin(), contacts.end(), [](const std::string& c) { return c.find(":968.00") != std::string::npos; }), 4);
  EXPECT_EQ(std::count_if(contacts.begin(), contacts.end(), [](const std::string& c) { return c.find(":1280.00") != std::string::npos; }), 8);
}

TEST(AssemblyGraph, FloatingPartTouchesNothing) {
  const graph::AssemblyGraph g = sample_graph("floating_part");
  ASSERT_EQ(g.parts.size(), 4u);
  for (const auto& e : g.surface_edges) {
    EXPECT_FALSE(e.contact && (g.surfaces[e.a].part == 3 || g.surfaces[e.b].part == 3));
  }
  EXPECT_EQ(contact_list(g).size(), 3u);
}

// A canonical description of a graph that ignores part ids and order: per part, its features and
// the sorted features of its edges to other parts (identified by their pose).
std::vector<std::string> canonical(const graph::AssemblyGraph& g) {
  std::vector<std::string> parts;
  for (std::size_t p = 0; p < g.parts.size(); ++p) {
    std::vector<std::string> edges;
    for (const auto& e : g.surface_edges) {
      const int pa = g.surfaces[e.a].part, pb = g.surfaces[e.b].part;
      if (pa != static_cast<int>(p) && pb != static_cast<int>(p)) continue;
      const int mine = pa == static_cast<int>(p) ? e.a : e.b, other = mine == e.a ? e.b : e.a;
      char text[256];
      std::snprintf(text, sizeof text, "%.3f,%.3f,%.3f,%.4f|%.2f,%.2f,%d,%.3f,%.4f", g.surfaces[mine].centroid_mm.x(),
                    g.surfaces[mine].centroid_mm.y(), g.surfaces[mine].centroid_mm.z(), g.surfaces[other].area_mm2,
                    e.min_distance_mm, e.mean_distance_mm, e.contact ? 1 : 0, e.contact_area_mm2, e.normal_alignment);
      edges.push_back(text);
    }
    std::sort(edges.begin(), edges.end());
    char head[128];
    std::snprintf(head, sizeof head, "%s@%.3f,%.3f,%.3f:%zu:", g.parts[p].type.c_str(), g.parts[p].position_mm.x(),
                  g.parts[p].position_mm.y(), g.parts[p].position_mm.z(), g.parts[p].surfaces.size());
    std::string line = head;
    for (const auto& e : edges) line += e + ";";
    parts.push_back(line);
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

TEST(AssemblyGraph, RelabellingAndReorderingPartsGivesAnIsomorphicGraph) {
  auto assembly = geometry::read_assembly(test::source_path("samples/data/assemblies/frame"));
  const auto original = graph::build_assembly_graph(geometry::derive_assembly_geometry(assembly));
  std::reverse(assembly.parts.begin(), assembly.parts.end());
  std::swap(assembly.parts[1], assembly.parts[5]);
  for (std::size_t i = 0; i < assembly.parts.size(); ++i) assembly.parts[i].id = "renamed_" + std::to_string(i);
  const auto permuted = graph::build_assembly_graph(geometry::derive_assembly_geometry(assembly));
  EXPECT_EQ(original.surface_edges.size(), permuted.surface_edges.size());
  EXPECT_EQ(canonical(original), canonical(permuted));
}

TEST(AssemblyGraph, FeatureMatricesMatchTheirNames) {
  const graph::AssemblyGraph g = sample_graph("l_joint");
  const Eigen::MatrixXd parts = graph::part_features(g);
  EXPECT_EQ(parts.rows(), 3);
  EXPECT_EQ(parts.cols(), static_cast<Eigen::Index>(graph::part_feature_names().size()));
  EXPECT_EQ(g.parts[0].type, "profile_200");  // types are names; the encoder makes them one-hot
  EXPECT_EQ(g.parts[2].type, "angle_bracket");
  EXPECT_NEAR(parts(0, 0), 200.0, 1e-9);
  EXPECT_EQ(graph::surface_features(g).cols(), static_cast<Eigen::Index>(graph::surface_feature_names().size()));
  EXPECT_EQ(graph::surface_edge_features(g).rows(), static_cast<Eigen::Index>(g.surface_edges.size()));
  EXPECT_EQ(graph::surface_edge_features(g).cols(), static_cast<Eigen::Index>(graph::surface_edge_feature_names().size()));
  // Normals in the part frame do not depend on the pose: p0 and p1 are the same part turned 90°.
  EXPECT_TRUE(g.surfaces[g.parts[0].surfaces[4]].normal_in_part.isApprox(
      g.surfaces[g.parts[1].surfaces[4]].normal_in_part, 1e-12));
}

TEST(AssemblyGraph, JsonListsPartsSurfacesContactsAndEdges) {
  const graph::AssemblyGraph g = sample_graph("l_joint");
  const nlohmann::json doc = graph::graph_to_json(g);
  EXPECT_EQ(doc["parts"].size(), 3u);
  EXPECT_EQ(doc["surfaces"].size(), 20u);
  ASSERT_EQ(doc["contacts"].size(), 3u);
  EXPECT_TRUE(doc["contacts"][0].contains("gap_mm"));
  EXPECT_TRUE(doc["surfaces"][0].contains("area_mm2"));
  EXPECT_EQ(doc["surfaces"][0]["part"], "p0");
  EXPECT_EQ(doc["edges"].size(), g.surface_edges.size() + g.same_part_edges.size() + g.surfaces.size());
  const std::string dot = graph::graph_to_dot(g);
  EXPECT_EQ(dot.rfind("graph \"l_joint\" {", 0), 0u);
  EXPECT_NE(dot.find("\"p0/s0\""), std::string::npos);
}

// The DOT output of the L joint, byte for byte: each part's surfaces labelled s0, s1, … in order
// (they were once numbered by an address difference, different on every run).
TEST(AssemblyGraph, DotOutputIsTheKnownFile) {
  EXPECT_EQ(graph::graph_to_dot(sample_graph("l_joint")), test::read_text(test::source_path("tests/graph/l_joint.dot")));
}

// The imported GRACE fixture is the L joint: same parts, same contacts.
TEST(AssemblyGraph, ImportedGraceFixtureGivesTheExpectedGraph) {
  test::TemporaryFolder folder;
  samples::write_part_catalog(folder.path() / "parts");
  geometry::Assembly a = samples::import_grace_assembly(test::source_path("tests/samples/dataset/grace_fixture/a-000001"), "../parts");
  const auto file = folder.path() / "a-000001/assembly.json";
  test::write_text(file, geometry::assembly_to_json(a).dump());
  const auto g = graph::build_assembly_graph(geometry::derive_assembly_geometry(geometry::read_assembly(file)));
  EXPECT_EQ(g.parts.size(), 3u);
  EXPECT_EQ(g.surfaces.size(), 20u);
  EXPECT_EQ(contact_list(g), (std::vector<std::string>{"Part1/Part2:968.00", "Part1/Part3:1280.00", "Part2/Part3:1280.00"}));
}

}  // namespace
}  // namespace feasiflow
