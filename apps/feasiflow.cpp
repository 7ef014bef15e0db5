// feasiflow: the command-line tool. Exit codes: 0 success, 2 bad input (one line naming the file
// and field), 1 internal failure; commands that judge feasibility add their own (3: infeasible).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <vector>

#include "apps/commands.h"
#include "common/input_error.h"
#include "graph/encoder/grace_model.h"

int main(int argc, char** argv) {
  feasiflow::graph::configure_process_for_torch();
  CLI::App app{
      "feasiflow: from an assembly design (meshes + poses) derive its surfaces, contacts and graph, plan it, "
      "and score its feasibility with a normalizing flow trained on feasible designs only.\nRun 'feasiflow <command> --help' for a command's "
      "options."};
  app.require_subcommand(1);
  app.fallthrough();
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "log details (debug level) to stderr");
  app.add_flag("-q,--quiet", quiet, "log only errors; no progress display");

  using namespace feasiflow::apps;
  const std::vector<Command> commands{add_parts_command(app), add_graph_command(app),
                                      add_import_grace_command(app), add_import_scene_command(app), add_plan_command(app),
                                      add_generate_command(app),      add_dataset_command(app),      add_train_grace_command(app),
                                      add_sequence_command(app),      add_embed_command(app),
                                      add_train_flow_command(app),    add_score_command(app),
                                      add_evaluate_command(app),      add_experiment_command(app),
                                      add_explain_command(app),       add_analyse_command(app),
                                      add_report_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("feasiflow"));
  spdlog::set_pattern("feasiflow: %^%l%$: %v");
  spdlog::set_level(quiet ? spdlog::level::err : verbose ? spdlog::level::debug : spdlog::level::info);

  try {
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    return 1;
  } catch (const feasiflow::common::InputError& e) {
    std::cerr << "feasiflow: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "feasiflow: internal error: " << e.what() << "\n";
    return 1;
  }
}
