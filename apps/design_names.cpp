#include "apps/design_names.h"

#include <map>

namespace feasiflow::apps {

std::vector<std::string> design_display_names(const std::vector<std::string>& names, const std::vector<std::string>& paths) {
  std::map<std::string, int> count;
  for (const std::string& n : names) ++count[n];
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names.size(); ++i) out.push_back(count[names[i]] > 1 ? names[i] + " (" + paths[i] + ")" : names[i]);
  return out;
}

}  // namespace feasiflow::apps
