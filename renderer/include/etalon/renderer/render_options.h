// How a render is run. Nothing here changes the output: the same bits for any thread count.
#pragma once

namespace etalon {

struct RenderOptions {
  int threads = 0;  // 0: all cores
};

}  // namespace etalon
