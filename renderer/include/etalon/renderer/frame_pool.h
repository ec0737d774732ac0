// A cache of frame-sized image buffers, owned by a caller that renders many frames of one size
// (RenderOptions::framePool).
//
// A render writes its outputs once, into fresh memory; with 4 KiB pages the first-touch faults of a 1024²
// frame's 31 MB cost as much as tracing it (13 µs per fault under virtualisation). A pool's buffers are
// therefore blocks of whole 2 MiB huge pages (transparent huge pages, advised); a block returns to the pool
// when the last cv::Mat using it goes, and is reused by the next image of the same size. At most 256 MiB
// stay cached. Small buffers use OpenCV's allocator.
//
// Thread-safe. Images may outlive their pool: their blocks are then freed when the images go.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>

namespace etalon {

class FramePool {
 public:
  FramePool();
  ~FramePool();
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  // A rows×cols image of `type` whose memory comes from the pool (uninitialised).
  cv::Mat Allocate(int rows, int cols, int type);
  // The bytes held for reuse, of images already released.
  size_t CachedBytes() const;

 private:
  class Blocks;     // the cv::MatAllocator of the pool's images
  Blocks* blocks_;  // deletes itself once the pool and every image it allocated are gone
};

}  // namespace etalon
