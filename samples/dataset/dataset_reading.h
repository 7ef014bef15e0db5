// Reading a data set folder (manifest.csv + assembly folders) into GRACE inputs.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/part_types.h"
#include "geometry/assembly.h"
#include "geometry/assembly_geometry.h"
#include "graph/grace_features.h"
#include "graph/planner/robot_config.h"

namespace feasiflow::samples {

struct ManifestRow {
  std::string id;
  int n_parts = 0;
  std::string feasible;  // "true", "false" or "unknown"
  int n_sequences = 0;
  std::string split;     // train, val, test, unused
};

// Throws InputError naming manifest.csv and the line for a missing file, a wrong header or a bad row.
std::vector<ManifestRow> read_manifest(const std::filesystem::path& data);

// The robot config a data set was labelled with (dataset.json's "robot"); the default cell when
// the folder has no dataset.json. Throws InputError naming the file and field when it is invalid.
graph::RobotConfig dataset_robot(const std::filesystem::path& data);

// The part catalog a data set was made with: <data>/parts/catalog.json, or the built-in catalog
// (meshes in <data>/parts) for data sets made before catalog files. Throws InputError when invalid.
common::PartCatalog dataset_catalog(const std::filesystem::path& data);

struct LoadedAssembly {
  ManifestRow row;
  geometry::Assembly assembly;
  graph::GraceGraph graph;
};

// The ids (manifest ids) of assemblies, in order.
std::vector<std::string> ids_of(const std::vector<LoadedAssembly>& assemblies);
// The graphs of assemblies, in order.
std::vector<graph::GraceGraph> graphs_of(const std::vector<LoadedAssembly>& assemblies);
// Their labels; common::InputError naming the design for one without a true/false label.
std::vector<bool> feasible_labels(const std::vector<LoadedAssembly>& assemblies);
std::vector<bool> feasible_labels(const std::vector<ManifestRow>& rows);

// The assemblies of one split (all splits when split is empty), geometry derived with options and
// one shared mesh cache; feasible_only keeps those labelled feasible. progress(done, total) after each.
std::vector<LoadedAssembly> load_assemblies(const std::filesystem::path& data, const std::string& split, bool feasible_only,
                                            const std::function<void(std::size_t, std::size_t)>& progress = {},
                                            const geometry::GeometryOptions& options = {});

// The manifest rows of one split (all when split is empty), only those labelled feasible with
// feasible_only, in manifest order.
std::vector<ManifestRow> manifest_rows(const std::filesystem::path& data, const std::string& split, bool feasible_only);

// The given rows of data's manifest (some of manifest_rows', e.g. one rank's block), loaded as
// load_assemblies loads its own.
std::vector<LoadedAssembly> load_rows(const std::filesystem::path& data, const std::vector<ManifestRow>& rows,
                                      const std::function<void(std::size_t, std::size_t)>& progress = {},
                                      const geometry::GeometryOptions& options = {});

// GRACE inputs of assembly folders or assembly.json files given on the command line.
std::vector<LoadedAssembly> load_assembly_paths(const std::vector<std::string>& paths, const geometry::GeometryOptions& options = {});

}  // namespace feasiflow::samples
