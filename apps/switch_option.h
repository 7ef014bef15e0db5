// switch_option: an on/off setting as the pair of flags --NAME and --no-NAME, each saying in --help
// what it does and which one is the default (CLI11's "--x,!--no-x" prints "{false}" beside both,
// read as "off by default" for a setting that is on).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace feasiflow::apps {

// Registers --name (sets value true) and --no-name (false) on sub, excluding each other; value's
// current content is the default, named in the help of its flag. value must outlive sub's parse.
void add_switch(CLI::App* sub, const std::string& name, bool& value, const std::string& on_help, const std::string& off_help);

// A flag that turns an on-by-default setting off (--unpaired: value false), without CLI11's "{false}".
void add_off_flag(CLI::App* sub, const std::string& name, bool& value, const std::string& help);

}  // namespace feasiflow::apps
