// import_grace_assembly: read one assembly of the paper's raw data format (reference/grace.md):
// assembly.spec (parts, types, 4×4 poses), distances.csv (surface distances), solutions.csv
// (feasible sequences) and, when present, inter_solutions.csv (partial sequences that got stuck).
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "geometry/assembly.h"

namespace feasiflow::samples {

// The raw part types and the number of surfaces each has in the raw data.
// "item_profile_200" → 4, "item_profile_300" → 4, "item_angle_bracket" → 2.
const std::map<std::string, int>& grace_part_surface_counts();

// Inputs: folder, one raw assembly folder; mesh_ref_of_type maps each raw type to the mesh path to
// write in assembly.json (e.g. "item_profile_200" → "../parts/profile_200.obj"), and
// type_of_raw_type maps it to the catalog type ("profile_200").
// Output: the Assembly (name = folder name, parts in spec order, poses in mm) with its label:
// feasible with the solutions when solutions.csv has any, else infeasible with the partial
// sequences of inter_solutions.csv. distances.csv is validated (known parts and surfaces, numbers).
// Throws InputError naming the file and line for anything malformed.
geometry::Assembly import_grace_assembly(const std::filesystem::path& folder,
                               const std::map<std::string, std::string>& mesh_ref_of_type,
                               const std::map<std::string, std::string>& type_of_raw_type);

}  // namespace feasiflow::samples
