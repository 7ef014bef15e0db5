// design_names: how the commands name the designs they print: by the name in assembly.json, and
// with the path given on the command line where two of them share a name.
#pragma once

#include <string>
#include <vector>

namespace feasiflow::apps {

// Inputs: names[i], design i's name; paths[i], the path it was given as (the same length).
// Output: names[i], or "names[i] (paths[i])" when another design has that name too.
std::vector<std::string> design_display_names(const std::vector<std::string>& names, const std::vector<std::string>& paths);

}  // namespace feasiflow::apps
