#include "common/limits.h"

#include <charconv>
#include <utility>

#include "common/input_error.h"

namespace feasiflow::common {
namespace {

Limits& mutable_limits() {
  static Limits l;
  return l;
}

std::vector<std::pair<std::string, std::int64_t Limits::*>> fields() {
  return {{"mesh_file_mb", &Limits::mesh_file_mb},       {"mesh_triangles", &Limits::mesh_triangles}, {"part_surfaces", &Limits::part_surfaces},
          {"design_parts", &Limits::design_parts},       {"design_surfaces", &Limits::design_surfaces}, {"designs", &Limits::designs},
          {"flow_blocks", &Limits::flow_blocks}};
}

}  // namespace

const Limits& limits() { return mutable_limits(); }

std::vector<std::string> limit_names() {
  std::vector<std::string> names;
  for (const auto& [name, field] : fields()) names.push_back(name);
  return names;
}

void set_limit(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  const std::string name = assignment.substr(0, eq);
  for (const auto& [known, field] : fields()) {
    if (known != name) continue;
    std::int64_t value = 0;
    const char* begin = assignment.data() + (eq == std::string::npos ? assignment.size() : eq + 1);
    const char* end = assignment.data() + assignment.size();
    const auto [stop, error] = std::from_chars(begin, end, value);
    if (eq == std::string::npos || error != std::errc() || stop != end || value < 1) {
      throw InputError("--limit", name, "expected NAME=N with N a positive integer, got '" + assignment + "'");
    }
    mutable_limits().*field = value;
    return;
  }
  std::string names;
  for (const std::string& n : limit_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--limit", name, "no such limit (the limits: " + names + ")");
}

void check_limit(const std::string& name, std::int64_t value, const std::string& file, const std::string& field, const std::string& what) {
  for (const auto& [known, member] : fields()) {
    if (known != name) continue;
    const std::int64_t limit = limits().*member;
    if (value <= limit) return;
    throw InputError(file, field,
                     what + " " + std::to_string(value) + " is over the limit of " + std::to_string(limit) + " (raise it with --limit " + name +
                         "=" + std::to_string(value) + ")");
  }
  throw std::logic_error("check_limit: no limit named " + name);
}

}  // namespace feasiflow::common
