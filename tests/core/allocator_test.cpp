// The heap policy of core/allocator.h: frame-sized blocks come from the heap (not a fresh mmap each) and a
// freed one is handed out again.
#include "etalon/core/allocator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace etalon {

#if defined(__GLIBC__)
TEST(Allocator, FrameSizedBlocksAreServedFromTheHeapAndReused) {
  ASSERT_TRUE(KeepFreedFramesForReuse());
  constexpr size_t kFrame = 640 * 480 * 3 * sizeof(float);  // a colour float photo: 3.7 MB
  const size_t mappedBefore = mallinfo2().hblks;
  void* a = std::malloc(kFrame);
  ASSERT_NE(a, nullptr);
  std::memset(a, 1, kFrame);
  EXPECT_EQ(mallinfo2().hblks, mappedBefore) << "a frame-sized block was mmapped";
  std::free(a);
  const size_t keptAfterFree = mallinfo2().fordblks;
  EXPECT_GE(keptAfterFree, kFrame) << "the freed block was returned to the kernel";
  void* b = std::malloc(kFrame);
  ASSERT_NE(b, nullptr);
  EXPECT_LE(mallinfo2().fordblks + kFrame, keptAfterFree + 4096) << "the next frame did not reuse the freed one";
  std::free(b);
}
#else
TEST(Allocator, IsANoOpWithoutGlibc) { EXPECT_FALSE(KeepFreedFramesForReuse()); }
#endif

}  // namespace etalon
