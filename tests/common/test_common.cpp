#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "common/column_standardiser.h"
#include "common/early_stopping.h"
#include "common/file_checksum.h"
#include "common/fnv1a.h"
#include "common/input_error.h"
#include "common/json_file.h"
#include "common/limits.h"
#include "common/part_types.h"
#include "common/readable_number.h"
#include "common/staged_folder.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

TEST(PartTypes, ThePapersCatalogInGracesOrder) {
  const common::PartCatalog& c = common::builtin_part_catalog();
  EXPECT_EQ(c.type_names(), (std::vector<std::string>{"profile_200", "profile_300", "angle_bracket"}));
  EXPECT_EQ(c.type_id("angle_bracket"), 2);
  EXPECT_FALSE(c.type_id("bolt").has_value());
  ASSERT_NE(common::part_type_of_grace_name("item_profile_300"), nullptr);
  EXPECT_EQ(common::part_type_of_grace_name("item_profile_300")->name, "profile_300");
  EXPECT_EQ(common::part_type_of_grace_name("item_profile_300")->grace_surface_count, 4);
  EXPECT_EQ(common::part_type_of_grace_name("item_angle_bracket")->grace_surface_count, 2);
  EXPECT_EQ(common::part_type_of_grace_name("profile_300"), nullptr);
  EXPECT_EQ(c.fastening_names(), std::vector<std::string>{"angle_bracket"});
  EXPECT_EQ(c.names_with_role(common::PartRole::member), (std::vector<std::string>{"profile_200", "profile_300"}));
}

TEST(PartCatalog, RoundTripsThroughItsFileAndResolvesMeshesBesideIt) {
  test::TemporaryFolder folder;
  common::PartCatalog c;
  c.name = "joinery";
  c.grid_mm = 25.0;
  c.types = {{"beam_500", common::PartRole::member, "beam.stl", 3, "", 0},
             {"dowel_8", common::PartRole::fastener, "meshes/dowel.obj", 1, "", 0},
             {"base_plate", common::PartRole::base, "base.ply", 5, "", 0}};
  for (const char* mesh : {"beam.stl", "meshes/dowel.obj", "base.ply"}) {
    std::filesystem::create_directories((folder.path() / mesh).parent_path());
    test::write_text(folder.path() / mesh, "x");
  }
  test::write_text(folder.path() / "catalog.json", common::part_catalog_to_json(c).dump());
  const common::PartCatalog read = common::read_part_catalog(folder.path() / "catalog.json");
  EXPECT_EQ(read.name, "joinery");
  EXPECT_EQ(read.grid_mm, 25.0);
  EXPECT_EQ(read.type_names(), c.type_names());
  EXPECT_EQ(read.types[1].role, common::PartRole::fastener);
  EXPECT_EQ(read.types[2].colour, 5);
  EXPECT_EQ(read.mesh_file(read.types[1]), folder.path() / "meshes/dowel.obj");
  EXPECT_EQ(read.fastening_names(), std::vector<std::string>{"dowel_8"});
  EXPECT_EQ(read.names_with_role(common::PartRole::base), std::vector<std::string>{"base_plate"});
}

// A catalog's meshes may be in cm or m, as an assembly's: the scale to mm is read, written back
// only when not mm (catalogs in mm read and write as before), and any other unit refused by name.
TEST(PartCatalog, UnitsOfItsMeshes) {
  common::PartCatalog c = common::builtin_part_catalog();
  EXPECT_FALSE(common::part_catalog_to_json(c).contains("units"));
  c.units = "m";
  auto doc = common::part_catalog_to_json(c);
  EXPECT_EQ(doc["units"], "m");
  const common::PartCatalog back = common::part_catalog_from_json(doc, "catalog.json", {});
  EXPECT_EQ(back.mesh_scale_to_mm, 1000.0);
  EXPECT_EQ(common::part_catalog_from_json(common::part_catalog_to_json(common::builtin_part_catalog()), "c", {}).mesh_scale_to_mm, 1.0);
  doc["units"] = "inch";
  try {
    common::part_catalog_from_json(doc, "catalog.json", {});
    ADD_FAILURE() << "accepted inches";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.field(), "units");
  }
}

TEST(PartCatalog, RefusesABadFileNamingTheField) {
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "beam.stl", "x");
  const auto refused = [&](const std::string& types, const std::string& field) {
    test::write_text(folder.path() / "catalog.json",
               R"({"format": "feasiflow-catalog", "format_version": 1, "name": "c", "types": )" + types + "}");
    try {
      common::read_part_catalog(folder.path() / "catalog.json");
      ADD_FAILURE() << "accepted " << types;
    } catch (const common::InputError& e) {
      EXPECT_EQ(e.field(), field) << types;
    }
  };
  refused("[]", "types");
  refused(R"([{"name": "Beam", "role": "member", "mesh": "beam.stl"}])", "types[0].name");
  refused(R"([{"name": "beam", "role": "strut", "mesh": "beam.stl"}])", "types[0].role");
  refused(R"([{"name": "beam", "role": "member", "mesh": "gone.stl"}])", "types[0].mesh");
  refused(R"([{"name": "beam", "role": "member", "mesh": "beam.stl"}, {"name": "beam", "role": "member", "mesh": "beam.stl"}])",
          "types[1].name");
  refused(R"([{"name": "beam", "role": "member", "mesh": "beam.stl", "colour": 9}])", "types[0].colour");
  // A name the file system refuses to look up (over 255 bytes; found by fuzzing) is no file.
  refused(R"([{"name": "beam", "role": "member", "mesh": ")" + std::string(300, 'e') + R"(.stl"}])", "types[0].mesh");
}

// Scores by epoch: the best is epoch 3 (0.9); with patience 2 epochs 4 and 5 do not improve, so
// training stops after epoch 5 and epoch 6 (which would have been better) never runs.
// The published FNV-1a test vectors (the hash of "", "a" and "foobar"), and the checksum of a file
// of those bytes.
TEST(Fnv1a, GivesThePublishedHashes) {
  EXPECT_EQ(common::fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(common::fnv1a("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(common::fnv1a("foobar"), 0x85944171f73967e8ULL);
  test::TemporaryFolder folder;
  test::write_text(folder.path() / "f", "foobar");
  EXPECT_EQ(common::file_checksum(folder.path() / "f"), "fnv1a64:85944171f73967e8");
}

// The one standardisation rule: population deviation; a column without spread (relative to its
// magnitude) keeps scale 1 and is marked; blocks fit as their rows together; no rows: 0 and 1.
TEST(ColumnStandardiser, MeanPopulationDeviationAndScaleOneWithoutSpread) {
  Eigen::MatrixXd rows(4, 3);
  rows << 1, 5, 1e6,  //
      3, 5, 1e6,      //
      5, 5, 1e6,      //
      7, 5, 1e6 + 1e-7;
  const common::ColumnStandardiser s = common::ColumnStandardiser::fit(rows);
  EXPECT_DOUBLE_EQ(s.mean(0), 4.0);
  EXPECT_DOUBLE_EQ(s.std_dev(0), std::sqrt(5.0));  // deviations ±1, ±3: (1 + 9 + 1 + 9) / 4
  EXPECT_DOUBLE_EQ(s.mean(1), 5.0);
  EXPECT_EQ(s.std_dev(1), 1.0);
  EXPECT_EQ(s.std_dev(2), 1.0);  // a spread of 4e-8 on a magnitude of 1e6 is none
  EXPECT_EQ(s.without_spread, (std::vector<bool>{false, true, true}));
  const Eigen::MatrixXd z = s.apply(rows);
  EXPECT_DOUBLE_EQ(z(3, 0), 3.0 / std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(z(0, 1), 0.0);
  EXPECT_NEAR(z(3, 2), 7.5e-8, 1e-9);

  const common::ColumnStandardiser blocks = common::ColumnStandardiser::fit({rows.topRows(1), rows.bottomRows(3)}, 3);
  EXPECT_TRUE(blocks.mean.isApprox(s.mean, 1e-15));
  EXPECT_TRUE(blocks.std_dev.isApprox(s.std_dev, 1e-15));
  const common::ColumnStandardiser none = common::ColumnStandardiser::fit(std::vector<Eigen::MatrixXd>{}, 2);
  EXPECT_EQ(none.mean, Eigen::RowVectorXd::Zero(2));
  EXPECT_EQ(none.std_dev, Eigen::RowVectorXd::Ones(2));
  EXPECT_THROW(s.apply(Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
}

TEST(ReadableNumber, FixedAtOrdinaryMagnitudesScientificBeyond) {
  using common::readable_number;
  EXPECT_EQ(readable_number(248.0), "248.00");
  EXPECT_EQ(readable_number(-15.574), "-15.57");
  EXPECT_EQ(readable_number(0.0), "0.00");
  EXPECT_EQ(readable_number(999999.0), "999999.00");
  EXPECT_EQ(readable_number(-2.0765339684383454e32), "-2.08e+32");
  EXPECT_EQ(readable_number(1e6), "1.00e+06");
  EXPECT_EQ(readable_number(3.1e-5), "3.10e-05");
  EXPECT_EQ(readable_number(0.004, 3), "0.004");
  EXPECT_EQ(readable_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(readable_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(readable_number(-std::numeric_limits<double>::max()), "-1.80e+308");
}

TEST(EarlyStopping, KeepsTheBestEpochAndStopsAfterPatience) {
  const std::vector<double> scores{0.5, 0.7, 0.9, 0.8, 0.85, 0.95};
  std::vector<int> run, best;
  const auto r = common::train_with_early_stopping(
      10, 2, [&](int e) -> std::optional<double> { run.push_back(e); return scores[static_cast<std::size_t>(e - 1)]; },
      [&](int e, double, bool is_best) { if (is_best) best.push_back(e); });
  EXPECT_EQ(run, (std::vector<int>{1, 2, 3, 4, 5}));
  EXPECT_EQ(best, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(r.best_epoch, 3);
  EXPECT_DOUBLE_EQ(r.best_score, 0.9);
  EXPECT_EQ(r.epochs_run, 5);
}

TEST(EarlyStopping, NegativeInfinityIsNeverBestAndNothingEndsTheLoop) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto never = common::train_with_early_stopping(3, 10, [&](int) -> std::optional<double> { return -inf; }, [](int, double, bool) {});
  EXPECT_EQ(never.best_epoch, 0);
  EXPECT_EQ(never.epochs_run, 3);
  const auto ended = common::train_with_early_stopping(
      10, 10, [](int e) -> std::optional<double> { return e < 3 ? std::optional<double>(e) : std::nullopt; }, [](int, double, bool) {});
  EXPECT_EQ(ended.best_epoch, 2);
  EXPECT_EQ(ended.epochs_run, 2);
}

TEST(AtomicFile, WritesTheWholeTextAndLeavesNoTemporary) {
  test::TemporaryFolder folder;
  const auto file = folder.path() / "a.txt";
  common::write_file_atomically(file, "first");
  common::write_file_atomically(file, "second, longer");
  EXPECT_EQ(test::read_text(file), "second, longer");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), std::filesystem::directory_iterator()), 1);
  EXPECT_THROW(common::write_file_atomically(folder.path() / "missing" / "b.txt", "x"), std::runtime_error);
}

// Threads writing one file at once (as MPI ranks do with a data set's dataset.json): each renames
// a whole file of its own into place, none fails, and no temporary stays behind.
TEST(AtomicFile, ConcurrentWritersOfOneFileEachLeaveAWholeFile) {
  test::TemporaryFolder folder;
  const auto file = folder.path() / "shared.json";
  const std::string text(100000, 'x');
  std::vector<std::thread> writers;
  for (int t = 0; t < 4; ++t) {
    writers.emplace_back([&] {
      for (int i = 0; i < 20; ++i) common::write_file_atomically(file, text);
    });
  }
  for (auto& w : writers) w.join();
  EXPECT_EQ(test::read_text(file), text);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), std::filesystem::directory_iterator()), 1);
}

// A staged folder replaces an earlier one of its kind whole (none of the old files stay), leaves no
// staging folder, and refuses a target that is empty, a file or a folder of other files.
TEST(StagedFolder, ReplacesAnEarlierFolderWholeAndRefusesOthers) {
  test::TemporaryFolder folder;
  const auto target = folder.path() / "report";
  for (const std::string file : {"old.png", "new.png"}) {
    common::StagedFolder staged(target, "summary.json", "--out", "report");
    test::write_text(staged.path() / "summary.json", file);
    test::write_text(staged.path() / file, file);
    EXPECT_EQ(test::read_text(target / "summary.json"), file == "new.png" ? "old.png" : "") << "visible before commit";
    staged.commit();
  }
  EXPECT_EQ(test::read_text(target / "summary.json"), "new.png");
  EXPECT_FALSE(std::filesystem::exists(target / "old.png"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), {}), 1) << "a staging folder stayed";
  {
    common::StagedFolder failed(target, "summary.json", "--out", "report");  // a run that fails before it commits
    test::write_text(failed.path() / "summary.json", "half");
  }
  EXPECT_EQ(test::read_text(target / "summary.json"), "new.png");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), {}), 1) << "a failed run left its staging folder";
  test::write_text(folder.path() / "a_file", "x");
  test::write_text(folder.path() / "other/notes.txt", "x");
  for (const std::string bad : {"", "a_file", "other"}) {
    EXPECT_THROW(common::StagedFolder(bad.empty() ? std::filesystem::path() : folder.path() / bad, "summary.json", "--out", "report"),
                 common::InputError)
        << bad;
  }
}

// A limit refuses what is over it with a message saying how to raise it, and --limit's NAME=N
// raises it; unknown names and bad numbers are refused naming --limit.
TEST(Limits, RefuseWhatIsOverThemAndRaiseByName) {
  const std::int64_t before = common::limits().design_parts;
  EXPECT_NO_THROW(common::check_limit("design_parts", before, "a.json", "parts", "the design's part count"));
  try {
    common::check_limit("design_parts", before + 1, "a.json", "parts", "the design's part count");
    ADD_FAILURE() << "over the limit was accepted";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.file(), "a.json");
    EXPECT_EQ(e.field(), "parts");
    EXPECT_NE(std::string(e.what()).find("--limit design_parts=" + std::to_string(before + 1)), std::string::npos) << e.what();
  }
  common::set_limit("design_parts=" + std::to_string(before + 1));
  EXPECT_NO_THROW(common::check_limit("design_parts", before + 1, "a.json", "parts", "the design's part count"));
  common::set_limit("design_parts=" + std::to_string(before));
  EXPECT_EQ(common::limits().design_parts, before);
  for (const std::string bad : {"no_such=3", "design_parts", "design_parts=", "design_parts=0", "design_parts=-4", "design_parts=2x",
                                "design_parts=99999999999999999999"}) {
    EXPECT_THROW(common::set_limit(bad), common::InputError) << bad;
  }
  EXPECT_EQ(common::limits().design_parts, before);
  EXPECT_EQ(common::limit_names().size(), 7u);
}

TEST(JsonFile, ErrorsNameTheFileAndTheField) {
  test::TemporaryFolder folder;
  const auto file = folder.path() / "m.json";
  test::write_text(file, R"({"format": "other", "format_version": 1})");
  try {
    common::read_versioned_json_file(file, "a model", "feasiflow-model", 1);
    FAIL() << "accepted a wrong format";
  } catch (const common::InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.field(), "format");
  }
  test::write_text(file, R"({"format": "feasiflow-model", "format_version": 2})");
  EXPECT_THROW(common::read_versioned_json_file(file, "a model", "feasiflow-model", 1), common::InputError);
  test::write_text(file, "{not json");
  EXPECT_THROW(common::read_json_file(file, "a model"), common::InputError);
  EXPECT_THROW(common::read_json_file(folder.path() / "none.json", "a model"), common::InputError);
  // A key given twice in one object is refused by its path (the parser would keep the last one);
  // the same key in two objects is not a repeat.
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"delta": 1, "delta": 2})", "delta"}, {R"({"robot": {"arms": 1, "cell": "general", "arms": 2}})", "robot.arms"},
           {R"({"parts": [{"id": "a"}, {"id": "b", "mesh": "m", "id": "c"}]})", "parts.id"}}) {
    test::write_text(file, text);
    try {
      common::read_json_file(file, "a model");
      ADD_FAILURE() << "accepted " << text;
    } catch (const common::InputError& e) {
      EXPECT_EQ(e.field(), field) << text;
      EXPECT_NE(std::string(e.what()).find("given twice"), std::string::npos) << e.what();
    }
  }
  test::write_text(file, R"({"parts": [{"id": "a"}, {"id": "b"}], "id": "top", "nested": {"id": 1}})");
  EXPECT_EQ(common::read_json_file(file, "a model")["parts"][1]["id"], "b");
}

}  // namespace
}  // namespace feasiflow
