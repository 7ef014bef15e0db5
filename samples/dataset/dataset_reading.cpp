#include "samples/dataset/dataset_reading.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "common/input_error.h"
#include "common/json_file.h"
#include "geometry/assembly_geometry.h"
#include "graph/assembly_graph.h"

namespace feasiflow::samples {

std::vector<ManifestRow> read_manifest(const std::filesystem::path& data) {
  const std::filesystem::path file = data / "manifest.csv";
  std::ifstream in(file);
  if (!in) throw common::InputError(file.string(), "", "cannot open data set manifest");
  std::string line;
  if (!std::getline(in, line) || line != "id,n_parts,feasible,n_sequences,split") {
    throw common::InputError(file.string(), "line 1", "expected header id,n_parts,feasible,n_sequences,split");
  }
  std::vector<ManifestRow> rows;
  std::set<std::string> ids;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::stringstream fields(line);
    ManifestRow r;
    std::string n_parts, n_sequences;
    std::getline(fields, r.id, ',');
    std::getline(fields, n_parts, ',');
    std::getline(fields, r.feasible, ',');
    std::getline(fields, n_sequences, ',');
    std::getline(fields, r.split, ',');
    try {
      r.n_parts = std::stoi(n_parts);
      r.n_sequences = std::stoi(n_sequences);
    } catch (const std::logic_error&) {
      throw common::InputError(file.string(), "line " + std::to_string(number), "n_parts and n_sequences must be integers");
    }
    if (r.id.empty() || (r.feasible != "true" && r.feasible != "false" && r.feasible != "unknown") || r.split.empty()) {
      throw common::InputError(file.string(), "line " + std::to_string(number), "malformed row");
    }
    // An id names a design folder inside the data set: never a path out of it.
    const bool folder_name = r.id != "." && r.id != ".." && std::all_of(r.id.begin(), r.id.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    });
    if (!folder_name) throw common::InputError(file.string(), "line " + std::to_string(number), "id '" + r.id + "' is no folder name of the data set");
    if (!ids.insert(r.id).second) throw common::InputError(file.string(), "line " + std::to_string(number), "duplicate id '" + r.id + "'");
    rows.push_back(r);
  }
  if (rows.empty()) throw common::InputError(file.string(), "", "the data set is empty");
  return rows;
}

graph::RobotConfig dataset_robot(const std::filesystem::path& data) {
  const std::filesystem::path file = data / "dataset.json";
  if (!std::filesystem::exists(file)) return {};
  const nlohmann::json doc = common::read_json_file(file, "a data set description");
  if (!doc.is_object() || !doc.contains("robot")) throw common::InputError(file.string(), "robot", "missing");
  return graph::parse_robot_config(doc.at("robot"), file.string() + ": robot");
}

namespace {

LoadedAssembly load_one(const ManifestRow& row, const std::filesystem::path& path, geometry::SegmentedMeshCache& cache) {
  LoadedAssembly a;
  a.row = row;
  a.assembly = geometry::read_assembly(path);
  // The manifest is derived from the designs: where it disagrees with one, it is corrupt.
  if (!row.feasible.empty()) {
    const std::string manifest = (path.parent_path() / "manifest.csv").string();
    if (row.n_parts != static_cast<int>(a.assembly.parts.size())) {
      throw common::InputError(manifest, "id " + row.id, "n_parts differs from the design's " + std::to_string(a.assembly.parts.size()) + " parts");
    }
    if (a.assembly.label && row.feasible != "unknown" && a.assembly.label->feasible != (row.feasible == "true")) {
      throw common::InputError(manifest, "id " + row.id, "feasible differs from the design's own label");
    }
  }
  a.graph = graph::grace_graph_of_assembly(a.assembly, cache);
  return a;
}

}  // namespace

std::vector<LoadedAssembly> load_assemblies(const std::filesystem::path& data, const std::string& split, bool feasible_only,
                                            const std::function<void(std::size_t, std::size_t)>& progress,
                                            const geometry::GeometryOptions& options) {
  std::vector<ManifestRow> rows;
  for (const ManifestRow& r : read_manifest(data)) {
    if ((split.empty() || r.split == split) && (!feasible_only || r.feasible == "true")) rows.push_back(r);
  }
  geometry::SegmentedMeshCache cache(options);
  std::vector<LoadedAssembly> out;
  for (const ManifestRow& r : rows) {
    out.push_back(load_one(r, data / r.id, cache));
    if (progress) progress(out.size(), rows.size());
  }
  return out;
}

std::vector<LoadedAssembly> load_assembly_paths(const std::vector<std::string>& paths, const geometry::GeometryOptions& options) {
  geometry::SegmentedMeshCache cache(options);
  std::vector<LoadedAssembly> out;
  for (const std::string& p : paths) {
    ManifestRow row;
    out.push_back(load_one(row, p, cache));
    out.back().row.id = out.back().assembly.name;
    out.back().row.n_parts = static_cast<int>(out.back().assembly.parts.size());
  }
  return out;
}

}  // namespace feasiflow::samples
