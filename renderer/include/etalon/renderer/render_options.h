// How a render is run. Nothing here changes the output: the same bits for any thread count and any pool.
#pragma once

namespace etalon {

class FramePool;

struct RenderOptions {
  int threads = 0;  // 0: all cores
  // The pool that allocates the frame-sized output images (frame_pool.h), owned by a caller that renders
  // many frames of one size; null: fresh memory for each render.
  FramePool* framePool = nullptr;
};

}  // namespace etalon
