#include "common/part_types.h"

#include <algorithm>

namespace feasiflow::common {

const std::vector<PartType>& part_types() {
  static const std::vector<PartType> types{
      {part_type::profile_200, PartRole::member, "item_profile_200", 4, 0},
      {part_type::profile_300, PartRole::member, "item_profile_300", 4, 2},
      {part_type::angle_bracket, PartRole::connector, "item_angle_bracket", 2, 1},
  };
  return types;
}

std::optional<int> part_type_id(const std::string& name) {
  const auto& types = part_types();
  const auto it = std::find_if(types.begin(), types.end(), [&](const PartType& t) { return t.name == name; });
  if (it == types.end()) return std::nullopt;
  return static_cast<int>(it - types.begin());
}

const PartType* part_type_of_grace_name(const std::string& grace_name) {
  const auto& types = part_types();
  const auto it = std::find_if(types.begin(), types.end(), [&](const PartType& t) { return t.grace_name == grace_name; });
  return it == types.end() ? nullptr : &*it;
}

std::vector<std::string> part_types_with_role(PartRole role) {
  std::vector<std::string> names;
  for (const PartType& t : part_types()) {
    if (t.role == role) names.push_back(t.name);
  }
  return names;
}

}  // namespace feasiflow::common
