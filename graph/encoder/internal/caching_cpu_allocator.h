// A caching allocator for LibTorch's CPU tensors: blocks of 64 KiB and more are kept, by size
// class (four per power of two), for the next tensor of their class instead of going back to
// glibc. A training step allocates and frees the same few hundred large tensors every time;
// glibc's per-thread arenas map and unmap them (a page fault in every third sample of a GRACE step
// on a second thread), while a kept block is reused warm by whichever thread asks. The cache holds
// at most 8 GiB; above that a freed block goes back to glibc.
#pragma once

namespace feasiflow::graph::internal {

// Makes it LibTorch's CPU allocator for the rest of the process (tensors made before keep theirs).
void install_caching_cpu_allocator();

}  // namespace feasiflow::graph::internal
