#include "common/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/input_error.h"

namespace feasiflow::common {

FolderLock::FolderLock(const std::filesystem::path& folder, const std::string& what) {
  std::filesystem::path absolute = std::filesystem::absolute(folder).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  std::filesystem::create_directories(absolute.parent_path());
  file_ = absolute.parent_path() / ("." + absolute.filename().string() + ".lock");
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(folder.string(), "", std::string("cannot make its lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) throw InputError(folder.string(), "", "another " + what + " is writing into it: wait for it, or use another folder");
    throw InputError(folder.string(), "", std::string("cannot lock it: ") + std::strerror(error));
  }
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  std::error_code ignored;
  std::filesystem::remove(file_, ignored);
  ::close(fd_);
}

}  // namespace feasiflow::common
