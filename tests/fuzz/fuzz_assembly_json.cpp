// Fuzzes assembly.json: the input is an assembly.json in assemblies/design/ of the scratch folder,
// beside parts/ holding the catalog's meshes, so that the sample designs' mesh paths
// (../../parts/…) resolve. read_assembly parses it; then every mesh it names inside the scratch
// folder is loaded at the file's scale, as deriving the design's geometry does. Meshes outside
// the scratch folder are not read: a mutated path must not reach /dev or the user's files.
#include "fuzz_harness.h"
#include "geometry/assembly.h"
#include "geometry/load_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  const std::filesystem::path& scratch = fuzz::scratch_folder();
  static const bool parts_copied = (fuzz::copy_from_source_tree("samples/data/parts", "parts"), true);
  (void)parts_copied;
  fuzz::load_file("assemblies/design/assembly.json", fuzz::as_text(data, size), [&](const std::filesystem::path& file) {
    const geometry::Assembly assembly = geometry::read_assembly(file.parent_path());
    for (const geometry::AssemblyPart& part : assembly.parts) {
      if (fuzz::inside(part.mesh_file, scratch)) geometry::load_mesh(part.mesh_file, assembly.mesh_scale_to_mm);
    }
  });
  return 0;
}
