#include "graph/encoder/internal/caching_cpu_allocator.h"

#include <c10/core/Allocator.h>
#include <c10/core/CPUAllocator.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

namespace feasiflow::graph::internal {

namespace {

constexpr std::size_t kAlignment = 64;            // LibTorch's CPU alignment; also the header's size
constexpr std::size_t kSmallest = 64 * 1024;      // smaller blocks go straight to glibc (its tcache serves them)
constexpr std::size_t kCacheLimit = std::size_t{8} << 30;
constexpr int kUncached = -1;

// Size class of bytes ≥ kSmallest: four per power of two; the class's block size is ≥ bytes.
int size_class(std::size_t bytes) {
  int octave = 0;
  while ((kSmallest << (octave + 1)) < bytes) ++octave;
  const std::size_t base = kSmallest << octave;
  const std::size_t quarter = base / 4;
  const auto step = static_cast<int>((bytes - base + quarter - 1) / quarter);  // 0 … 4
  return octave * 5 + step;
}
std::size_t class_bytes(int c) {
  const int octave = c / 5, step = c % 5;
  const std::size_t base = kSmallest << octave;
  return base + static_cast<std::size_t>(step) * (base / 4);
}

struct Cache {
  std::mutex mutex;
  std::vector<std::vector<void*>> free_blocks;  // by class: block starts (header first)
  std::size_t cached_bytes = 0;
};
Cache& cache() {
  static Cache* c = new Cache;  // never destroyed: tensors may be freed during static destruction
  return *c;
}

// The block's header holds its class (kUncached: not kept).
void* allocate_block(std::size_t bytes, int c) {
  void* block = std::aligned_alloc(kAlignment, kAlignment + bytes);
  if (block == nullptr) throw std::bad_alloc();
  std::memcpy(block, &c, sizeof c);
  return block;
}

void release(void* data) {
  if (data == nullptr) return;
  void* block = static_cast<char*>(data) - kAlignment;
  int c = kUncached;
  std::memcpy(&c, block, sizeof c);
  if (c != kUncached) {
    Cache& k = cache();
    const std::lock_guard<std::mutex> lock(k.mutex);
    if (k.cached_bytes + class_bytes(c) <= kCacheLimit) {
      if (k.free_blocks.size() <= static_cast<std::size_t>(c)) k.free_blocks.resize(static_cast<std::size_t>(c) + 1);
      k.free_blocks[static_cast<std::size_t>(c)].push_back(block);
      k.cached_bytes += class_bytes(c);
      return;
    }
  }
  std::free(block);
}

struct CachingCpuAllocator final : c10::Allocator {
  c10::DataPtr allocate(std::size_t bytes) const override {
    if (bytes == 0) return {nullptr, nullptr, &release, c10::Device(c10::DeviceType::CPU)};
    void* block = nullptr;
    if (bytes < kSmallest) {
      block = allocate_block(bytes, kUncached);
    } else {
      const int c = size_class(bytes);
      {
        Cache& k = cache();
        const std::lock_guard<std::mutex> lock(k.mutex);
        if (static_cast<std::size_t>(c) < k.free_blocks.size() && !k.free_blocks[static_cast<std::size_t>(c)].empty()) {
          block = k.free_blocks[static_cast<std::size_t>(c)].back();
          k.free_blocks[static_cast<std::size_t>(c)].pop_back();
          k.cached_bytes -= class_bytes(c);
        }
      }
      if (block == nullptr) block = allocate_block(class_bytes(c), c);
    }
    void* data = static_cast<char*>(block) + kAlignment;
    return {data, data, &release, c10::Device(c10::DeviceType::CPU)};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &release; }
};

}  // namespace

void install_caching_cpu_allocator() {
  static CachingCpuAllocator* allocator = new CachingCpuAllocator;  // lives as long as the tensors it made
  c10::SetCPUAllocator(allocator, 1);
}

}  // namespace feasiflow::graph::internal
