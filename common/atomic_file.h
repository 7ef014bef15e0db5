// write_file_atomically: every file feasiflow writes appears whole or not at all.
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::common {

// Writes text to file: to a temporary name beside it, then renamed over it, so that a reader (or
// an interrupted run) never sees a half-written file. Throws std::runtime_error when it cannot.
void write_file_atomically(const std::filesystem::path& file, const std::string& text);

}  // namespace feasiflow::common
