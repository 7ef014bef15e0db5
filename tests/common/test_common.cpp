#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <vector>

#include "common/atomic_file.h"
#include "common/early_stopping.h"
#include "common/input_error.h"
#include "common/json_file.h"
#include "common/part_types.h"
#include "tests/support/test_support.h"

namespace feasiflow {
namespace {

TEST(PartTypes, ThePapersCatalogInGracesOrder) {
  const auto& types = common::part_types();
  ASSERT_EQ(types.size(), 3u);
  EXPECT_EQ(types[0].name, "profile_200");
  EXPECT_EQ(types[1].name, "profile_300");
  EXPECT_EQ(types[2].name, "angle_bracket");
  EXPECT_EQ(common::part_type_id("angle_bracket"), 2);
  EXPECT_FALSE(common::part_type_id("bolt").has_value());
  ASSERT_NE(common::part_type_of_grace_name("item_profile_300"), nullptr);
  EXPECT_EQ(common::part_type_of_grace_name("item_profile_300")->name, "profile_300");
  EXPECT_EQ(common::part_type_of_grace_name("item_profile_300")->grace_surface_count, 4);
  EXPECT_EQ(common::part_type_of_grace_name("item_angle_bracket")->grace_surface_count, 2);
  EXPECT_EQ(common::part_type_of_grace_name("profile_300"), nullptr);
  EXPECT_EQ(common::part_types_with_role(common::PartRole::connector), std::vector<std::string>{"angle_bracket"});
  EXPECT_EQ(common::part_types_with_role(common::PartRole::member), (std::vector<std::string>{"profile_200", "profile_300"}));
}

// Scores by epoch: the best is epoch 3 (0.9); with patience 2 epochs 4 and 5 do not improve, so
// training stops after epoch 5 and epoch 6 (which would have been better) never runs.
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
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
  EXPECT_THROW(common::write_file_atomically(folder.path() / "missing" / "b.txt", "x"), std::runtime_error);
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
}

}  // namespace
}  // namespace feasiflow
