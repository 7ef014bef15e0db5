// Fuzzes load_mesh, the project's own checks (PLY and OFF header counts, the GLB and OBJ repairs)
// and assimp behind them. The input is a mesh file; its extension, which picks the reader, comes
// from its first bytes as a user's file would have it: "ply" → .ply, "glTF" → .glb, an "OFF"
// keyword → .off, "solid" or any NUL byte → .stl, anything else → .obj.
#include "fuzz_harness.h"
#include "geometry/load_mesh.h"

namespace {

std::string extension_of(std::string_view bytes) {
  const auto starts = [&](std::string_view prefix) { return bytes.substr(0, prefix.size()) == prefix; };
  if (starts("ply")) return ".ply";
  if (starts("glTF")) return ".glb";
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && bytes.substr(first, bytes.find_first_of(" \t\r\n", first) - first).find("OFF") != std::string_view::npos) {
    return ".off";
  }
  if (starts("solid") || bytes.find('\0') != std::string_view::npos) return ".stl";
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  const std::string_view bytes = fuzz::as_text(data, size);
  fuzz::load_file("mesh" + extension_of(bytes), bytes, [](const std::filesystem::path& file) { geometry::load_mesh(file, 1.0); });
  return 0;
}
