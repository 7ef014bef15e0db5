// TrainingGroup: the processes of one launch (the ranks of `mpirun -n N`) training one model
// together, data-parallel, through LibTorch's distributed package (c10d) with its Gloo backend on
// CPUs. Every process holds the whole model and the whole data; each computes the gradient of its
// share of every batch, sum_gradients() makes every process's gradient the whole batch's, and with
// the same seed every process then takes the same optimiser steps. One process alone is a group of
// one, whose collectives return at once.
#pragma once

#include <torch/types.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace feasiflow::common {

// Where rank 0 serves the group's rendezvous (a c10d TCPStore): its host and port.
struct RendezvousAddress {
  std::string host;
  int port = 0;
};

class TrainingGroup {
 public:
  TrainingGroup();  // one process alone
  ~TrainingGroup();
  TrainingGroup(TrainingGroup&&) noexcept;
  TrainingGroup& operator=(TrainingGroup&&) noexcept;

  // Joins a group of size processes as rank. Rank 0 opens the rendezvous on a free port of this
  // host (MASTER_ADDR in the environment names the host the others reach it by, else this host's
  // name) and passes its address to share_address; every other rank passes an empty address and
  // must get rank 0's back (the launcher's broadcast, e.g. over MPI). The Gloo device is bound to
  // GLOO_SOCKET_IFNAME when set, else to the address this host's name resolves to. Blocks until
  // all size processes have joined (at most timeout_s).
  TrainingGroup(int rank, int size, const std::function<RendezvousAddress(const RendezvousAddress&)>& share_address, double timeout_s = 300.0);

  int rank() const { return rank_; }
  int size() const { return size_; }

  // This process's share [begin, end) of count items: contiguous blocks in rank order, as even as
  // they can be (possibly empty).
  std::pair<std::size_t, std::size_t> share(std::size_t count) const;

  // Sums the gradients of parameters over the group (in place, one flat buffer); a parameter
  // without a gradient counts as zeros.
  void sum_gradients(const std::vector<torch::Tensor>& parameters) const;
  // Sets every process's parameters to rank 0's (in place).
  void broadcast_parameters(const std::vector<torch::Tensor>& parameters) const;
  // The sum of values over the group, element by element (double precision).
  std::vector<double> sum(std::vector<double> values) const;
  // The same in place for count floats (a gradient kept outside LibTorch's tensors).
  void sum_in_place(float* values, std::size_t count) const;

 private:
  struct Impl;
  int rank_ = 0, size_ = 1;
  std::unique_ptr<Impl> impl_;
};

}  // namespace feasiflow::common
