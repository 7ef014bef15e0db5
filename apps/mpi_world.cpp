#include "apps/mpi_world.h"

#include "common/distributed/training_group.h"
#include "common/input_error.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#ifdef FEASIFLOW_WITH_MPI
#include <mpi.h>
#endif

namespace feasiflow::apps {

namespace {

#ifdef FEASIFLOW_WITH_MPI
// Finalises MPI when the process exits normally, after every rank's last collective.
void finalise() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}
#endif

}  // namespace

bool built_with_mpi() {
#ifdef FEASIFLOW_WITH_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
#ifdef FEASIFLOW_WITH_MPI
  if (!launched_by_mpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    std::atexit(finalise);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

const MpiWorld& MpiWorld::get() {
  static const MpiWorld world;
  return world;
}

RankShare MpiWorld::share(std::size_t count, std::size_t granule) const {
  if (granule == 0) throw std::invalid_argument("MpiWorld::share: granule 0");
  const std::size_t groups = (count + granule - 1) / granule, ranks = static_cast<std::size_t>(size_), r = static_cast<std::size_t>(rank_);
  const auto boundary = [&](std::size_t k) { return std::min(count, (groups * k / ranks) * granule); };
  return {boundary(r), boundary(r + 1)};
}

std::vector<std::string> MpiWorld::gather(const std::string& mine) const {
  if (size_ == 1) return {mine};
#ifdef FEASIFLOW_WITH_MPI
  // Sizes first (as 64-bit counts: a rank's share may pass 2 GB), then the bytes in chunks MPI's
  // int counts can carry.
  const auto length = static_cast<unsigned long long>(mine.size());
  std::vector<unsigned long long> lengths(static_cast<std::size_t>(size_));
  MPI_Gather(&length, 1, MPI_UNSIGNED_LONG_LONG, lengths.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  constexpr std::size_t kChunk = 1u << 30;
  std::vector<std::string> out;
  if (rank_ == 0) {
    out.resize(static_cast<std::size_t>(size_));
    out[0] = mine;
    for (int r = 1; r < size_; ++r) {
      std::string& bytes = out[static_cast<std::size_t>(r)];
      bytes.resize(lengths[static_cast<std::size_t>(r)]);
      for (std::size_t at = 0; at < bytes.size(); at += kChunk) {
        MPI_Recv(bytes.data() + at, static_cast<int>(std::min(kChunk, bytes.size() - at)), MPI_CHAR, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      }
    }
  } else {
    for (std::size_t at = 0; at < mine.size(); at += kChunk) {
      MPI_Send(mine.data() + at, static_cast<int>(std::min(kChunk, mine.size() - at)), MPI_CHAR, 0, 0, MPI_COMM_WORLD);
    }
  }
  return out;
#else
  return {mine};
#endif
}

int MpiWorld::broadcast(int value) const {
#ifdef FEASIFLOW_WITH_MPI
  if (size_ > 1) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  return value;
}

std::string MpiWorld::broadcast(const std::string& value) const {
  if (size_ == 1) return value;
#ifdef FEASIFLOW_WITH_MPI
  int length = broadcast(static_cast<int>(value.size()));
  std::string out = rank_ == 0 ? value : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
#else
  return value;
#endif
}

namespace {

// A launch of several processes that this build cannot join up (a build without MPI, or another
// launcher than its MPI's): each would do all of the work and write the same files.
void refuse_launch_without_mpi() {
  if (launch_size() <= 1) return;
  if (!built_with_mpi()) {
    throw common::InputError("mpirun", "", "this feasiflow was built without MPI (FEASIFLOW_MPI=OFF): run the command as one process");
  }
  if (MpiWorld::get().size() != launch_size()) {
    throw common::InputError("mpirun", "", "the launcher started " + std::to_string(launch_size()) + " processes but MPI joined " +
                                               std::to_string(MpiWorld::get().size()) + " (a launcher of another MPI, or srun without --mpi=pmix?)");
  }
}

}  // namespace

common::TrainingGroup launch_training_group() {
  refuse_launch_without_mpi();
  const MpiWorld& world = MpiWorld::get();
  if (world.size() == 1) return common::TrainingGroup();
  return common::TrainingGroup(world.rank(), world.size(), [&](const common::RendezvousAddress& mine) {
    const std::string host = world.broadcast(mine.host);
    return common::RendezvousAddress{host, world.broadcast(mine.port)};
  });
}

namespace {

// A rank's result on the wire: a tag byte ('r' result, 'i' input error, 'x' internal error),
// then the result, or the error's file, field and message separated by NUL bytes.
std::string encode_error(char tag, const std::string& file, const std::string& field, const std::string& message) {
  return std::string(1, tag) + file + '\0' + field + '\0' + message;
}

// Throws the error a rank's bytes carry.
[[noreturn]] void rethrow(const std::string& bytes) {
  const std::size_t a = bytes.find('\0', 1), b = bytes.find('\0', a + 1);
  const std::string file = bytes.substr(1, a - 1), field = bytes.substr(a + 1, b - a - 1), message = bytes.substr(b + 1);
  if (bytes[0] == 'i') throw common::InputError(file, field, message);
  throw std::runtime_error(message);
}

}  // namespace

int run_across_ranks(std::size_t count, std::size_t granule, const std::function<std::string(RankShare)>& work,
                     const std::function<int(const std::vector<std::string>&)>& finish) {
  refuse_launch_without_mpi();
  const MpiWorld& world = MpiWorld::get();
  std::string mine;
  try {
    mine = "r" + work(world.share(count, granule));
  } catch (const common::InputError& e) {
    mine = encode_error('i', e.file(), e.field(), e.message());
  } catch (const std::exception& e) {
    mine = encode_error('x', "", "", e.what());
  }
  const std::vector<std::string> gathered = world.gather(mine);
  int code = 0;
  std::string error;
  if (world.is_root()) {
    for (const std::string& bytes : gathered) {
      if (bytes[0] != 'r') {
        error = bytes;
        break;
      }
    }
    if (error.empty()) {
      std::vector<std::string> results;
      for (const std::string& bytes : gathered) results.push_back(bytes.substr(1));
      try {
        code = finish(results);
      } catch (const common::InputError& e) {
        error = encode_error('i', e.file(), e.field(), e.message());
      } catch (const std::exception& e) {
        error = encode_error('x', "", "", e.what());
      }
    }
    if (!error.empty()) code = error[0] == 'i' ? 2 : 1;
  }
  code = world.broadcast(code);
  if (!error.empty()) rethrow(error);
  return code;
}

}  // namespace feasiflow::apps
