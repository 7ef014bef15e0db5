#include "common/json_file.h"

#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace feasiflow::common {

nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& what) {
  std::ifstream in(file);
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(file.string(), "", "is a folder, not " + what);
  if (!in) throw InputError(file.string(), "", "cannot open " + what);
  // A key given twice in one object is refused: the parser would keep the last silently, and a
  // hand-edited file would mean something other than what one of its lines says.
  std::vector<std::set<std::string>> keys;
  std::vector<std::string> path;
  const nlohmann::json::parser_callback_t refuse_duplicates = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    switch (event) {
      case nlohmann::json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case nlohmann::json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!keys.back().insert(key).second) {
          std::string field;  // the keys of the objects around this one
          for (std::size_t depth = 0; depth + 1 < keys.size() && depth < path.size(); ++depth) field += path[depth] + ".";
          throw InputError(file.string(), field + key, "given twice in one object");
        }
        path.resize(keys.size() - 1);
        path.push_back(key);
        break;
      }
      case nlohmann::json::parse_event_t::object_end:
        keys.pop_back();
        path.resize(keys.size());
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(in, refuse_duplicates);
  } catch (const nlohmann::json::exception& e) {  // syntax errors and numbers out of range
    // The library's words without its exception id: "[json.exception.parse_error.101] parse error
    // at line 2, column 1: …" becomes "invalid JSON at line 2, column 1: …".
    std::string reason = e.what();
    if (const auto id_end = reason.find("] "); reason.rfind("[json.exception.", 0) == 0 && id_end != std::string::npos) {
      reason = reason.substr(id_end + 2);
    }
    const std::string parse_error = "parse error at ";
    if (reason.rfind(parse_error, 0) == 0) throw InputError(file.string(), "", "invalid JSON at " + reason.substr(parse_error.size()));
    throw InputError(file.string(), "", "invalid JSON: " + reason);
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
