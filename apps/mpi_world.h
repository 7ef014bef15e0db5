// MpiWorld: the processes of an `mpirun` launch, for the batch commands that split their designs
// by rank (apps/commands.h names them). In a build with MPI (FEASIFLOW_MPI) started by an MPI launcher, MPI is initialised on first
// use and finalised at exit; otherwise (a plain start, or a build without MPI) the world is one
// process of rank 0 and the collectives return at once.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace feasiflow::common {
class TrainingGroup;  // common/distributed/training_group.h (LibTorch), for the model commands only
}  // namespace feasiflow::common

namespace feasiflow::apps {

// Items [begin, end) of a batch.
struct RankShare {
  std::size_t begin = 0;
  std::size_t end = 0;
};

class MpiWorld {
 public:
  // The world of this process (initialising MPI the first time, when launched by MPI).
  static const MpiWorld& get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  // This rank's share of count items: contiguous blocks in rank order, as even as the granule
  // allows, every boundary a multiple of granule — so that work done in groups of granule items
  // (the encoder's batches) groups them as one process would.
  RankShare share(std::size_t count, std::size_t granule = 1) const;

  // Rank 0 gets every rank's bytes in rank order; the other ranks get nothing.
  std::vector<std::string> gather(const std::string& mine) const;

  // Every rank gets rank 0's value.
  int broadcast(int value) const;
  std::string broadcast(const std::string& value) const;

 private:
  MpiWorld();
  int rank_ = 0;
  int size_ = 1;
};

// Whether this build can run across ranks (configured with FEASIFLOW_MPI and MPI found).
bool built_with_mpi();

// A batch command across the ranks: every rank runs work on its share of count items (granule as
// in MpiWorld::share) and returns its result as bytes; rank 0 then runs finish on every rank's
// result in rank order (the items in input order) and its exit code becomes every rank's. An
// error of any rank's work (the first rank's first: the first in input order) or of finish is
// thrown on rank 0, after every rank has its exit code (2 for an InputError, else 1), so that no
// rank waits for another and only rank 0 reports. One process: work on everything, then finish.
int run_across_ranks(std::size_t count, std::size_t granule, const std::function<std::string(RankShare)>& work,
                     const std::function<int(const std::vector<std::string>&)>& finish);

// The group of this launch's ranks for data-parallel training (one process alone without an MPI
// launch): rank 0's rendezvous address reaches the others by MPI broadcast.
common::TrainingGroup launch_training_group();

// The commands that split their work across ranks under mpirun; the others refuse to run there.
inline const std::vector<std::string>& rank_split_command_names() {
  static const std::vector<std::string> names{"score", "embed", "generate", "report", "train-grace", "train-flow", "evaluate"};
  return names;
}

// This process's rank as the MPI launcher's environment gives it (0 without one): the CLI logs
// only errors on the other ranks, before MPI is initialised.
inline int launch_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"}) {
    if (const char* value = std::getenv(name)) return std::atoi(value);
  }
  return 0;
}

// Whether an MPI launcher (mpirun, srun) started this process: its environment names a world.
inline bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

// The number of processes the launcher started (1 without one), from its environment.
inline int launch_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
  }
  return 1;
}

}  // namespace feasiflow::apps
