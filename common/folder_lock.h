// FolderLock: one run at a time writes a folder. A second run into the same folder (a data set
// being generated) would remove the first one's half-written designs as leftovers of an
// interrupted run; it is refused at once instead.
#pragma once

#include <filesystem>
#include <string>

namespace feasiflow::common {

class FolderLock {
 public:
  // Takes the lock of folder (which need not exist yet): a file ".<name>.lock" beside it, locked
  // with flock. Throws InputError(folder, "", "another <what> is writing into it …") when another
  // process holds it.
  FolderLock(const std::filesystem::path& folder, const std::string& what);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();  // releases the lock and removes its file

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace feasiflow::common
