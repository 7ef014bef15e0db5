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

// The sibling ".<name>.partial" that a StagedFolder for target (as checked_folder_target returns
// it) writes into: where other processes of one run (MPI ranks) write their share of the files.
std::filesystem::path staging_folder_of(const std::filesystem::path& target);

class StagedFolder {
 public:
  // Checks target (checked_folder_target) and empties the staging folder beside it.
  StagedFolder(const std::filesystem::path& target, const std::string& marker, const std::string& field, const std::string& kind);
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  ~StagedFolder();                                                 // removes path() unless committed: a failed run leaves nothing
  const std::filesystem::path& path() const { return staging_; }  // where to write
  void commit();                                                   // puts path() in the target's place

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

}  // namespace feasiflow::common
