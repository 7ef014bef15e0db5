#include "common/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

namespace feasiflow::common {

void write_file_atomically(const std::filesystem::path& file, const std::string& text) {
  // A name of this process and call: threads and processes (MPI ranks) writing the same file each
  // rename a whole file of their own into place.
  static std::atomic<unsigned long> calls{0};
  const std::filesystem::path temporary =
      file.string() + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(calls.fetch_add(1));
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
    out << text;
    if (!out.flush()) {
      out.close();
      std::filesystem::remove(temporary);
      throw std::runtime_error("cannot write " + temporary.string());
    }
  }
  std::filesystem::rename(temporary, file);
}

}  // namespace feasiflow::common
