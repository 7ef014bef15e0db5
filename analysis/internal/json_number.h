// Reading a fitted score (a baseline, the near-miss ratio) back from JSON: one finite number of an object, or common::InputError
// naming the file and field.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "common/input_error.h"

namespace feasiflow::analysis::internal {

// j[key], a finite number; field: where it lies in the file ("" for the top level).
inline double finite_number(const nlohmann::json& j, const std::string& key, const std::string& file, const std::string& field) {
  const std::string where = field.empty() ? key : field + "." + key;
  if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>())) throw common::InputError(file, where, "missing or not a number");
  return j[key].get<double>();
}

}  // namespace feasiflow::analysis::internal
