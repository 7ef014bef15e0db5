// Reading JSON files with errors that name the file: every feasiflow document (assembly.json,
// robot configs, model files, dataset.json) goes through here.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace feasiflow::common {

// Parses file; throws InputError(file, "", "cannot open <what>" or "invalid JSON: …").
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what);

// read_json_file, then checks the document's "format" (== format) and "format_version"
// (== version); throws InputError naming the field otherwise.
nlohmann::json read_versioned_json_file(const std::filesystem::path& file, const std::string& what, const std::string& format,
                                        int version);

}  // namespace feasiflow::common
