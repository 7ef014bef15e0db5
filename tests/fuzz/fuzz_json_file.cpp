// Fuzzes read_versioned_json_file, the reader under every feasiflow JSON document: the input is a
// JSON file, checked for the format "feasiflow-fuzz" version 1.
#include "common/json_file.h"
#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  fuzz::load_file("document.json", fuzz::as_text(data, size), [](const std::filesystem::path& file) {
    common::read_versioned_json_file(file, "a fuzz document", "feasiflow-fuzz", 1);
  });
  return 0;
}
