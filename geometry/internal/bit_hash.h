// BitHash: a hash of values by their exact bits, for the memos that key answers by poses bit for
// bit (swept collisions, surface contacts). FNV-1a's step with a shift, so that the low bits an
// unordered_map uses depend on every input bit.
#pragma once

#include <cstdint>
#include <cstring>

namespace feasiflow::geometry::internal {

struct BitHash {
  std::uint64_t value = 1469598103934665603ULL;

  void add(std::uint64_t bits) {
    value = (value ^ bits) * 1099511628211ULL;
    value ^= value >> 29;
  }
  void add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
};

}  // namespace feasiflow::geometry::internal
