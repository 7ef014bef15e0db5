// Shared by the fuzz harnesses. Each harness defines LLVMFuzzerTestOneInput: it writes the input
// into files of this process's scratch folder, calls one loader and checks the loaders' contract:
// bad input throws common::InputError (the CLI's one-line error, exit 2), nothing else escapes.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "common/input_error.h"

namespace feasiflow::fuzz {

// This process's scratch folder, made on first use and removed at exit. libFuzzer runs every input
// in one process, so the folder is made once; the pid keeps fuzzers running side by side apart.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path f = std::filesystem::temp_directory_path() / ("feasiflow-fuzz-" + std::to_string(getpid()));
    std::filesystem::remove_all(f);
    std::filesystem::create_directories(f);
    return f;
  }();
  // Registered after the folder is made, so it runs before the folder's path is destroyed.
  static const bool cleanup = std::atexit([] {
                                std::error_code ec;
                                std::filesystem::remove_all(scratch_folder(), ec);
                              }) == 0;
  (void)cleanup;
  return folder;
}

// Writes bytes to file, creating its folder.
inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", file.string().c_str());
    std::abort();
  }
}

// Copies the source tree's folder from (e.g. "samples/data/parts") to the scratch folder's to: the
// fixed files beside the fuzzed one. FEASIFLOW_SOURCE_DIR: defined by tests/fuzz/CMakeLists.txt.
inline void copy_from_source_tree(const std::string& from, const std::string& to) {
  std::filesystem::create_directories((scratch_folder() / to).parent_path());
  std::filesystem::copy(std::filesystem::path(FEASIFLOW_SOURCE_DIR) / from, scratch_folder() / to,
                        std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
}

// Whether file lies inside folder (lexically): what a harness may read of the paths a mutated
// input names, so that none reaches /dev or the user's files.
inline bool inside(const std::filesystem::path& file, const std::filesystem::path& folder) {
  const std::filesystem::path relative = file.lexically_normal().lexically_relative(folder);
  return !relative.empty() && *relative.begin() != "..";
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The parts of input separated by lines "%%" ("a\n%%\nb" → "a", "b"): the files of a loader that
// reads several, in a fixed order. Parts past max_parts stay in the last.
inline std::vector<std::string_view> split_files(std::string_view input, std::size_t max_parts) {
  static constexpr std::string_view kSeparator = "\n%%\n";
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = input.find(kSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(input.substr(0, at));
    input.remove_prefix(at + kSeparator.size());
  }
  parts.push_back(input);
  return parts;
}

// Runs load. Success and InputError are the contract; any other exception is a finding, so the
// process aborts for libFuzzer (or the replay test) to report it.
template <typename Load>
void expect_input_error(Load&& load) {
  try {
    load();
  } catch (const common::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz harness: %s escaped the loader (not InputError): %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz harness: a non-std exception escaped the loader\n");
    std::abort();
  }
}

// Writes bytes to name (a path in the scratch folder) and runs load(file) as expect_input_error does.
template <typename Load>
void load_file(const std::string& name, std::string_view bytes, Load&& load) {
  const std::filesystem::path file = scratch_folder() / name;
  write_file(file, bytes);
  expect_input_error([&] { load(file); });
}

}  // namespace feasiflow::fuzz
