// ScopedTorchSeed: seeded LibTorch randomness that leaves the process's random state as it found
// it. LibTorch draws weight initialisations, shuffles and noise from one process-wide generator;
// a trainer that called torch::manual_seed would change what every later caller draws. This
// seeds that generator for the guard's lifetime and restores its earlier state afterwards, so the
// same seed gives the same numbers and the caller's own sequence is untouched.
// Header-only and internal (not installed), for the modules that link LibTorch (the encoder, the flows).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <mutex>

namespace feasiflow::common {

class ScopedTorchSeed {
 public:
  explicit ScopedTorchSeed(std::uint64_t seed) : generator_(at::globalContext().defaultGenerator(at::DeviceType::CPU)) {
    std::lock_guard<std::mutex> lock(generator_.mutex());
    saved_ = generator_.get_state();
    generator_.set_current_seed(seed);
  }
  ~ScopedTorchSeed() {
    std::lock_guard<std::mutex> lock(generator_.mutex());
    generator_.set_state(saved_);
  }
  ScopedTorchSeed(const ScopedTorchSeed&) = delete;
  ScopedTorchSeed& operator=(const ScopedTorchSeed&) = delete;

 private:
  at::Generator generator_;
  at::Tensor saved_;
};

}  // namespace feasiflow::common
