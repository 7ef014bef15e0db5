#include "apps/output_folder.h"

#include <system_error>

#include "common/input_error.h"

namespace feasiflow::apps {

std::filesystem::path created_output_folder(const std::string& out) {
  if (out.empty()) throw common::InputError("", "--out", "is empty: name a folder");
  const std::filesystem::path folder(out);
  std::error_code ec;
  if (std::filesystem::exists(folder, ec) && !std::filesystem::is_directory(folder, ec)) {
    throw common::InputError(out, "--out", "is a file, not a folder");
  }
  std::filesystem::create_directories(folder, ec);
  if (ec) throw common::InputError(out, "--out", "cannot create the folder: " + ec.message());
  return folder;
}

}  // namespace feasiflow::apps
