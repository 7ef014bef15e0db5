// A glTF 2 file before assimp reads it. Checks: assimp trusts the sizes the file states — it
// allocates a chunk's claimed length before reading it and copies an accessor's data without
// checking that it lies inside its buffer view and buffer. Checked: any file that starts with the
// GLB magic "glTF" (version 2), whatever its name, and any .gltf file. And a repair of what
// exporters in the wild write and assimp refuses.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace feasiflow::geometry::internal {

// Throws common::InputError naming the file and the chunk, buffer, buffer view or accessor (by
// index) whose stated extent does not fit: a GLB header or chunk longer than the file, a buffer
// view outside its buffer, an accessor outside its buffer view, the GLB's binary buffer longer
// than its BIN chunk or an external buffer longer than its file. Returns for any other file, and
// for a .gltf whose JSON it cannot parse (assimp refuses that itself).
void check_gltf_extents(const std::filesystem::path& file);

// A GLB whose JSON chunk is not padded to 4 bytes (trimesh writes such files) padded with spaces,
// as the glTF specification asks; nothing for any other bytes.
std::optional<std::string> glb_with_padded_json(std::string bytes);

}  // namespace feasiflow::geometry::internal
