#include "common/staged_folder.h"

#include <fcntl.h>
#include <stdio.h>

#include <cerrno>
#include <system_error>

#include "common/input_error.h"

namespace feasiflow::common {

std::filesystem::path checked_folder_target(const std::filesystem::path& target, const std::string& marker, const std::string& field,
                                            const std::string& kind) {
  if (target.empty()) throw InputError("", field, "is empty: name a folder");
  std::filesystem::path absolute = std::filesystem::absolute(target).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  // The nearest existing folder above must be a folder: a path under a file names no place.
  for (std::filesystem::path above = absolute.parent_path(); !above.empty() && above != above.root_path(); above = above.parent_path()) {
    std::error_code ec;
    if (!std::filesystem::exists(above, ec)) continue;
    if (!std::filesystem::is_directory(above, ec)) throw InputError(target.string(), field, "lies under " + above.string() + ", a file");
    break;
  }
  if (std::filesystem::exists(absolute)) {
    if (!std::filesystem::is_directory(absolute)) throw InputError(target.string(), field, "is a file, not a " + kind + " folder");
    if (!std::filesystem::is_empty(absolute) && !std::filesystem::exists(absolute / marker)) {
      throw InputError(target.string(), field, "holds files that are no " + kind + ": give a new or empty folder");
    }
  }
  return absolute;
}

std::filesystem::path staging_folder_of(const std::filesystem::path& target) {
  return target.parent_path() / ("." + target.filename().string() + ".partial");
}

StagedFolder::StagedFolder(const std::filesystem::path& target, const std::string& marker, const std::string& field,
                           const std::string& kind)
    : target_(checked_folder_target(target, marker, field, kind)),
      staging_(staging_folder_of(target_)) {
  std::filesystem::remove_all(staging_);
  std::filesystem::create_directories(staging_);
}

StagedFolder::~StagedFolder() {
  std::error_code ignored;
  if (!committed_) std::filesystem::remove_all(staging_, ignored);
}

void StagedFolder::commit() {
  if (!std::filesystem::exists(target_)) {
    std::filesystem::rename(staging_, target_);
    committed_ = true;
    return;
  }
  // One atomic exchange of the two folders (Linux renameat2): at every instant the target is the
  // old folder or the new one. The old one then lies in the staging path and is removed.
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    throw std::filesystem::filesystem_error("cannot replace the folder", target_, std::error_code(errno, std::generic_category()));
  }
  committed_ = true;
  std::error_code ignored;  // the old folder, now in the staging path: a leftover, not a failure
  std::filesystem::remove_all(staging_, ignored);
}

}  // namespace feasiflow::common
