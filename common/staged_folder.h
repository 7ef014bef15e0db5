// StagedFolder: a folder of outputs (a report, a model) written whole or not at all. The files go
// into a sibling ".<name>.partial" and commit() swaps it with the target in one atomic rename,
// replacing an earlier folder of the same kind: a run killed at any instant leaves the previous
// folder or the new one, never a mix of two (and perhaps the staging folder, removed by the next run).
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::common {

// Checks that target can take such a folder: absent, empty, or an earlier one (holding marker, a
// file name). Throws InputError(target, field, …) when it is a file or holds other files, naming
// kind ("feasiflow report"). Returns target made absolute.
std::filesystem::path checked_folder_target(const std::filesystem::path& target, const std::string& marker, const std::string& field,
                                            const std::string& kind);

class StagedFolder {
 public:
  // Checks target (checked_folder_target) and empties the staging folder beside it.
  StagedFolder(const std::filesystem::path& target, const std::string& marker, const std::string& field, const std::string& kind);
  const std::filesystem::path& path() const { return staging_; }  // where to write
  void commit();                                                   // puts path() in the target's place

 private:
  std::filesystem::path target_, staging_;
};

}  // namespace feasiflow::common
