// Benchmark: the cost of data-parallel training's communication, for the scaling model of
// docs/results/scale.md. Under `mpirun -n N bench_training_group`, the median time of
// TrainingGroup::sum_gradients (one all-reduce over c10d/Gloo) for GRACE's parameters and for
// buffers of 10^4 to 10^7 floats, so that latency and bandwidth can be fitted (t = α + β·bytes).
// Rank 0 prints one line per size. Without MPI, or on one rank, it says so and exits.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "common/distributed/training_group.h"
#include "graph/encoder/grace_network.h"

namespace {

using namespace feasiflow;

// Rank 0's address reaches the others over MPI.
common::RendezvousAddress share(const common::RendezvousAddress& mine, int rank) {
  int length = static_cast<int>(mine.host.size()), port = mine.port;
  MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string host = rank == 0 ? mine.host : std::string(static_cast<std::size_t>(length), '\0');
  MPI_Bcast(host.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
  MPI_Bcast(&port, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return {host, port};
}

double median_seconds(const common::TrainingGroup& group, const std::vector<torch::Tensor>& parameters, int repeats) {
  std::vector<double> times;
  group.sum_gradients(parameters);  // warm-up
  for (int r = 0; r < repeats; ++r) {
    MPI_Barrier(MPI_COMM_WORLD);
    const auto start = std::chrono::steady_clock::now();
    group.sum_gradients(parameters);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size < 2) {
    std::printf("bench_training_group: run it under mpirun -n N (N ≥ 2)\n");
    MPI_Finalize();
    return 0;
  }
  torch::set_num_threads(1);
  {
    const common::TrainingGroup group(rank, size, [&](const common::RendezvousAddress& mine) { return share(mine, rank); });
    graph::GraceEncoder encoder(graph::GraceConfig{});
    std::vector<torch::Tensor> grace = encoder->parameters();
    std::int64_t grace_values = 0;
    for (auto& p : grace) {
      p.mutable_grad() = torch::ones_like(p);
      grace_values += p.numel();
    }
    if (rank == 0) std::printf("ranks %d; all-reduce (sum_gradients), median of 30:\n", size);
    const double t = median_seconds(group, grace, 30);
    if (rank == 0) std::printf("  GRACE's parameters: %lld floats (%.2f MB): %.3f ms\n", static_cast<long long>(grace_values), grace_values * 4e-6, t * 1e3);
    for (std::int64_t n : {10000LL, 100000LL, 1000000LL, 10000000LL}) {
      torch::Tensor buffer = torch::zeros({n});
      buffer.mutable_grad() = torch::ones({n});
      const double s = median_seconds(group, {buffer}, n >= 10000000 ? 10 : 30);
      if (rank == 0) std::printf("  %9lld floats (%7.2f MB): %8.3f ms, %.2f GB/s\n", static_cast<long long>(n), n * 4e-6, s * 1e3, n * 4e-9 / s);
    }
  }
  MPI_Finalize();
  return 0;
}
