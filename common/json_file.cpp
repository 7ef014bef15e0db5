#include "common/json_file.h"

#include <fstream>

#include "common/input_error.h"

namespace feasiflow::common {

nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // syntax errors and numbers out of range
    throw InputError(file.string(), "", std::string("invalid JSON: ") + e.what());
  }
}

nlohmann::json read_versioned_json_file(const std::filesystem::path& file, const std::string& what, const std::string& format,
                                        int version) {
  nlohmann::json doc = read_json_file(file, what);
  // Compared as JSON values, so that a format or version of another type is refused by name
  // instead of escaping as a JSON type error.
  if (!doc.is_object() || doc.value("format", nlohmann::json()) != format) {
    throw InputError(file.string(), "format", "expected \"" + format + "\" (is this " + what + "?)");
  }
  if (doc.value("format_version", nlohmann::json()) != version) {
    throw InputError(file.string(), "format_version", "unsupported version (this build reads " + std::to_string(version) + ")");
  }
  return doc;
}

}  // namespace feasiflow::common
