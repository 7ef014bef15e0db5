#include <spdlog/spdlog.h>

#include <memory>

#include "apps/commands.h"
#include "samples/catalog/part_catalog.h"

namespace feasiflow::apps {

Command add_parts_command(CLI::App& app) {
  auto out = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "parts", "Write the part catalog's meshes (profile_200.obj, profile_300.obj, "
               "angle_bracket.obj; mm, frames in samples/catalog/part_catalog.h) into a folder.");
  sub->add_option("--out", *out, "folder to write the OBJ files into (created if needed)")->required();
  return {sub, [out] {
            for (const auto& file : samples::write_part_catalog(*out)) spdlog::info("wrote {}", file.string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
