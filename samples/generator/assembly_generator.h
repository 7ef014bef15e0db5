// generate_assembly: a random connected structure of catalog parts on a table, like the paper's
// data set: profiles joined end-to-side and end-to-end, laid side by side or across others,
// brackets in the inner corners of joints; mostly on a 20 mm grid, with offsets and gaps near the
// gripper's clearance. Parts never interpenetrate; every part touches the structure. The design
// carries no label: labels come from the planner only.
#pragma once

#include <cstdint>
#include <string>

#include "geometry/assembly.h"

namespace feasiflow::samples {

// Version of the generator's rules, recorded in every data set: "1" random designs; "2" the same
// designs in matched pairs (samples/dataset/dataset_generation.h).
constexpr const char* kGeneratorVersion = "1";
constexpr const char* kMatchedPairsVersion = "2";

struct GeneratorOptions {
  double bracket_weight = 0.3;       // relative odds of each move when it is possible
  double end_to_side_weight = 0.40;
  double end_to_end_weight = 0.10;
  double side_by_side_weight = 0.15;
  double across_weight = 0.25;        // a profile lying across another (second layer)
  double near_neighbour_odds = 0.8;   // an end-to-side joint placed beside an earlier one…
  std::vector<double> neighbour_gaps_mm = {0, 5, 8, 10, 12, 15, 20};  // …at one of these gaps
};

// Inputs: n_parts ≥ 1; seed (the same seed gives the same design); mesh_folder_ref, the path from
// the assembly folder to the catalog meshes (e.g. "../parts"). Output: the Assembly named name.
geometry::Assembly generate_assembly(int n_parts, std::uint64_t seed, const std::string& name,
                                     const std::string& mesh_folder_ref, const GeneratorOptions& options = {});

}  // namespace feasiflow::samples
