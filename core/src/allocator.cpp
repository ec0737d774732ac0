#include "etalon/core/allocator.h"

#include <cstdlib>  // defines __GLIBC__ (through <features.h>) where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace etalon {

bool KeepFreedFramesForReuse() {
#if defined(__GLIBC__)
  constexpr int kMmapThreshold = 32 << 20;  // glibc's maximum (DEFAULT_MMAP_THRESHOLD_MAX on 64-bit)
  constexpr int kTrimThreshold = 1 << 30;   // freed heap kept mapped up to 1 GiB
  const bool mmapSet = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  const bool trimSet = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  return mmapSet && trimSet;
#else
  return false;
#endif
}

}  // namespace etalon
