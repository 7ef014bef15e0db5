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
  if (!doc.is_object() || doc.value("format", "") != format) {
    throw InputError(file.string(), "format", "expected \"" + format + "\" (is this " + what + "?)");
  }
  if (doc.value("format_version", 0) != version) {
    throw InputError(file.string(), "format_version", "unsupported version (this build reads " + std::to_string(version) + ")");
  }
  return doc;
}

}  // namespace feasiflow::common
