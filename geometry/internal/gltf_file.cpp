#include "geometry/internal/gltf_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "geometry/internal/file_bytes.h"

namespace feasiflow::geometry::internal {

namespace {

std::uint32_t little_endian_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

void put_little_endian_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

[[noreturn]] void refuse(const std::filesystem::path& file, const std::string& field, const std::string& what) {
  throw common::InputError(file.string(), field, "cannot read mesh: " + what);
}

// A non-negative integer member of an object, or fallback when it is absent or of another type
// (assimp refuses those itself).
std::uint64_t count_of(const nlohmann::json& object, const char* key, std::uint64_t fallback) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_unsigned()) return fallback;
  return it->get<std::uint64_t>();
}

std::uint64_t component_bytes(std::uint64_t component_type) {
  switch (component_type) {
    case 5120: case 5121: return 1;  // (unsigned) byte
    case 5122: case 5123: return 2;  // (unsigned) short
    case 5125: case 5126: return 4;  // unsigned int, float
    default: return 0;
  }
}

std::uint64_t components(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

// The buffers, views and accessors of the document: each view inside its buffer, each accessor's
// last element inside its view. bin_length: the GLB's BIN chunk, for the buffer without a uri.
void check_document(const std::filesystem::path& file, const nlohmann::json& doc, std::optional<std::uint64_t> bin_length) {
  if (!doc.is_object()) return;
  std::vector<std::uint64_t> buffer_lengths;
  if (const auto buffers = doc.find("buffers"); buffers != doc.end() && buffers->is_array()) {
    for (std::size_t b = 0; b < buffers->size(); ++b) {
      const nlohmann::json& buffer = (*buffers)[b];
      const std::uint64_t length = buffer.is_object() ? count_of(buffer, "byteLength", 0) : 0;
      const std::string field = "buffers[" + std::to_string(b) + "].byteLength";
      const auto uri = buffer.is_object() ? buffer.find("uri") : buffer.end();
      if (buffer.is_object() && uri == buffer.end() && bin_length && length > *bin_length) {
        refuse(file, field, std::to_string(length) + " bytes, the BIN chunk holds " + std::to_string(*bin_length));
      }
      if (buffer.is_object() && uri != buffer.end() && uri->is_string() && uri->get<std::string>().rfind("data:", 0) != 0) {
        std::error_code ec;
        const auto path = file.parent_path() / uri->get<std::string>();
        const auto size = std::filesystem::file_size(path, ec);
        if (!ec && length > size) refuse(file, field, std::to_string(length) + " bytes, " + path.filename().string() + " holds " + std::to_string(size));
      }
      buffer_lengths.push_back(length);
    }
  }
  std::vector<std::uint64_t> view_lengths;
  if (const auto views = doc.find("bufferViews"); views != doc.end() && views->is_array()) {
    for (std::size_t v = 0; v < views->size(); ++v) {
      const nlohmann::json& view = (*views)[v];
      if (!view.is_object()) {
        view_lengths.push_back(0);
        continue;
      }
      const std::uint64_t buffer = count_of(view, "buffer", buffer_lengths.size()), offset = count_of(view, "byteOffset", 0),
                          length = count_of(view, "byteLength", 0);
      if (buffer < buffer_lengths.size() && (offset > buffer_lengths[buffer] || length > buffer_lengths[buffer] - offset)) {
        refuse(file, "bufferViews[" + std::to_string(v) + "]",
               "bytes " + std::to_string(offset) + " + " + std::to_string(length) + " of a buffer of " + std::to_string(buffer_lengths[buffer]));
      }
      view_lengths.push_back(length);
    }
  }
  const auto accessors = doc.find("accessors");
  if (accessors == doc.end() || !accessors->is_array()) return;
  const auto views = doc.find("bufferViews");
  for (std::size_t a = 0; a < accessors->size(); ++a) {
    const nlohmann::json& accessor = (*accessors)[a];
    if (!accessor.is_object()) continue;
    const std::uint64_t view = count_of(accessor, "bufferView", view_lengths.size()), count = count_of(accessor, "count", 0),
                        offset = count_of(accessor, "byteOffset", 0);
    const auto type = accessor.find("type");
    const std::uint64_t element = component_bytes(count_of(accessor, "componentType", 0)) *
                                  (type != accessor.end() && type->is_string() ? components(type->get<std::string>()) : 0);
    if (view >= view_lengths.size() || count == 0 || element == 0) continue;
    const std::uint64_t stride = std::max<std::uint64_t>(element, count_of((*views)[view], "byteStride", element));
    // In doubles: count and stride come from the file and their product may pass 2^64.
    const double end = static_cast<double>(offset) + static_cast<double>(stride) * static_cast<double>(count - 1) + static_cast<double>(element);
    if (end > static_cast<double>(view_lengths[view])) {
      refuse(file, "accessors[" + std::to_string(a) + "]",
             std::to_string(count) + " elements from byte " + std::to_string(offset) + " need " + std::to_string(static_cast<std::uint64_t>(end)) +
                 " bytes of a buffer view of " + std::to_string(view_lengths[view]));
    }
  }
}

}  // namespace

void check_gltf_extents(const std::filesystem::path& file) {
  std::array<char, 4> magic{};
  std::ifstream(file, std::ios::binary).read(magic.data(), magic.size());
  if (std::string(magic.data(), magic.size()) != "glTF") {
    if (lower_case_extension(file) != ".gltf") return;
    const nlohmann::json doc = nlohmann::json::parse(file_bytes(file), nullptr, false);
    if (!doc.is_discarded()) check_document(file, doc, std::nullopt);
    return;
  }
  const std::string bytes = file_bytes(file);
  if (bytes.size() < 12) refuse(file, "header", "a GLB header has 12 bytes, the file " + std::to_string(bytes.size()));
  if (little_endian_u32(bytes, 4) != 2) return;  // not glTF 2's container (a binary STL's free header may start so)
  const std::uint32_t length = little_endian_u32(bytes, 8);
  if (length > bytes.size()) refuse(file, "header", "the GLB header claims " + std::to_string(length) + " bytes, the file holds " + std::to_string(bytes.size()));
  // Assimp reads the first chunk whatever the header's length says.
  if (length < 20) refuse(file, "header", "the GLB header claims " + std::to_string(length) + " bytes: no room for its JSON chunk");
  std::optional<nlohmann::json> doc;
  std::optional<std::uint64_t> bin_length;
  for (std::size_t at = 12; at < length;) {
    if (at + 8 > length) refuse(file, "chunk at byte " + std::to_string(at), "a chunk header has 8 bytes, " + std::to_string(length - at) + " are left");
    const std::uint64_t chunk = little_endian_u32(bytes, at);
    if (at + 8 + chunk > length) {
      refuse(file, "chunk at byte " + std::to_string(at), "the chunk claims " + std::to_string(chunk) + " bytes, " + std::to_string(length - at - 8) + " are left");
    }
    const std::string type = bytes.substr(at + 4, 4);
    if (at == 12 && type == "JSON") {
      nlohmann::json parsed = nlohmann::json::parse(bytes.substr(at + 8, static_cast<std::size_t>(chunk)), nullptr, false);
      if (!parsed.is_discarded()) doc = std::move(parsed);
    } else if (at > 12 && !bin_length && type == std::string("BIN\0", 4)) {
      bin_length = chunk;
    }
    at += 8 + static_cast<std::size_t>(chunk);
  }
  if (doc) check_document(file, *doc, bin_length ? bin_length : std::optional<std::uint64_t>(0));
}

std::optional<std::string> glb_with_padded_json(std::string bytes) {
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return std::nullopt;
  const std::uint32_t json_length = little_endian_u32(bytes, 12);
  if (json_length % 4 == 0 || 20 + static_cast<std::size_t>(json_length) > bytes.size()) return std::nullopt;
  const std::uint32_t padding = 4 - json_length % 4;
  bytes.insert(20 + json_length, padding, ' ');
  put_little_endian_u32(bytes, 12, json_length + padding);
  put_little_endian_u32(bytes, 8, static_cast<std::uint32_t>(bytes.size()));
  return bytes;
}

}  // namespace feasiflow::geometry::internal
