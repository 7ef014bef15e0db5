#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>

#include "apps/commands.h"
#include "apps/progress.h"
#include "common/input_error.h"
#include "samples/dataset/dataset_generation.h"

namespace feasiflow::apps {

namespace {

struct GenerateOptions {
  samples::DatasetOptions dataset;
  std::vector<int> counts;
  std::string robot;
  std::string out;
};

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Generate a labelled data set of random catalog assemblies (labels from the planner), with "
                  "manifest.csv and the paper's splits: train feasible only, val and test balanced per part count.");
  sub->add_option("--parts", o->dataset.part_counts, "part counts, e.g. 5,6")->delimiter(',')->capture_default_str();
  sub->add_option("--count", o->counts, "designs per part count: one number for all, or one per part count (6036,2865)")
      ->delimiter(',')->required();
  sub->add_option("--seed", o->dataset.seed, "random seed (the same seed gives the same data set)")->capture_default_str();
  sub->add_option("--out", o->out, "output folder (a rerun with the same options resumes)")->required();
  sub->add_option("--robot", o->robot, "robot config JSON for the planner (default cell when absent)")->check(CLI::ExistingFile);
  sub->add_option("--threads", o->dataset.threads, "worker threads (0: all cores); the output does not depend on it")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--val-fraction", o->dataset.val_fraction, "val designs per class, as a fraction of the smaller class")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  sub->add_option("--test-fraction", o->dataset.test_fraction, "test designs per class, as a fraction of the smaller class")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  return {sub, [o] {
            if (o->dataset.val_fraction + o->dataset.test_fraction > 1.0) {
              throw common::InputError("--val-fraction", "", "val and test fractions add up to more than 1");
            }
            for (int n : o->dataset.part_counts) {
              if (n < 1 || n > 12) throw common::InputError("--parts", "", "part counts must be between 1 and 12");
            }
            if (o->counts.size() == 1) o->counts.assign(o->dataset.part_counts.size(), o->counts[0]);
            if (o->counts.size() != o->dataset.part_counts.size()) {
              throw common::InputError("--count", "", "give one count, or one per part count");
            }
            o->dataset.counts = o->counts;
            if (!o->robot.empty()) o->dataset.robot = graph::read_robot_config(o->robot);
            std::size_t total = 0;
            for (int c : o->counts) total += static_cast<std::size_t>(c);
            Progress progress("generating", total);
            std::mutex mutex;
            const auto summary = samples::generate_dataset(o->dataset, o->out, [&](std::size_t, std::size_t) {
              std::lock_guard<std::mutex> lock(mutex);
              progress.step();
            });
            for (const auto& row : summary.per_part_count) {
              spdlog::info("{} parts: {} designs, {} feasible ({:.0f}%), {} infeasible, {} undecided, {} reused",
                           row.n_parts, row.designs, row.feasible, 100.0 * row.feasible / std::max(1, row.designs),
                           row.infeasible, row.unknown, row.reused);
            }
            spdlog::info("wrote {} in {:.1f} s", o->out, summary.seconds);
            return 0;
          }};
}

}  // namespace feasiflow::apps
