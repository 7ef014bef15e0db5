// Fuzzes read_robot_config: the input is a robot config file.
#include "fuzz_harness.h"
#include "graph/planner/robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  fuzz::load_file("robot.json", fuzz::as_text(data, size), [](const std::filesystem::path& file) { graph::read_robot_config(file); });
  return 0;
}
