// The part types feasiflow knows: the paper's catalog of item 40×40 aluminium profiles (200 and
// 300 mm) and the 40×40×40 angle bracket. This table is the one source every module reads: the
// graph's type features, the planner's default brackets, the renders' colours, the catalog's
// meshes, the generator, the import of the paper's raw data and the CLI.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace feasiflow::common {

// What a part does in an assembly, for the planner and the generator.
enum class PartRole {
  member,     // a structural part (profile, panel, beam): placed, held, fastened by others
  connector,  // fastens the parts it touches (bracket, plate)
};

struct PartType {
  std::string name;          // as in assembly.json's "type", e.g. "profile_200"
  PartRole role = PartRole::member;
  std::string grace_name;    // the type's name in the paper's raw data, e.g. "item_profile_200"
  int grace_surface_count = 0;  // surfaces of a part of this type in the raw data's distances.csv
  int colour = 0;            // palette index of its renders (reports/colours.h)
};

// The built-in catalog, in type-id order (GRACE's part type ids 0, 1, 2).
const std::vector<PartType>& part_types();

// The built-in types by name, so that code never spells a type out.
namespace part_type {
inline const std::string profile_200 = "profile_200";
inline const std::string profile_300 = "profile_300";
inline const std::string angle_bracket = "angle_bracket";
}  // namespace part_type

// Index of the type called name in part_types(), or nothing for a type feasiflow does not know.
std::optional<int> part_type_id(const std::string& name);

// The type whose raw-data name is grace_name, or nothing.
const PartType* part_type_of_grace_name(const std::string& grace_name);

// The names of the types of one role, in type-id order.
std::vector<std::string> part_types_with_role(PartRole role);

}  // namespace feasiflow::common
