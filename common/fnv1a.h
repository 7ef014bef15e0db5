// fnv1a: the 64-bit FNV-1a hash (Fowler–Noll–Vo): each unit XORed in, then a multiplication by
// the FNV prime. One definition for the weight checksums (file_checksum), the seeds of near-miss
// designs and the geometry memos' hash.
#pragma once

#include <cstdint>
#include <string_view>

namespace feasiflow::common {

constexpr std::uint64_t kFnv1aOffsetBasis = 14695981039346656037ULL;
constexpr std::uint64_t kFnv1aPrime = 1099511628211ULL;
// The offset basis with its last digit lost, as the seeds of the near-miss designs were first
// made: they keep it, so that the same designs come from the same data set (it is no FNV-1a basis).
constexpr std::uint64_t kFnv1aTruncatedOffsetBasis = 1469598103934665603ULL;

// One step: the hash of what came before and the next unit (a byte, or a whole 64-bit word).
constexpr std::uint64_t fnv1a_step(std::uint64_t hash, std::uint64_t unit) { return (hash ^ unit) * kFnv1aPrime; }

// The hash of bytes, starting from basis.
constexpr std::uint64_t fnv1a(std::string_view bytes, std::uint64_t basis = kFnv1aOffsetBasis) {
  std::uint64_t hash = basis;
  for (const char c : bytes) hash = fnv1a_step(hash, static_cast<unsigned char>(c));
  return hash;
}

}  // namespace feasiflow::common
