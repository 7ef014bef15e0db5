// import-scene on real assemblies from public repositories (samples/data/real, each folder's
// SOURCE.md gives the source, licence and the touching pairs a person sees): imported, their
// touching part pairs found, planned with a reason for every part, scored.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

using Pairs = std::set<std::pair<std::string, std::string>>;

struct Imported {
  std::string folder;
  nlohmann::json graph;
};

Imported import_real(const test::TemporaryFolder& tmp, const std::string& source, const std::vector<std::string>& options = {}) {
  const std::string out = (tmp.path() / "imported").string();
  std::vector<std::string> args{"import-scene", test::source_path("samples/data/real/" + source).string(), "--out", out};
  args.insert(args.end(), options.begin(), options.end());
  const auto r = test::run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto g = test::run_cli({"graph", out});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  return {out, g.exit_code == 0 ? nlohmann::json::parse(g.out) : nlohmann::json()};
}

Pairs touching_pairs(const nlohmann::json& graph) {
  Pairs pairs;
  for (const auto& c : graph.at("contacts")) {
    std::string a = c.at("a").get<std::string>(), b = c.at("b").get<std::string>();
    a = a.substr(0, a.find('/'));
    b = b.substr(0, b.find('/'));
    pairs.insert({std::min(a, b), std::max(a, b)});
  }
  return pairs;
}

Pairs numbered_pairs(const std::string& prefix, const std::vector<std::pair<int, int>>& numbers) {
  Pairs pairs;
  for (const auto& [a, b] : numbers) {
    const std::string x = prefix + std::to_string(a), y = prefix + std::to_string(b);
    pairs.insert({std::min(x, y), std::max(x, y)});
  }
  return pairs;
}

// The planner's verdict on an imported design: feasible, or infeasible with every part not placed
// in each deepest partial sequence named with a constraint.
void expect_verdict_with_reasons(const std::string& folder, std::size_t parts) {
  const auto r = test::run_cli({"plan", folder, "--json"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << r.err;
  const auto plan = nlohmann::json::parse(r.out).at("designs").at(0);
  if (r.exit_code == 0) return;
  const std::set<std::string> known{"below_table", "no_grasp", "not_connected", "part_collision", "gripper_collision", "finger_hits_table",
                                    "holding_limit"};
  const auto& partial = plan.at("reasons").at("deepest_partial");
  const auto& blocked = plan.at("reasons").at("blocked");
  ASSERT_FALSE(partial.empty());
  for (std::size_t d = 0; d < partial.size(); ++d) {
    EXPECT_EQ(partial[d].size() + blocked[d].size(), parts);
    for (const auto& b : blocked[d]) {
      EXPECT_EQ(known.count(b.at("constraint").get<std::string>()), 1u) << b.dump();
    }
  }
}

// The shipped model scores it and says it is outside its domain: real parts have no catalog type
// (exit 5). Where the flow gives a design no density at all (log q not finite: null in the JSON),
// that is one of the reasons, never an error.
void expect_scored(const std::string& folder) {
  const auto r = test::run_cli({"score", folder, "--model", test::shipped_model(), "--json"});
  ASSERT_EQ(r.exit_code, 5) << r.err;
  const auto scores = nlohmann::json::parse(r.out).at("designs");
  ASSERT_EQ(scores.size(), 1u);
  EXPECT_EQ(scores[0].at("status"), "out_of_domain");
  const auto& log_q = scores[0].at("log_q");
  if (log_q.is_null()) {
    EXPECT_NE(scores[0].at("out_of_domain").dump().find("log q is not finite"), std::string::npos) << scores[0].dump();
  } else {
    EXPECT_TRUE(std::isfinite(log_q.get<double>()));
  }
}

// Six two-brick stacks on a table (yijiangh/assembly_instances): the published contact list.
TEST(ImportSceneCommand, BrickStacksHaveThePublishedContacts) {
  test::TemporaryFolder tmp;
  const Imported a = import_real(tmp, "brick_stacks");
  Pairs expected;
  for (const auto& [x, y] : std::vector<std::pair<std::string, std::string>>{
           {"0", "table"}, {"1", "table"}, {"2", "table"}, {"3", "table"}, {"4", "table"}, {"5", "table"},
           {"0", "6"}, {"1", "7"}, {"2", "8"}, {"3", "9"}, {"4", "10"}, {"5", "11"}}) {
    const std::string p = "element_place_" + x, q = y == "table" ? "support_place_table" : "element_place_" + y;
    expected.insert({std::min(p, q), std::max(p, q)});
  }
  EXPECT_EQ(touching_pairs(a.graph), expected);
  expect_verdict_with_reasons(a.folder, 13);
  expect_scored(a.folder);
}

// A 4×4×4 voxel puzzle of nine pieces (EPFL-LGG/TopoLite): its 27 face-sharing piece pairs, not
// the 7 that meet only along an edge or at a corner.
TEST(ImportSceneCommand, VoxelPuzzleHasItsFaceSharingPairs) {
  test::TemporaryFolder tmp;
  const Imported a = import_real(tmp, "voxel_puzzle_9", {"--units", "m"});
  EXPECT_EQ(touching_pairs(a.graph),
            numbered_pairs("part_", {{1, 2}, {1, 4}, {1, 5}, {1, 7}, {1, 9}, {2, 3}, {2, 4}, {2, 5}, {2, 8}, {3, 4}, {3, 6}, {3, 8}, {3, 9}, {4, 5},
                                     {4, 6}, {4, 7}, {4, 9}, {5, 6}, {5, 7}, {5, 8}, {5, 9}, {6, 7}, {6, 8}, {6, 9}, {7, 8}, {7, 9}, {8, 9}}));
  expect_verdict_with_reasons(a.folder, 9);
  expect_scored(a.folder);
}

// A timber frame of four posts and two rings of beams, all halving joints, two of them tapered
// (TopoLite; its OBJ files carry a "face count" line that the import drops): the 20 joints.
TEST(ImportSceneCommand, TimberFrameHasItsTwentyHalvingJoints) {
  test::TemporaryFolder tmp;
  const Imported a = import_real(tmp, "timber_frame", {"--units", "m"});
  EXPECT_EQ(touching_pairs(a.graph),
            numbered_pairs("piece", {{0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 4}, {3, 4}, {0, 5}, {0, 6}, {1, 7}, {1, 8},
                                     {5, 9}, {6, 9}, {7, 10}, {8, 10}, {9, 11}, {9, 12}, {10, 11}, {10, 12}, {11, 13}, {12, 13}}));
  expect_verdict_with_reasons(a.folder, 14);
  expect_scored(a.folder);
}

// Three bars joined by 60° end laps, over and under in a cycle (TopoLite).
TEST(ImportSceneCommand, HalfLapTriangleHasItsThreeLaps) {
  test::TemporaryFolder tmp;
  const Imported a = import_real(tmp, "halflap_triangle", {"--units", "cm"});
  EXPECT_EQ(touching_pairs(a.graph), numbered_pairs("piece", {{0, 1}, {0, 2}, {1, 2}}));
  expect_verdict_with_reasons(a.folder, 3);
}

// A multi-body GLB (trimesh's pins.glb, written with an unpadded JSON chunk): one part per node,
// the six dowels sharing one mesh, each dowel touching the plate through the curved wall of its
// 24-gon hole (about π · 6.35 · 12.7 = 253 mm² each).
TEST(ImportSceneCommand, GlbNodesBecomePartsWithSharedMeshesAndDowelsInTheirHoles) {
  test::TemporaryFolder tmp;
  const Imported a = import_real(tmp, "dowel_plate/pins.glb", {"--units", "mm"});
  ASSERT_EQ(a.graph.at("parts").size(), 7u);
  const auto assembly = nlohmann::json::parse(test::read_text(std::filesystem::path(a.folder) / "assembly.json"));
  std::set<std::string> meshes;
  for (const auto& p : assembly.at("parts")) meshes.insert(p.at("mesh").get<std::string>());
  EXPECT_EQ(meshes.size(), 2u);
  Pairs expected;
  for (int n = 9; n <= 14; ++n) expected.insert({"dowel_1_" + std::to_string(n) + "_6_8_7", "sides_1_5_2_4_3"});
  EXPECT_EQ(touching_pairs(a.graph), expected);
  std::map<std::string, double> area;
  std::map<std::string, std::string> part_of;
  for (const auto& s : a.graph.at("surfaces")) part_of[s.at("id")] = s.at("part");
  for (const auto& c : a.graph.at("contacts")) area[std::min(part_of[c.at("a")], part_of[c.at("b")])] += c.at("area_mm2").get<double>();
  for (const auto& [dowel, mm2] : area) EXPECT_NEAR(mm2, M_PI * 6.35 * 12.7, 0.1 * M_PI * 6.35 * 12.7) << dowel;
  expect_verdict_with_reasons(a.folder, 7);
}

TEST(ImportSceneCommand, RefusesAnOutputFolderThatIsNotEmpty) {
  test::TemporaryFolder tmp;
  test::write_text(tmp.path() / "out/old.txt", "x");
  test::expect_one_line_error(test::run_cli({"import-scene", test::source_path("samples/data/real/brick_stacks").string(), "--out",
                                             (tmp.path() / "out").string()}),
                              "--out");
}

// With --catalog, the parts of another catalog match none: each is named with how near it came, the
// design is written with its own meshes and no types; a tolerance of 0 is refused.
TEST(ImportSceneCommand, PartsOfAnotherCatalogMatchNoneAndSaySo) {
  test::TemporaryFolder tmp;
  const std::string bench = test::source_path("examples/own-parts/bench.obj").string(), out = (tmp.path() / "bench").string();
  const auto r = test::run_cli({"import-scene", bench, "--units", "m", "--up", "y", "--catalog", test::source_path("samples/data/parts/catalog.json").string(),
                                "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 of 5 parts matched a type of catalog"), std::string::npos) << r.err;
  for (const std::string part : {"wall_left", "wall_right", "top", "block_left", "block_right"}) {
    EXPECT_NE(r.err.find("part " + part + " matches no catalog type"), std::string::npos) << r.err;
  }
  const auto doc = nlohmann::json::parse(test::read_text(out + "/assembly.json"));
  for (const auto& part : doc.at("parts")) {
    EXPECT_FALSE(part.contains("type") && !part["type"].get<std::string>().empty()) << part.dump();
    EXPECT_EQ(part.at("mesh").get<std::string>().rfind("meshes/catalog/", 0), std::string::npos) << part.dump();
  }
  test::expect_one_line_error(test::run_cli({"import-scene", bench, "--catalog", test::source_path("examples/own-parts/catalog.json").string(),
                                             "--match-tolerance-mm", "0", "--out", (tmp.path() / "other").string()}),
                              "--match-tolerance-mm");
}

}  // namespace
}  // namespace feasiflow
