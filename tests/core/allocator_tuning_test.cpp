// The programs that run graphs (this test binary links handflow_allocator_tuning, as the handflow
// binary and the benchmarks do) serve image-sized blocks from the heap rather than from fresh
// mappings (tune_allocator(), core/mat.hpp); the library alone leaves glibc's settings alone.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>

#include "core/mat.hpp"

namespace hf {
namespace {

// Mapped blocks glibc holds right after allocating `bytes` (then freed).
void* volatile g_block;  // keeps the compiler from dropping the malloc/free pair
int mapped_blocks_for(size_t bytes) {
  g_block = std::malloc(bytes);
  const int n = static_cast<int>(mallinfo2().hblks);
  std::free(g_block);
  return n;
}

TEST(AllocatorTuning, AMegabyteComesFromTheHeapInAProgramThatOptsIn) {
  if (const char* e = std::getenv("HANDFLOW_MALLOC"); e && std::string(e) == "default")
    GTEST_SKIP() << "HANDFLOW_MALLOC=default";
  const int before = mallinfo2().hblks;
  EXPECT_EQ(mapped_blocks_for(1 << 20), before);        // 1 MiB: heap
  EXPECT_EQ(mapped_blocks_for(100 << 20), before + 1);  // 100 MiB: beyond 32 MiB, mapped
}

}  // namespace
}  // namespace hf
