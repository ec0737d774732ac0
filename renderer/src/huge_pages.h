// Transparent huge pages (2 MiB) for frame-sized buffers: first-touch page faults of a frame's outputs cost
// as much as tracing it with 4 KiB pages (frame_pool.h).
#pragma once

#include <cstddef>

namespace etalon::detail {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;

// Advises transparent huge pages for the kHugePageBytes-aligned interior of a buffer about to be written
// (nothing where the system has no such advice).
void AdviseHugePages(const void* p, size_t bytes);

}  // namespace etalon::detail
