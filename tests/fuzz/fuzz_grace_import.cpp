// Fuzzes import_grace_assembly on one raw assembly folder. The input holds its files in this
// order, separated by lines "%%": assembly.spec, distances.csv, solutions.csv,
// inter_solutions.csv; files the input does not reach are absent.
#include <array>

#include "fuzz_harness.h"
#include "samples/dataset/grace_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace feasiflow;
  static constexpr std::array<const char*, 4> kFiles = {"assembly.spec", "distances.csv", "solutions.csv", "inter_solutions.csv"};
  const std::filesystem::path folder = fuzz::scratch_folder() / "a-000001";
  const std::vector<std::string_view> parts = fuzz::split_files(fuzz::as_text(data, size), kFiles.size());
  std::filesystem::remove_all(folder);
  for (std::size_t i = 0; i < parts.size(); ++i) fuzz::write_file(folder / kFiles[i], parts[i]);
  fuzz::expect_input_error([&] { samples::import_grace_assembly(folder, "../parts"); });
  return 0;
}
