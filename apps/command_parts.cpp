#include <spdlog/spdlog.h>

#include <memory>

#include "apps/commands.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::apps {

Command add_parts_command(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  auto catalog = std::make_shared<std::string>(samples::shipped_catalog_names().front());
  CLI::App* sub = app.add_subcommand(
      "parts", "Write a shipped part catalog, its meshes (OBJ, mm, frames in samples/catalog/part_catalog.h) and its catalog.json, "
               "into a folder.");
  sub->add_option("--out", *out, "folder to write the files into (created if needed)")->required();
  sub->add_option("--catalog", *catalog, "which shipped catalog")->check(CLI::IsMember(samples::shipped_catalog_names()))->capture_default_str();
  return {sub, [out, catalog] {
            for (const auto& file : samples::write_shipped_catalog(*catalog, *out)) spdlog::info("wrote {}", file.string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
