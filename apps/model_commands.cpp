// The model-commands module's entry point (apps/commands.h): registers every command that needs
// LibTorch on the CLI's app.
#include "apps/commands.h"
#include "graph/encoder/grace_model.h"

extern "C" void feasiflow_add_model_commands(CLI::App& app,
                                                                                     std::vector<feasiflow::apps::Command>& commands) {
  using namespace feasiflow::apps;
  feasiflow::graph::configure_process_for_torch();
  for (auto add : {add_generate_command, add_dataset_command, add_train_grace_command, add_sequence_command, add_embed_command,
                   add_train_flow_command, add_score_command, add_fit_domain_command, add_ensemble_command, add_evaluate_command, add_experiment_command, add_explain_command,
                   add_analyse_command, add_report_command}) {
    commands.push_back(add(app));
  }
}
