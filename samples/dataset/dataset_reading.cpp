#include "samples/dataset/dataset_reading.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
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

common::PartCatalog dataset_catalog(const std::filesystem::path& data) {
  const std::filesystem::path file = data / "parts" / "catalog.json";
  if (std::filesystem::exists(file)) return common::read_part_catalog(file);
  common::PartCatalog builtin = common::builtin_part_catalog();
  builtin.folder = data / "parts";
  return builtin;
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

// Loads rows[i] from paths[i] for every i on all cores (TBB), each thread with its own mesh cache:
// a design's geometry does not depend on which thread derived it, so the result is the one of a
// single thread, in order. progress(done, total) is called under a lock as designs complete.
std::vector<LoadedAssembly> load_in_parallel(const std::vector<ManifestRow>& rows, const std::vector<std::filesystem::path>& paths,
                                             const geometry::GeometryOptions& options,
                                             const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<std::optional<LoadedAssembly>> loaded(rows.size());
  tbb::enumerable_thread_specific<geometry::SegmentedMeshCache> caches([&] { return geometry::SegmentedMeshCache(options); });
  std::mutex mutex;
  std::size_t done = 0;
  std::exception_ptr first_error;
  std::size_t first_error_index = rows.size();
  tbb::parallel_for(std::size_t{0}, rows.size(), [&](std::size_t i) {
    try {
      loaded[i] = load_one(rows[i], paths[i], caches.local());
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (i < first_error_index) {
        first_error_index = i;
        first_error = std::current_exception();
      }
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex);
    if (progress) progress(++done, rows.size());
  });
  // The error of the first bad design in input order, as a sequential load would report it.
  if (first_error) std::rethrow_exception(first_error);
  std::vector<LoadedAssembly> out;
  out.reserve(rows.size());
  for (auto& a : loaded) out.push_back(std::move(*a));
  return out;
}

}  // namespace

std::vector<ManifestRow> manifest_rows(const std::filesystem::path& data, const std::string& split, bool feasible_only) {
  std::vector<ManifestRow> rows;
  for (const ManifestRow& r : read_manifest(data)) {
    if ((split.empty() || r.split == split) && (!feasible_only || r.feasible == "true")) rows.push_back(r);
  }
  return rows;
}

std::vector<LoadedAssembly> load_rows(const std::filesystem::path& data, const std::vector<ManifestRow>& rows,
                                      const std::function<void(std::size_t, std::size_t)>& progress,
                                      const geometry::GeometryOptions& options) {
  std::vector<std::filesystem::path> paths;
  for (const ManifestRow& r : rows) paths.push_back(data / r.id);
  return load_in_parallel(rows, paths, options, progress);
}

std::vector<LoadedAssembly> load_assemblies(const std::filesystem::path& data, const std::string& split, bool feasible_only,
                                            const std::function<void(std::size_t, std::size_t)>& progress,
                                            const geometry::GeometryOptions& options) {
  return load_rows(data, manifest_rows(data, split, feasible_only), progress, options);
}

std::vector<LoadedAssembly> load_assembly_paths(const std::vector<std::string>& paths, const geometry::GeometryOptions& options) {
  std::vector<std::filesystem::path> folders(paths.begin(), paths.end());
  std::vector<LoadedAssembly> out = load_in_parallel(std::vector<ManifestRow>(paths.size()), folders, options, {});
  for (LoadedAssembly& a : out) {
    a.row.id = a.assembly.name;
    a.row.n_parts = static_cast<int>(a.assembly.parts.size());
  }
  return out;
}

std::vector<graph::GraceGraph> graphs_of(const std::vector<LoadedAssembly>& assemblies) {
  std::vector<graph::GraceGraph> out;
  for (const auto& a : assemblies) out.push_back(a.graph);
  return out;
}

std::vector<bool> feasible_labels(const std::vector<ManifestRow>& rows) {
  std::vector<bool> out;
  for (const auto& r : rows) {
    if (r.feasible != "true" && r.feasible != "false") {
      throw common::InputError(r.id, "feasible", "the evaluation needs a label (true or false), got '" + r.feasible + "'");
    }
    out.push_back(r.feasible == "true");
  }
  return out;
}

std::vector<bool> feasible_labels(const std::vector<LoadedAssembly>& assemblies) {
  std::vector<ManifestRow> rows;
  for (const auto& a : assemblies) rows.push_back(a.row);
  return feasible_labels(rows);
}

std::vector<std::string> ids_of(const std::vector<LoadedAssembly>& assemblies) {
  std::vector<std::string> ids;
  for (const auto& a : assemblies) ids.push_back(a.row.id);
  return ids;
}

}  // namespace feasiflow::samples
