#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <set>

#include "apps/commands.h"
#include "common/input_error.h"
#include "common/staged_folder.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::apps {

Command add_parts_command(CLI::App& app) {
  struct Options {
    std::string out, catalog = samples::shipped_catalog_names().front();
    bool update = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "parts", "Write a shipped part catalog, its meshes (OBJ, mm, frames in samples/catalog/part_catalog.h) and its catalog.json, "
               "into a new or empty folder (or one that holds an earlier such catalog and nothing else).");
  sub->add_option("--out", o->out, "folder to write the files into (created if needed)")->required();
  sub->add_option("--catalog", o->catalog, "which shipped catalog")->check(CLI::IsMember(samples::shipped_catalog_names()))->capture_default_str();
  sub->add_flag("--update", o->update, "rewrite the catalog's files in a folder that holds its catalog.json among other files (a sample folder)");
  return {sub, [o] {
            const std::filesystem::path target(o->out);
            if (o->update) {
              if (!std::filesystem::exists(target / "catalog.json")) {
                throw common::InputError(o->out, "--update", "holds no catalog.json to update");
              }
              for (const auto& file : samples::write_shipped_catalog(o->catalog, target)) spdlog::info("wrote {}", file.string());
              return 0;
            }
            // Written whole, then put in place: an earlier catalog folder is replaced only when it
            // holds nothing but the files written now.
            common::StagedFolder staged(target, "catalog.json", "--out", "feasiflow parts catalog");
            std::set<std::string> names;
            for (const auto& file : samples::write_shipped_catalog(o->catalog, staged.path())) names.insert(file.filename().string());
            if (std::filesystem::exists(target)) {
              for (const auto& entry : std::filesystem::directory_iterator(target)) {
                if (!names.count(entry.path().filename().string())) {
                  throw common::InputError(o->out, "--out", "holds " + entry.path().filename().string() +
                                                                ", which is no file of the catalog: give a new or empty folder (or --update)");
                }
              }
            }
            staged.commit();
            for (const std::string& name : names) spdlog::info("wrote {}", (target / name).string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
