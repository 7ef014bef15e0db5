#include "common/file_checksum.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>

#include "common/fnv1a.h"
#include "common/input_error.h"

namespace feasiflow::common {

std::string file_checksum(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot read the file");
  std::uint64_t hash = kFnv1aOffsetBasis;
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    for (std::streamsize i = 0; i < in.gcount(); ++i) hash = fnv1a_step(hash, static_cast<unsigned char>(buffer[static_cast<std::size_t>(i)]));
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return std::string("fnv1a64:") + hex;
}

}  // namespace feasiflow::common
