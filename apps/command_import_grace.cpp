#include <spdlog/spdlog.h>

#include <memory>

#include "apps/commands.h"
#include "apps/progress.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "samples/catalog/part_catalog.h"
#include "samples/dataset/grace_import.h"

namespace feasiflow::apps {

Command add_import_grace_command(CLI::App& app) {
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "import-grace",
      "Import the paper's raw data (assembly.spec, distances.csv, solutions.csv per assembly) as "
      "assembly.json folders with catalog meshes; solutions become the label.");
  sub->add_option("dir", *in, "one raw assembly folder, or a folder of them")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", *out, "output folder: <out>/<assembly>/assembly.json and <out>/parts/")->required();
  return {sub, [in, out] {
            std::vector<std::filesystem::path> folders;
            if (std::filesystem::exists(std::filesystem::path(*in) / "assembly.spec")) {
              folders.push_back(*in);
            } else {
              for (const auto& entry : std::filesystem::directory_iterator(*in)) {
                if (entry.is_directory() && std::filesystem::exists(entry.path() / "assembly.spec")) {
                  folders.push_back(entry.path());
                }
              }
              std::sort(folders.begin(), folders.end());
            }
            if (folders.empty()) throw common::InputError(*in, "", "no assembly.spec found");

            // Everything is read and validated before anything is written.
            std::vector<geometry::Assembly> assemblies;
            {
              Progress progress("reading", folders.size());
              for (const auto& folder : folders) {
                assemblies.push_back(samples::import_grace_assembly(folder, "../parts"));
                progress.step();
              }
            }
            const std::filesystem::path root(*out);
            samples::write_part_catalog(root / "parts");
            Progress progress("writing", assemblies.size());
            for (const geometry::Assembly& assembly : assemblies) {
              std::filesystem::create_directories(root / assembly.name);
              common::write_file_atomically(root / assembly.name / "assembly.json",
                                              geometry::assembly_to_json(assembly).dump(2) + "\n");
              progress.step();
            }
            spdlog::info("imported {} assemblies into {}", assemblies.size(), root.string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
