// The process's heap policy for a run that allocates and frees frame-sized buffers at a high rate (the
// photo's grey image, pyramids, references, correlation maps: hundreds per photo).
#pragma once

namespace etalon {

// glibc's malloc serves blocks of more than 128 KiB (a threshold it raises only as far as the largest block
// freed so far) by mmap and returns them to the kernel when freed, and trims the heap's free top beyond
// 128 KiB: every such buffer then costs fresh zero-filled pages, a page fault each 4 KiB. Over a
// recognition that was a quarter of the CPU time (docs/benchmarks.md). This keeps blocks of up to 32 MiB
// (glibc's largest mmap threshold) in the heap and the freed heap mapped, so they are reused. The process's
// resident size then stays at its high-water mark. Call once, at start-up, before the threads begin; a
// no-op where the C library is not glibc. Returns whether the policy was applied.
bool KeepFreedFramesForReuse();

}  // namespace etalon
