#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <mutex>

#include "analysis/baselines/difficulty.h"
#include "apps/commands.h"
#include "apps/geometry_options.h"
#include "apps/mpi_world.h"
#include "apps/number_checks.h"
#include "apps/progress.h"
#include "apps/switch_option.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/limits.h"
#include "samples/dataset/dataset_generation.h"

namespace feasiflow::apps {

namespace {

// Computes the data set's difficulty report into <data>/difficulty.json and prints its table.
void write_difficulty(const std::filesystem::path& data) {
  std::unique_ptr<Progress> progress;
  std::string stage;
  const auto report = analysis::write_difficulty_report(data, [&](const std::string& split, std::size_t, std::size_t total) {
    if (split != stage) progress = std::make_unique<Progress>("statistics of " + split, total), stage = split;
    progress->step();
  });
  progress.reset();
  if (!report) {
    spdlog::warn("no difficulty report for {}: its val or test split lacks feasible or infeasible designs", data.string());
    return;
  }
  std::cout << analysis::difficulty_markdown(*report);
  spdlog::info("difficulty: {} (bounds: single statistic {:.2f}, supervised {:.2f}); wrote {}",
               report->within_bounds() ? "within bounds" : "NOT within bounds", report->statistic_bound, report->supervised_bound,
               (data / "difficulty.json").string());
}

struct GenerateOptions {
  samples::DatasetOptions dataset;
  std::vector<int> counts;
  std::string robot;
  std::string catalog;
  std::string out;
};

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Generate a labelled data set of catalog assemblies in matched pairs (a random design and a one-part move of it "
                  "the planner labels the other way; labels from the planner), with manifest.csv, the paper's splits (train "
                  "feasible only, val and test balanced per part count) and difficulty.json.");
  sub->add_option("--parts", o->dataset.part_counts, "part counts, e.g. 5,6")->delimiter(',')->capture_default_str();
  sub->add_option("--count", o->counts, "designs per part count: one number for all, or one per part count (6036,2865); "
                                         "matched pairs round it up to even")
      ->delimiter(',')->check(whole_int(1))->required();
  add_contact_options(sub, o->dataset.contact);
  sub->add_option("--seed", o->dataset.seed, "random seed (the same seed gives the same data set)")
      ->check(whole_number(0))
      ->capture_default_str();
  sub->add_option("--out", o->out, "output folder (a rerun with the same options resumes)")->required();
  sub->add_option("--robot", o->robot, "the robot cell that labels the designs: paper (default), general, or a cell file (docs/robot-cells.md)");
  sub->add_option("--catalog", o->catalog,
                  "catalog.json of the parts to compose (the catalog generator; its connectors and fasteners become the robot's "
                  "bracket_types); default: the built-in profiles and their generator")
      ->check(CLI::ExistingFile);
  sub->add_option("--threads", o->dataset.threads, "worker threads (0: all cores); the output does not depend on it")
      ->check(whole_int(0))->capture_default_str();
  add_off_flag(sub, "unpaired", o->dataset.matched_pairs,
                "random designs, not matched pairs (generator version 1, the earlier data sets: a simple statistic such as "
                "the total contact area predicts their labels)");
  sub->add_option("--val-fraction", o->dataset.val_fraction, "val designs per class, as a fraction of the smaller class (pairs: of the pairs)")
      ->check(real_number(0.0, 1.0))->capture_default_str();
  sub->add_option("--test-fraction", o->dataset.test_fraction, "test designs per class, as a fraction of the smaller class (pairs: of the pairs)")
      ->check(real_number(0.0, 1.0))->capture_default_str();
  return {sub, [o] {
            if (o->dataset.val_fraction + o->dataset.test_fraction > 1.0) {
              throw common::InputError("--val-fraction", "", "val and test fractions add up to more than 1");
            }
            for (int n : o->dataset.part_counts) {
              if (n < 1 || n > 12) throw common::InputError("--parts", "", "part counts must be between 1 and 12");
              if (std::count(o->dataset.part_counts.begin(), o->dataset.part_counts.end(), n) > 1) {
                throw common::InputError("--parts", "", std::to_string(n) + " is given twice");
              }
            }
            if (o->counts.size() == 1) o->counts.assign(o->dataset.part_counts.size(), o->counts[0]);
            if (o->counts.size() != o->dataset.part_counts.size()) {
              throw common::InputError("--count", "", "give one count, or one per part count");
            }
            o->dataset.counts = o->counts;
            if (!o->robot.empty()) o->dataset.robot = graph::robot_config_named(o->robot);
            if (!o->catalog.empty()) samples::use_catalog(o->dataset, common::read_part_catalog(o->catalog));
            std::size_t total = 0;
            for (int c : o->counts) total += static_cast<std::size_t>(c);
            common::check_limit("designs", static_cast<std::int64_t>(total), "--count", "", "the designs asked for");
            Progress progress("generating", total);
            std::mutex mutex;
            const auto step = [&](std::size_t, std::size_t) {
              std::lock_guard<std::mutex> lock(mutex);
              progress.step();
            };
            const auto report = [&](const samples::DatasetSummary& summary) {
              for (const auto& row : summary.per_part_count) {
                spdlog::info("{} parts: {} designs, {} feasible ({:.0f}%), {} infeasible, {} undecided, {} reused{}",
                             row.n_parts, row.designs, row.feasible, 100.0 * row.feasible / std::max(1, row.designs),
                             row.infeasible, row.unknown, row.reused,
                             row.unpaired ? fmt::format(", {} pair jobs without a pair", row.unpaired) : std::string());
              }
              spdlog::info("wrote {} in {:.1f} s", o->out, summary.seconds);
              write_difficulty(o->out);
              return 0;
            };
            if (MpiWorld::get().size() == 1) return report(samples::generate_dataset(o->dataset, o->out, step));
            // Across ranks: each makes its share of the jobs into the folder, then rank 0 finds them all
            // done and writes the manifest, as one process would (its "reused" counts every rank's).
            const MpiWorld& world = MpiWorld::get();
            return run_across_ranks(
                static_cast<std::size_t>(world.size()), 1,
                [&](RankShare) {
                  samples::generate_dataset_share(o->dataset, o->out, world.rank(), world.size(), step);
                  return std::string();
                },
                [&](const std::vector<std::string>&) { return report(samples::generate_dataset(o->dataset, o->out)); });
          }};
}

Command add_dataset_command(CLI::App& app) {
  auto data = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("dataset", "Inspect a labelled data set.");
  sub->require_subcommand(1);
  CLI::App* difficulty = sub->add_subcommand(
      "difficulty", "How well simple design statistics (counts, contact areas, sizes, layers, the planner's blocking counts with the "
                    "data set's robot) and supervised models on them predict the test labels, per part count: difficulty.json and a table.");
  difficulty->add_option("data", *data, "data set folder (manifest.csv)")->required()->check(CLI::ExistingDirectory);
  return {sub, [data] {
            write_difficulty(*data);
            return 0;
          }};
}

}  // namespace feasiflow::apps
