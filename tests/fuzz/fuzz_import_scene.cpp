// Fuzzes import_scene on a multi-body scene file. Its extension, which picks assimp's reader,
// comes from the input's first bytes: "glTF" → .glb, "{" → .gltf, "PK" (a zip) → .3mf, "<" (XML)
// → .dae, "Kaydara FBX" or "; FBX" → .fbx, anything else → .obj (objects and groups as parts).
#include "fuzz_harness.h"
#include "geometry/import_scene.h"

namespace {

std::string extension_of(std::string_view bytes) {
  const auto starts = [&](std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; };
  if (starts("glTF")) return ".glb";
  if (starts("{")) return ".gltf";
  if (starts("PK")) return ".3mf";
  if (starts("<")) return ".dae";
  if (starts("Kaydara FBX") || starts("; FBX")) return ".fbx";
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  const std::string_view bytes = fuzz::as_text(data, size);
  fuzz::load_file("scene" + extension_of(bytes), bytes, [](const std::filesystem::path& file) { geometry::import_scene(file, "fuzz"); });
  return 0;
}
