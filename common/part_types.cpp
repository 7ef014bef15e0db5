#include "common/part_types.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <system_error>

#include "common/input_error.h"
#include "common/json_file.h"

namespace feasiflow::common {

namespace {

constexpr const char* kFormat = "feasiflow-catalog";
constexpr int kFormatVersion = 1;
constexpr std::size_t kMaxTypes = 64;  // the encoder's one-hot grows with it

bool valid_type_name(const std::string& name) {
  return !name.empty() && name.size() <= 64 &&
         std::all_of(name.begin(), name.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

}  // namespace

std::string to_string(PartRole role) {
  switch (role) {
    case PartRole::member: return "member";
    case PartRole::connector: return "connector";
    case PartRole::fastener: return "fastener";
    case PartRole::base: return "base";
  }
  return "member";
}

std::optional<PartRole> part_role_from_string(const std::string& name) {
  for (PartRole r : {PartRole::member, PartRole::connector, PartRole::fastener, PartRole::base}) {
    if (to_string(r) == name) return r;
  }
  return std::nullopt;
}

std::vector<std::string> PartCatalog::type_names() const {
  std::vector<std::string> names;
  for (const PartType& t : types) names.push_back(t.name);
  return names;
}

const PartType* PartCatalog::find(const std::string& name) const {
  const auto it = std::find_if(types.begin(), types.end(), [&](const PartType& t) { return t.name == name; });
  return it == types.end() ? nullptr : &*it;
}

std::optional<int> PartCatalog::type_id(const std::string& name) const {
  const PartType* t = find(name);
  if (t == nullptr) return std::nullopt;
  return static_cast<int>(t - types.data());
}

std::vector<std::string> PartCatalog::names_with_role(PartRole role) const {
  std::vector<std::string> names;
  for (const PartType& t : types) {
    if (t.role == role) names.push_back(t.name);
  }
  return names;
}

std::vector<std::string> PartCatalog::fastening_names() const {
  std::vector<std::string> names;
  for (const PartType& t : types) {
    if (fastens(t.role)) names.push_back(t.name);
  }
  return names;
}

std::filesystem::path PartCatalog::mesh_file(const PartType& type) const { return folder / type.mesh; }

const PartCatalog& builtin_part_catalog() {
  static const PartCatalog catalog{
      "aluminium-profiles",
      {
          {part_type::profile_200, PartRole::member, "profile_200.obj", 0, "item_profile_200", 4},
          {part_type::profile_300, PartRole::member, "profile_300.obj", 2, "item_profile_300", 4},
          {part_type::angle_bracket, PartRole::connector, "angle_bracket.obj", 1, "item_angle_bracket", 2},
      },
      {},
      20.0};
  return catalog;
}

nlohmann::json part_catalog_to_json(const PartCatalog& catalog) {
  nlohmann::json types = nlohmann::json::array();
  for (const PartType& t : catalog.types) {
    nlohmann::json j = {{"name", t.name}, {"role", to_string(t.role)}, {"mesh", t.mesh}, {"colour", t.colour}};
    if (!t.grace_name.empty()) {
      j["grace_name"] = t.grace_name;
      j["grace_surface_count"] = t.grace_surface_count;
    }
    types.push_back(j);
  }
  nlohmann::json doc = {{"format", kFormat}, {"format_version", kFormatVersion}, {"name", catalog.name}, {"grid_mm", catalog.grid_mm}, {"types", types}};
  if (catalog.units != "mm") doc["units"] = catalog.units;  // catalogs in mm read as before
  return doc;
}

PartCatalog part_catalog_from_json(const nlohmann::json& doc, const std::string& file, const std::filesystem::path& folder) {
  if (!doc.is_object() || doc.value("format", std::string()) != kFormat) {
    throw InputError(file, "format", std::string("expected \"") + kFormat + "\"");
  }
  if (!doc.contains("format_version") || doc["format_version"] != kFormatVersion) {
    throw InputError(file, "format_version", "expected " + std::to_string(kFormatVersion));
  }
  PartCatalog c;
  c.folder = folder;
  if (!doc.contains("name") || !doc["name"].is_string() || doc["name"].get<std::string>().empty()) {
    throw InputError(file, "name", "must be a non-empty string");
  }
  c.name = doc["name"].get<std::string>();
  if (doc.contains("grid_mm")) {
    if (!doc["grid_mm"].is_number() || !std::isfinite(doc["grid_mm"].get<double>()) || doc["grid_mm"].get<double>() < 0.1 ||
        doc["grid_mm"].get<double>() > 1000.0) {
      throw InputError(file, "grid_mm", "must be a number in [0.1, 1000]");
    }
    c.grid_mm = doc["grid_mm"].get<double>();
  }
  if (doc.contains("units")) {
    const nlohmann::json& units = doc["units"];
    const std::string u = units.is_string() ? units.get<std::string>() : "";
    if (u == "mm") c.mesh_scale_to_mm = 1.0;
    else if (u == "cm") c.mesh_scale_to_mm = 10.0;
    else if (u == "m") c.mesh_scale_to_mm = 1000.0;
    else throw InputError(file, "units", "expected \"mm\", \"cm\" or \"m\" (the unit of its meshes' coordinates)");
    c.units = u;
  }
  if (!doc.contains("types") || !doc["types"].is_array() || doc["types"].empty() || doc["types"].size() > kMaxTypes) {
    throw InputError(file, "types", "must be a list of 1 to " + std::to_string(kMaxTypes) + " part types");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < doc["types"].size(); ++i) {
    const nlohmann::json& j = doc["types"][i];
    const std::string at = "types[" + std::to_string(i) + "]";
    if (!j.is_object()) throw InputError(file, at, "must be an object");
    PartType t;
    if (!j.contains("name") || !j["name"].is_string() || !valid_type_name(j["name"].get<std::string>())) {
      throw InputError(file, at + ".name", "must be 1 to 64 characters of a-z, 0-9 and _");
    }
    t.name = j["name"].get<std::string>();
    if (!seen.insert(t.name).second) throw InputError(file, at + ".name", "type " + t.name + " is given twice");
    const std::optional<PartRole> role = j.contains("role") && j["role"].is_string() ? part_role_from_string(j["role"].get<std::string>()) : std::nullopt;
    if (!role) throw InputError(file, at + ".role", "must be one of member, connector, fastener, base");
    t.role = *role;
    if (!j.contains("mesh") || !j["mesh"].is_string() || j["mesh"].get<std::string>().empty()) {
      throw InputError(file, at + ".mesh", "must name the type's mesh file");
    }
    t.mesh = j["mesh"].get<std::string>();
    std::error_code error;  // a name the file system refuses (too long, say) is no file either
    if (!folder.empty() && !std::filesystem::is_regular_file(folder / t.mesh, error)) {
      throw InputError(file, at + ".mesh", "no such file: " + (folder / t.mesh).string());
    }
    if (j.contains("colour")) {
      if (!j["colour"].is_number_integer() || j["colour"].get<long long>() < 0 || j["colour"].get<long long>() > 7) {
        throw InputError(file, at + ".colour", "must be a palette index in [0, 7]");
      }
      t.colour = j["colour"].get<int>();
    }
    if (j.contains("grace_name")) {
      if (!j["grace_name"].is_string()) throw InputError(file, at + ".grace_name", "must be a string");
      t.grace_name = j["grace_name"].get<std::string>();
      if (!j.contains("grace_surface_count") || !j["grace_surface_count"].is_number_integer() ||
          j["grace_surface_count"].get<long long>() < 1 || j["grace_surface_count"].get<long long>() > 1000) {
        throw InputError(file, at + ".grace_surface_count", "must be an integer in [1, 1000] beside grace_name");
      }
      t.grace_surface_count = j["grace_surface_count"].get<int>();
    }
    c.types.push_back(t);
  }
  return c;
}

PartCatalog read_part_catalog(const std::filesystem::path& file) {
  const nlohmann::json doc = read_json_file(file, "a part catalog");
  return part_catalog_from_json(doc, file.string(), file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

const PartType* part_type_of_grace_name(const std::string& grace_name) {
  const auto& types = builtin_part_catalog().types;
  const auto it = std::find_if(types.begin(), types.end(), [&](const PartType& t) { return t.grace_name == grace_name; });
  return it == types.end() ? nullptr : &*it;
}

}  // namespace feasiflow::common
