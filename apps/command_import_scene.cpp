#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <set>

#include "apps/commands.h"
#include "apps/number_checks.h"
#include "common/input_error.h"
#include "common/part_types.h"
#include "common/readable_number.h"
#include "geometry/import_scene.h"
#include "geometry/match_catalog_types.h"

namespace feasiflow::apps {

namespace {

struct ImportSceneOptions {
  std::string input;
  std::string out;
  std::string name;
  std::string units = "auto";
  std::string up = "z";
  std::string catalog;
  double match_tolerance_mm = 0.5;
};

// One line per part that matched no catalog type, saying how near it came.
void warn_unmatched(const std::vector<geometry::CatalogTypeMatch>& matches, double tolerance_mm) {
  for (const geometry::CatalogTypeMatch& m : matches) {
    if (!m.type.empty()) continue;
    if (m.mirror_image) {
      spdlog::warn("part {} matches no catalog type: it is the mirror image of '{}'", m.part_id, m.nearest_type);
    } else if (!m.nearest_type.empty()) {
      spdlog::warn("part {} matches no catalog type: the nearest, '{}', is {} mm off (tolerance {} mm)", m.part_id, m.nearest_type,
                   common::readable_number(m.deviation_mm), common::readable_number(tolerance_mm));
    } else {
      spdlog::warn("part {} matches no catalog type: none has its size", m.part_id);
    }
  }
}

// The file's length unit in mm; "auto" is metres for glTF (its specification's unit) and folders
// of glTF files only, else mm.
double scale_to_mm(const std::string& units, const std::filesystem::path& input) {
  if (units == "auto") return geometry::holds_only_gltf(input) ? 1000.0 : 1.0;
  static const std::map<std::string, double> mm_per_unit{{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}, {"in", 25.4}};
  return mm_per_unit.at(units);
}

}  // namespace

Command add_import_scene_command(CLI::App& app) {
  auto o = std::make_shared<ImportSceneOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-scene",
      "Import a CAD export as an assembly: a multi-body scene file (glTF/GLB, OBJ with objects or groups, 3MF, COLLADA, "
      "FBX) becomes one part per mesh node, posed by the node's world transform; a folder of meshes placed in one world "
      "frame becomes one part per file with the identity pose. Writes <out>/assembly.json and <out>/meshes/. With --catalog, "
      "each part whose mesh is a catalog type's mesh moved rigidly gets that type (and the type's mesh), so that a model "
      "trained on the catalog scores the design.");
  sub->add_option("input", o->input, "scene file, or folder of mesh files")->required()->check(CLI::ExistingPath);
  sub->add_option("--out", o->out, "new (or empty) folder for assembly.json and meshes/")->required();
  sub->add_option("--name", o->name, "the assembly's name (default: the input's file or folder name)");
  sub->add_option("--units", o->units, "the file's length unit: auto (m for glTF, else mm), mm, cm, m or in")
      ->check(CLI::IsMember({"auto", "mm", "cm", "m", "in"}))
      ->capture_default_str();
  sub->add_option("--up", o->up, "the file's axis that points up (turned to +z)")->check(CLI::IsMember({"x", "y", "z"}))->capture_default_str();
  sub->add_option("--catalog", o->catalog, "catalog.json whose types the parts are matched to (up to a rigid motion)")->check(CLI::ExistingFile);
  sub->add_option("--match-tolerance-mm", o->match_tolerance_mm,
                  "with --catalog: the largest distance (mm) between a part's surface and the type's, fitted, counted as the same mesh")
      ->check(positive_real())
      ->capture_default_str();
  return {sub, [o] {
            const std::filesystem::path input(o->input), out(o->out);
            std::error_code ec;
            if (std::filesystem::exists(out, ec) && (!std::filesystem::is_directory(out, ec) || !std::filesystem::is_empty(out, ec))) {
              throw common::InputError(out.string(), "--out", "must be a new or empty folder");
            }
            geometry::SceneImportOptions options;
            options.scale_to_mm = scale_to_mm(o->units, input);
            options.up = o->up == "x" ? geometry::UpAxis::x : o->up == "y" ? geometry::UpAxis::y : geometry::UpAxis::z;
            const std::string name = !o->name.empty() ? o->name : input.filename().empty() ? input.parent_path().filename().string() : input.stem().string();
            // Everything is read before anything is written.
            geometry::ImportedScene scene = geometry::import_scene(input, name, options);
            if (!o->catalog.empty()) {
              const common::PartCatalog catalog = common::read_part_catalog(o->catalog);
              const std::vector<geometry::CatalogTypeMatch> matches = geometry::match_catalog_types(scene, catalog, o->match_tolerance_mm);
              std::size_t typed = 0;
              for (const auto& m : matches) typed += m.type.empty() ? 0 : 1;
              warn_unmatched(matches, o->match_tolerance_mm);
              spdlog::info("{} of {} parts matched a type of catalog {}", typed, matches.size(), catalog.name);
            }
            geometry::write_imported_scene(scene, out);
            std::size_t triangles = 0;
            for (std::size_t i = 0; i < scene.assembly.parts.size(); ++i) {
              const auto& mesh = scene.meshes[static_cast<std::size_t>(scene.mesh_of_part[i])];
              triangles += static_cast<std::size_t>(mesh.faces.rows());
              spdlog::debug("part {}: {} triangles, mesh {}", scene.assembly.parts[i].id, mesh.faces.rows(), scene.assembly.parts[i].mesh_ref);
            }
            const std::set<int> meshes(scene.mesh_of_part.begin(), scene.mesh_of_part.end());
            spdlog::info("imported {}: {} parts, {} triangles, {} distinct meshes into {}", name, scene.assembly.parts.size(), triangles,
                         meshes.size(), (out / "assembly.json").string());
            return 0;
          }};
}

}  // namespace feasiflow::apps
