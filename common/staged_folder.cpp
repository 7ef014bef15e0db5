#include "common/staged_folder.h"

#include "common/input_error.h"

namespace feasiflow::common {

std::filesystem::path checked_folder_target(const std::filesystem::path& target, const std::string& marker, const std::string& field,
                                            const std::string& kind) {
  std::filesystem::path absolute = std::filesystem::absolute(target).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  if (std::filesystem::exists(absolute)) {
    if (!std::filesystem::is_directory(absolute)) throw InputError(target.string(), field, "is a file, not a " + kind + " folder");
    if (!std::filesystem::is_empty(absolute) && !std::filesystem::exists(absolute / marker)) {
      throw InputError(target.string(), field, "holds files that are no " + kind + ": give a new or empty folder");
    }
  }
  return absolute;
}

StagedFolder::StagedFolder(const std::filesystem::path& target, const std::string& marker, const std::string& field,
                           const std::string& kind)
    : target_(checked_folder_target(target, marker, field, kind)),
      staging_(target_.parent_path() / ("." + target_.filename().string() + ".partial")) {
  std::filesystem::remove_all(staging_);
  std::filesystem::create_directories(staging_);
}

void StagedFolder::commit() {
  std::filesystem::remove_all(target_);
  std::filesystem::rename(staging_, target_);
}

}  // namespace feasiflow::common
