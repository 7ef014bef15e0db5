// Internal to geometry/: the small file helpers that the mesh loaders and the glTF checks share.
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::geometry::internal {

// The whole file as bytes; empty when it cannot be read (the callers' own checks name the file).
std::string file_bytes(const std::filesystem::path& file);

// A file's extension in lower case (".glb").
std::string lower_case_extension(const std::filesystem::path& file);

}  // namespace feasiflow::geometry::internal
