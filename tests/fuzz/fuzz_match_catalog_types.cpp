// Fuzzes import-scene --catalog: the input is an OBJ scene (objects or groups as parts, mm),
// imported and matched to the flat-pack catalog's types (copied into the scratch folder), as the
// command does before it writes anything.
#include "common/part_types.h"
#include "fuzz_harness.h"
#include "geometry/import_scene.h"
#include "geometry/match_catalog_types.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  static const common::PartCatalog catalog = [] {
    fuzz::copy_from_source_tree("samples/data/catalogs/flat-pack", "catalog");
    return common::read_part_catalog(fuzz::scratch_folder() / "catalog/catalog.json");
  }();
  fuzz::load_file("scene.obj", fuzz::as_text(data, size), [](const std::filesystem::path& file) {
    geometry::ImportedScene scene = geometry::import_scene(file, "fuzz");
    geometry::match_catalog_types(scene, catalog, 0.5);
  });
  return 0;
}
