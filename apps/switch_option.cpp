#include "apps/switch_option.h"

namespace feasiflow::apps {

void add_switch(CLI::App* sub, const std::string& name, bool& value, const std::string& on_help, const std::string& off_help) {
  const bool on_by_default = value;
  CLI::Option* on = sub->add_flag_callback("--" + name, [&value] { value = true; }, on_help + (on_by_default ? " (the default)" : ""));
  CLI::Option* off = sub->add_flag_callback("--no-" + name, [&value] { value = false; }, off_help + (on_by_default ? "" : " (the default)"));
  on->excludes(off);
}

void add_off_flag(CLI::App* sub, const std::string& name, bool& value, const std::string& help) {
  sub->add_flag_callback("--" + name, [&value] { value = false; }, help);
}

}  // namespace feasiflow::apps
