// Fuzzes catalog.json: the input is a catalog file in catalog/ of the scratch folder, beside the
// flat-pack catalog's meshes. read_part_catalog parses it; when every mesh it names lies inside the
// scratch folder (a mutated path must not reach the user's files), the generator reads their
// shapes and composes a 3-part design of them, as generate --catalog does.
#include "common/part_types.h"
#include "fuzz_harness.h"
#include "samples/generator/catalog_generator.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  const std::filesystem::path& scratch = fuzz::scratch_folder();
  static const bool meshes_copied = (fuzz::copy_from_source_tree("samples/data/catalogs/flat-pack", "catalog"), true);
  (void)meshes_copied;
  fuzz::load_file("catalog/catalog.json", fuzz::as_text(data, size), [&](const std::filesystem::path& file) {
    const common::PartCatalog catalog = common::read_part_catalog(file);
    for (const common::PartType& t : catalog.types) {
      if (!fuzz::inside(catalog.mesh_file(t), scratch)) return;
    }
    const auto shapes = samples::catalog_part_shapes(catalog);
    samples::generate_catalog_assembly(shapes, catalog.grid_mm, 3, 1, "fuzzed", "../parts");
  });
  return 0;
}
