// Fuzzes FeasibilityModel::load on the model folder's model.json. The input is model.json, in a
// folder holding a copy of the shipped small model's encoder/ and flow/, so that a valid
// model.json loads the weights and the checks after them run; the weight files are not fuzzed.
#include "analysis/model/feasibility_model.h"
#include "fuzz_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  static const bool weights_copied = (fuzz::copy_from_source_tree("samples/data/model/encoder", "model/encoder"),
                                      fuzz::copy_from_source_tree("samples/data/model/flow", "model/flow"), true);
  (void)weights_copied;
  fuzz::load_file("model/model.json", fuzz::as_text(data, size),
                  [](const std::filesystem::path& file) { analysis::FeasibilityModel::load(file.parent_path()); });
  return 0;
}
