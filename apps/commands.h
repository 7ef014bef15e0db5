// The feasiflow CLI's subcommands. Each add_*_command registers its options on the app and returns
// the function that runs it once parsing succeeded (exit code as result).
//
// The CLI itself holds the commands that need no LibTorch (parts, graph, import-grace,
// import-scene, plan); the others live in the module feasiflow_model_commands, which the CLI loads
// (model_commands_module) only when one of them is named or the full help is asked for: LibTorch,
// OpenCV and VTK are about 300 shared libraries whose loading takes most of a second.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace feasiflow::apps {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// In the CLI.
Command add_parts_command(CLI::App& app);
Command add_graph_command(CLI::App& app);
Command add_import_grace_command(CLI::App& app);
Command add_import_scene_command(CLI::App& app);
Command add_plan_command(CLI::App& app);

// In the model-commands module.
Command add_generate_command(CLI::App& app);
Command add_dataset_command(CLI::App& app);
Command add_train_grace_command(CLI::App& app);
Command add_sequence_command(CLI::App& app);
Command add_embed_command(CLI::App& app);
Command add_train_flow_command(CLI::App& app);
Command add_score_command(CLI::App& app);
Command add_fit_domain_command(CLI::App& app);
Command add_ensemble_command(CLI::App& app);
Command add_evaluate_command(CLI::App& app);
Command add_experiment_command(CLI::App& app);
Command add_explain_command(CLI::App& app);
Command add_analyse_command(CLI::App& app);
Command add_report_command(CLI::App& app);

// The names of the module's commands, and the C symbol through which the CLI registers them
// (after it configured LibTorch's threads for the process).
inline const std::vector<std::string>& model_command_names() {
  static const std::vector<std::string> names{"generate", "dataset",    "train-grace", "sequence", "embed",   "train-flow",
                                              "score",    "fit-domain", "ensemble", "evaluate",    "experiment", "explain", "analyse", "report"};
  return names;
}
using AddModelCommands = void(CLI::App& app, std::vector<Command>& commands);
constexpr const char* kAddModelCommandsSymbol = "feasiflow_add_model_commands";
constexpr const char* kModelCommandsModule = "libfeasiflow_model_commands.so";

}  // namespace feasiflow::apps
