// import_grace_assembly: read one assembly of the paper's raw data format (docs/reference/grace-original.md):
// assembly.spec (parts, types, 4×4 poses), distances.csv (surface distances), solutions.csv
// (feasible sequences) and, when present, inter_solutions.csv (partial sequences that got stuck).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "geometry/assembly.h"

namespace feasiflow::samples {

// Inputs: folder, one raw assembly folder; parts_folder_ref, the path from the assembly folder
// that will hold the assembly.json to the catalog meshes (e.g. "../parts"). Raw part types are
// the grace_name of common::part_types() ("item_profile_200" → profile_200, mesh
// <parts_folder_ref>/profile_200.obj), with the surface counts given there.
// Output: the Assembly (name = folder name, parts in spec order, poses in mm) with its label:
// feasible with the solutions when solutions.csv has any, else infeasible with the partial
// sequences of inter_solutions.csv. distances.csv is validated (known parts and surfaces, numbers).
// Throws InputError naming the file and line for anything malformed.
geometry::Assembly import_grace_assembly(const std::filesystem::path& folder,
                                         const std::string& parts_folder_ref);

}  // namespace feasiflow::samples
