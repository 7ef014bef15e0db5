// file_checksum: a fingerprint of a file's bytes, so that a folder can record what it holds and a
// reader can tell when a file changed or was damaged since (flipped bytes in model weights would
// otherwise load silently). Not a cryptographic hash: it detects accidents, not attacks.
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::common {

// "fnv1a64:" and the 64-bit FNV-1a hash of the file's bytes in 16 hex digits. Throws
// InputError naming the file when it cannot be read.
std::string file_checksum(const std::filesystem::path& file);

}  // namespace feasiflow::common
