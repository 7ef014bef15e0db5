// feasiflow: the command-line tool. Exit codes: 0 success, 2 bad input (one line naming the file
// and field), 1 internal failure; commands that judge feasibility add their own (3: infeasible).
#include <dlfcn.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "apps/commands.h"
#include "apps/mpi_world.h"
#include "common/input_error.h"
#include "common/limits.h"
#include "feasiflow_commit.h"

namespace {

using feasiflow::apps::Command;

// Whether the command line needs the model-commands module: it names one of its commands, or no
// command of the CLI's own (the full help, a typo that CLI11 should answer with every command).
bool needs_model_commands(int argc, char** argv) {
  static const std::vector<std::string> own{"parts", "graph", "import-grace", "import-scene", "plan"};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (!arg.empty() && arg[0] == '-') continue;
    return std::find(own.begin(), own.end(), arg) == own.end();
  }
  return true;
}

// Loads the module from the library folder beside the CLI's (bin/../<libdir> installed, bin/../lib
// in the build tree) and registers its commands. RTLD_GLOBAL: LibTorch's OpenBLAS is then found
// by name when the module sets its threads.
void add_model_commands(CLI::App& app, std::vector<Command>& commands) {
  const std::filesystem::path prefix = std::filesystem::canonical("/proc/self/exe").parent_path().parent_path();
  std::filesystem::path module = prefix / FEASIFLOW_INSTALL_LIBDIR / feasiflow::apps::kModelCommandsModule;
  if (!std::filesystem::exists(module)) module = prefix / "lib" / feasiflow::apps::kModelCommandsModule;
  void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) throw std::runtime_error(std::string("cannot load the model commands: ") + dlerror());
  auto* add = reinterpret_cast<feasiflow::apps::AddModelCommands*>(dlsym(handle, feasiflow::apps::kAddModelCommandsSymbol));
  if (add == nullptr) throw std::runtime_error(module.string() + " has no " + feasiflow::apps::kAddModelCommandsSymbol);
  add(app, commands);
}

// CLI11's range checks compare, and NaN compares false: a NaN or infinite number is refused for
// every option at once, before any command sees it. Throws InputError naming the option.
// An empty value (--out "") is refused the same way: no option of the CLI means anything by it.
void refuse_empty_and_non_finite_values(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* option : sub->get_options()) {
      for (const std::string& value : option->results()) {
        if (value.empty() && option->get_expected_min() > 0) throw feasiflow::common::InputError(option->get_name(), "", "is empty");
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (end != value.c_str() && *end == '\0' && !std::isfinite(x)) {
          throw feasiflow::common::InputError(option->get_name(), "", value + " is not a finite number");
        }
      }
    }
    refuse_empty_and_non_finite_values(*sub);
  }
}

// Edits (insertions, deletions, substitutions) that turn a into b.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The first word of the command line that is no option (or an option's value): the command asked
// for, or empty.
std::string command_word(int argc, char** argv, int& index) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--limit") {
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;
    index = i;
    return arg;
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "feasiflow: from an assembly design (meshes + poses) derive its surfaces, contacts and graph, plan it, "
      "and score its feasibility with a normalizing flow trained on feasible designs only.\nRun 'feasiflow <command> --help' for a command's "
      "options."};
  app.name("feasiflow");
  app.require_subcommand(1);
  app.fallthrough();
  app.set_version_flag("--version", std::string("feasiflow ") + FEASIFLOW_VERSION + " (commit " + FEASIFLOW_COMMIT + "; " + FEASIFLOW_BUILD_OPTIONS +
                                        "; vector kernels chosen at run time)");
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "log each stage of work with what it found and its time (debug level) to stderr");
  app.add_flag("-q,--quiet", quiet, "log only errors; no progress display");
  std::vector<std::string> raised_limits;
  app.add_option("--limit", raised_limits,
                 "NAME=N: raise (or lower) one of the sizes a file or option may make, for this run; repeatable. The limits: " +
                     [] {
                       std::string names;
                       for (const std::string& n : feasiflow::common::limit_names()) names += (names.empty() ? "" : ", ") + n;
                       return names;
                     }() + " (docs/hardening.md)");

  using namespace feasiflow::apps;
  std::vector<Command> commands{add_parts_command(app), add_graph_command(app), add_import_grace_command(app), add_import_scene_command(app),
                                add_plan_command(app)};
  try {
    if (needs_model_commands(argc, argv)) add_model_commands(app, commands);
  } catch (const std::exception& e) {
    std::cerr << "feasiflow: internal error: " << e.what() << "\n";
    return 1;
  }
  // `help` and `help COMMAND` as --help; a word that names no command, with the nearest one.
  int word_index = 0;
  const std::string word = command_word(argc, argv, word_index);
  if (word == "help") {
    const std::string topic = word_index + 1 < argc ? argv[word_index + 1] : "";
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) sub = s->get_name() == topic ? s : sub;
    if (!topic.empty() && sub == nullptr) {
      std::cerr << "feasiflow: error: help: no command " << topic << " ('feasiflow help' lists them)\n";
      return 2;
    }
    std::cout << (sub ? sub->help(app.get_name()) : app.help());
    return 0;
  }
  if (!word.empty()) {
    std::string nearest;
    std::size_t best = std::string::npos;
    bool known = false;
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || s->get_name() == word;
      const std::size_t d = edit_distance(word, s->get_name());
      if (d < best) best = d, nearest = s->get_name();
    }
    if (!known) {
      std::cerr << "feasiflow: error: no command " << word
                << (best <= std::max<std::size_t>(2, word.size() / 3) ? " (did you mean " + nearest + "?)" : std::string(" ('feasiflow help' lists them)"))
                << "\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    // One line, like every other bad input: CLI11's message names the option.
    std::cerr << "feasiflow: error: " << e.what() << " (--help lists the options)\n";
    return 2;
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("feasiflow"));
  spdlog::set_pattern("feasiflow: %^%l%$: %v");
  // Under mpirun the other ranks log errors only: rank 0 speaks for the launch.
  spdlog::set_level(quiet || launch_rank() > 0 ? spdlog::level::err : verbose ? spdlog::level::debug : spdlog::level::info);

  try {
    refuse_empty_and_non_finite_values(app);
    for (const std::string& assignment : raised_limits) feasiflow::common::set_limit(assignment);
    for (const Command& command : commands) {
      if (!command.app->parsed()) continue;
      const auto& split = rank_split_command_names();
      if (launch_size() > 1 && std::find(split.begin(), split.end(), command.app->get_name()) == split.end()) {
        // Every rank would do all the work and write the same files.
        throw feasiflow::common::InputError("mpirun", "", command.app->get_name() + " does not split its work across ranks: run it as one process");
      }
      return command.run();
    }
    return 1;
  } catch (const feasiflow::common::InputError& e) {
    // Under mpirun every rank meets the same bad input: rank 0 reports it.
    if (launch_rank() == 0) std::cerr << "feasiflow: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused a path (unwritable, too long, no space): the environment, not a fault.
    if (launch_rank() == 0) std::cerr << "feasiflow: error: " << (e.path1().empty() ? std::string(e.what()) : e.path1().string() + ": " + e.code().message()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "feasiflow: internal error: " << e.what() << "\n";
    return 1;
  }
}
