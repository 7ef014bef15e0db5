#include "common/distributed/training_group.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

namespace feasiflow::common {

struct TrainingGroup::Impl {
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

TrainingGroup::TrainingGroup() = default;
TrainingGroup::~TrainingGroup() = default;
TrainingGroup::TrainingGroup(TrainingGroup&&) noexcept = default;
TrainingGroup& TrainingGroup::operator=(TrainingGroup&&) noexcept = default;

namespace {

std::string this_host() {
  if (const char* master = std::getenv("MASTER_ADDR")) return master;
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "127.0.0.1";
  return name;
}

}  // namespace

TrainingGroup::TrainingGroup(int rank, int size, const std::function<RendezvousAddress(const RendezvousAddress&)>& share_address,
                             double timeout_s)
    : rank_(rank), size_(size) {
  if (size < 1 || rank < 0 || rank >= size) throw std::invalid_argument("TrainingGroup: rank " + std::to_string(rank) + " of " + std::to_string(size));
  if (size == 1) return;
  impl_ = std::make_unique<Impl>();
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000.0));
  c10d::TCPStoreOptions options;
  options.timeout = timeout;
  RendezvousAddress address;
  if (rank == 0) {
    // Port 0: the system picks a free one, which the others learn through share_address.
    options.port = 0;
    options.isServer = true;
    options.numWorkers = static_cast<std::size_t>(size);
    options.waitWorkers = false;
    impl_->store = c10::make_intrusive<c10d::TCPStore>("0.0.0.0", options);
    address = {this_host(), impl_->store->getPort()};
    share_address(address);
  } else {
    address = share_address({});
    options.port = static_cast<std::uint16_t>(address.port);
    impl_->store = c10::make_intrusive<c10d::TCPStore>(address.host, options);
  }
  auto gloo = c10d::ProcessGroupGloo::Options::create(timeout);
  const char* interface = std::getenv("GLOO_SOCKET_IFNAME");
  gloo->devices.push_back(interface != nullptr ? c10d::ProcessGroupGloo::createDeviceForInterface(interface)
                                               : c10d::ProcessGroupGloo::createDefaultDevice());
  impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, rank, size, gloo);
}

std::pair<std::size_t, std::size_t> TrainingGroup::share(std::size_t count) const {
  const auto r = static_cast<std::size_t>(rank_), n = static_cast<std::size_t>(size_);
  return {count * r / n, count * (r + 1) / n};
}

void TrainingGroup::sum_gradients(const std::vector<torch::Tensor>& parameters) const {
  if (size_ == 1) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> flat;
  for (const torch::Tensor& p : parameters) flat.push_back(p.grad().defined() ? p.grad().reshape(-1) : torch::zeros({p.numel()}, p.options()));
  std::vector<torch::Tensor> buffer{torch::cat(flat)};
  impl_->group->allreduce(buffer)->wait();
  std::int64_t at = 0;
  for (const torch::Tensor& p : parameters) {
    const torch::Tensor summed = buffer[0].narrow(0, at, p.numel()).view_as(p);
    if (p.grad().defined()) {
      p.mutable_grad().copy_(summed);
    } else {
      p.mutable_grad() = summed.clone();
    }
    at += p.numel();
  }
}

void TrainingGroup::broadcast_parameters(const std::vector<torch::Tensor>& parameters) const {
  if (size_ == 1) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> flat;
  for (const torch::Tensor& p : parameters) flat.push_back(p.detach().reshape(-1));
  std::vector<torch::Tensor> buffer{torch::cat(flat)};
  impl_->group->broadcast(buffer)->wait();
  std::int64_t at = 0;
  for (const torch::Tensor& p : parameters) {
    p.detach().copy_(buffer[0].narrow(0, at, p.numel()).view_as(p));
    at += p.numel();
  }
}

std::vector<double> TrainingGroup::sum(std::vector<double> values) const {
  if (size_ == 1 || values.empty()) return values;
  std::vector<torch::Tensor> buffer{torch::tensor(values, torch::kFloat64)};
  impl_->group->allreduce(buffer)->wait();
  const torch::Tensor& summed = buffer[0];
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = summed[static_cast<std::int64_t>(i)].item<double>();
  return values;
}

void TrainingGroup::sum_in_place(float* values, std::size_t count) const {
  if (size_ == 1 || count == 0) return;
  std::vector<torch::Tensor> buffer{torch::from_blob(values, {static_cast<std::int64_t>(count)}, torch::kFloat32)};
  impl_->group->allreduce(buffer)->wait();
}

}  // namespace feasiflow::common
