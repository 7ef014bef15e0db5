#include "geometry/assembly.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "common/input_error.h"
#include "common/json_file.h"
#include "common/limits.h"

namespace feasiflow::geometry {

using common::InputError;

namespace {

using nlohmann::json;

constexpr double kRigidTolerance = 1e-4;

void check_keys(const json& object, const std::set<std::string>& allowed, const std::string& file,
                const std::string& where) {
  for (const auto& [key, value] : object.items()) {
    if (allowed.count(key) == 0) throw InputError(file, where + key, "unknown field");
  }
}

const json& require(const json& object, const std::string& key, json::value_t type,
                    const std::string& file, const std::string& where) {
  if (!object.contains(key)) throw InputError(file, where + key, "missing");
  const json& value = object.at(key);
  const bool ok = value.type() == type ||
                  (type == json::value_t::number_float && value.is_number());
  if (!ok) throw InputError(file, where + key, std::string("expected ") + json(type).type_name() +
                                                   ", got " + value.type_name());
  return value;
}

Eigen::Isometry3d parse_pose(const json& value, const std::string& file, const std::string& field) {
  if (!value.is_array() || value.size() != 4) throw InputError(file, field, "expected a 4x4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    if (!value[r].is_array() || value[r].size() != 4) {
      throw InputError(file, field, "expected a 4x4 array");
    }
    for (int c = 0; c < 4; ++c) {
      const json& x = value[r][c];
      if (!x.is_number()) throw InputError(file, field, "entries must be numbers");
      m(r, c) = x.get<double>();
    }
  }
  return rigid_transform_from_matrix(m, file, field);
}

}  // namespace

Eigen::Isometry3d rigid_transform_from_matrix(const Eigen::Matrix4d& m, const std::string& file,
                                              const std::string& field) {
  if (!m.allFinite()) throw InputError(file, field, "entry is NaN or Inf");
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  const double orthonormality = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity())
                                    .cwiseAbs().maxCoeff();
  if (orthonormality > kRigidTolerance || std::abs(rotation.determinant() - 1.0) > kRigidTolerance ||
      (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kRigidTolerance) {
    throw InputError(file, field, "not a rigid transform (rotation must be orthonormal with det +1, "
                                  "last row 0 0 0 1)");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

namespace {

std::vector<std::string> parse_sequence(const json& value, const std::set<std::string>& ids,
                                        const std::string& file, const std::string& field) {
  if (!value.is_array()) throw InputError(file, field, "expected an array of part ids");
  std::vector<std::string> sequence;
  std::set<std::string> seen;
  for (const json& id : value) {
    if (!id.is_string()) throw InputError(file, field, "part ids must be strings");
    const std::string s = id.get<std::string>();
    if (ids.count(s) == 0) throw InputError(file, field, "unknown part '" + s + "'");
    if (!seen.insert(s).second) throw InputError(file, field, "part '" + s + "' appears twice");
    sequence.push_back(s);
  }
  return sequence;
}

// A design's name and its part ids name files, report sections and graph nodes: never empty, and
// no path separator or control character (a NUL ends the name for every C library below).
void check_name(const std::string& value, const std::string& file, const std::string& field, const std::string& what) {
  if (value.empty()) throw InputError(file, field, what + " is empty");
  for (const unsigned char c : value) {
    if (c < 0x20 || c == 0x7f || c == '/' || c == '\\') {
      throw InputError(file, field, what + " holds '/', '\\' or a control character: use letters, digits, '-', '_', '.'");
    }
  }
}

}  // namespace

Assembly parse_assembly(const json& doc, const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!doc.is_object()) throw InputError(file, "", "expected a JSON object");
  check_keys(doc, {"name", "units", "table_z", "parts", "label"}, file, "");
  Assembly assembly;
  assembly.name = require(doc, "name", json::value_t::string, file, "").get<std::string>();
  check_name(assembly.name, file, "name", "the design's name");
  if (doc.contains("units")) {
    assembly.units = require(doc, "units", json::value_t::string, file, "").get<std::string>();
    if (assembly.units == "mm") assembly.mesh_scale_to_mm = 1.0;
    else if (assembly.units == "cm") assembly.mesh_scale_to_mm = 10.0;
    else if (assembly.units == "m") assembly.mesh_scale_to_mm = 1000.0;
    else throw InputError(file, "units", "expected \"mm\", \"cm\" or \"m\"");
  }
  if (doc.contains("table_z")) {
    const double z = require(doc, "table_z", json::value_t::number_float, file, "").get<double>();
    if (!std::isfinite(z)) throw InputError(file, "table_z", "must be a finite number");
    assembly.table_z_mm = z * assembly.mesh_scale_to_mm;
  }
  const json& parts = require(doc, "parts", json::value_t::array, file, "");
  if (parts.empty()) throw InputError(file, "parts", "assembly has no parts");
  common::check_limit("design_parts", static_cast<std::int64_t>(parts.size()), file, "parts", "the design's part count");
  const std::filesystem::path folder = path.parent_path();
  std::set<std::string> ids;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string where = "parts[" + std::to_string(i) + "].";
    const json& p = parts[i];
    if (!p.is_object()) throw InputError(file, "parts[" + std::to_string(i) + "]", "expected an object");
    check_keys(p, {"id", "type", "mesh", "pose", "fixture"}, file, where);
    AssemblyPart part;
    part.id = require(p, "id", json::value_t::string, file, where).get<std::string>();
    check_name(part.id, file, where + "id", "a part id");
    if (!ids.insert(part.id).second) throw InputError(file, where + "id", "duplicate part id '" + part.id + "'");
    if (p.contains("type")) part.type = require(p, "type", json::value_t::string, file, where).get<std::string>();
    if (p.contains("fixture")) part.fixture = require(p, "fixture", json::value_t::boolean, file, where).get<bool>();
    part.mesh_ref = require(p, "mesh", json::value_t::string, file, where).get<std::string>();
    if (part.mesh_ref.empty()) throw InputError(file, where + "mesh", "empty mesh path");
    const std::filesystem::path mesh(part.mesh_ref);
    part.mesh_file = mesh.is_absolute() ? mesh : (folder / mesh).lexically_normal();
    if (!p.contains("pose")) throw InputError(file, where + "pose", "missing");
    part.pose = parse_pose(p.at("pose"), file, where + "pose");
    part.pose.translation() *= assembly.mesh_scale_to_mm;
    if (part.pose.translation().cwiseAbs().maxCoeff() > kMaxCoordinateMm) {
      throw InputError(file, where + "pose", "translation farther than 1 km (1e6 mm) from the origin: move the design nearer");
    }
    assembly.parts.push_back(std::move(part));
  }
  if (doc.contains("label")) {
    const json& l = require(doc, "label", json::value_t::object, file, "");
    check_keys(l, {"feasible", "sequences", "reasons"}, file, "label.");
    AssemblyLabel label;
    label.feasible = require(l, "feasible", json::value_t::boolean, file, "label.").get<bool>();
    if (l.contains("sequences")) {
      const json& seqs = require(l, "sequences", json::value_t::array, file, "label.");
      for (std::size_t s = 0; s < seqs.size(); ++s) {
        label.sequences.push_back(
            parse_sequence(seqs[s], ids, file, "label.sequences[" + std::to_string(s) + "]"));
      }
    }
    if (l.contains("reasons")) label.reasons = l.at("reasons");
    assembly.label = std::move(label);
  }
  return assembly;
}

Assembly read_assembly(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string(), "", "no such assembly folder or file");
  const std::filesystem::path file =
      std::filesystem::is_directory(path, ec) ? path / "assembly.json" : path;
  return parse_assembly(common::read_json_file(file, "assembly file"), file);
}

json assembly_to_json(const Assembly& assembly) {
  json doc;
  doc["name"] = assembly.name;
  doc["units"] = assembly.units;
  if (assembly.table_z_mm) doc["table_z"] = *assembly.table_z_mm / assembly.mesh_scale_to_mm;
  doc["parts"] = json::array();
  for (const AssemblyPart& part : assembly.parts) {
    json p;
    p["id"] = part.id;
    if (!part.type.empty()) p["type"] = part.type;
    p["mesh"] = part.mesh_ref;
    Eigen::Matrix4d m = part.pose.matrix();
    m.topRightCorner<3, 1>() /= assembly.mesh_scale_to_mm;
    json rows = json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    p["pose"] = rows;
    if (part.fixture) p["fixture"] = true;
    doc["parts"].push_back(p);
  }
  if (assembly.label) {
    json l;
    l["feasible"] = assembly.label->feasible;
    l["sequences"] = assembly.label->sequences;
    if (!assembly.label->reasons.is_null()) l["reasons"] = assembly.label->reasons;
    doc["label"] = l;
  }
  return doc;
}

}  // namespace feasiflow::geometry
