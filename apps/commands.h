// The feasiflow CLI's subcommands. Each add_*_command registers its options on the app and returns
// the function that runs it once parsing succeeded (exit code as result).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace feasiflow::apps {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_parts_command(CLI::App& app);
Command add_graph_command(CLI::App& app);
Command add_import_grace_command(CLI::App& app);
Command add_import_scene_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_dataset_command(CLI::App& app);
Command add_train_grace_command(CLI::App& app);
Command add_sequence_command(CLI::App& app);
Command add_embed_command(CLI::App& app);
Command add_train_flow_command(CLI::App& app);
Command add_score_command(CLI::App& app);
Command add_evaluate_command(CLI::App& app);
Command add_experiment_command(CLI::App& app);
Command add_explain_command(CLI::App& app);
Command add_analyse_command(CLI::App& app);
Command add_report_command(CLI::App& app);

}  // namespace feasiflow::apps
