// BitHash: a hash of values by their exact bits, for the memos that key answers by poses bit for
// bit (swept collisions, surface contacts). FNV-1a's step on whole 64-bit words, then a shift, so
// that the low bits an unordered_map uses depend on every input bit.
#pragma once

#include <cstdint>
#include <cstring>

#include "common/fnv1a.h"

namespace feasiflow::geometry::internal {

struct BitHash {
  std::uint64_t value = common::kFnv1aOffsetBasis;

  void add(std::uint64_t bits) {
    value = common::fnv1a_step(value, bits);
    value ^= value >> 29;
  }
  void add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    add(bits);
  }
};

}  // namespace feasiflow::geometry::internal
