// Fuzzes read_manifest: the input is a data set's manifest.csv.
#include "fuzz_harness.h"
#include "samples/dataset/dataset_reading.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  fuzz::load_file("data/manifest.csv", fuzz::as_text(data, size),
                  [](const std::filesystem::path& file) { samples::read_manifest(file.parent_path()); });
  return 0;
}
