#include "etalon/renderer/frame_pool.h"

#include <cstdlib>
#include <mutex>
#include <new>
#include <utility>
#include <vector>

#include "huge_pages.h"

namespace etalon {

using detail::kHugePageBytes;

// The allocator behind the pool's images. cv::UMatData keeps a pointer to it, so it lives until both the
// pool (Orphan) and the last image it allocated (deallocate) are gone.
class FramePool::Blocks final : public cv::MatAllocator {
 public:
  ~Blocks() override {
    for (const auto& [p, cap] : free_) std::free(p);
  }

  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step, cv::AccessFlag,
                         cv::UMatUsageFlags) const override {
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP)
          total = step[i];
        else
          step[i] = total;
      }
      total *= static_cast<size_t>(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = total;
    if (data0) {
      u->data = u->origdata = static_cast<uchar*>(data0);
      u->flags |= cv::UMatData::USER_ALLOCATED;
    } else {
      u->data = u->origdata = Take(total);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    ++live_;
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }
  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) Give(u->origdata, u->size);
    delete u;
    bool last = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      --live_;
      last = orphaned_ && live_ == 0;
    }
    if (last) delete this;  // the pool went first: nothing refers to the allocator any more
  }

  // The pool is gone: its cache is freed now, the blocks of live images when they go.
  void Orphan() {
    bool last = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      orphaned_ = true;
      for (const auto& [p, cap] : free_) std::free(p);
      free_.clear();
      cached_ = 0;
      last = live_ == 0;
    }
    if (last) delete this;
  }

  size_t CachedBytes() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return cached_;
  }

 private:
  static constexpr size_t kPoolBytes = size_t{256} << 20;
  static size_t Capacity(size_t bytes) { return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes; }

  uchar* Take(size_t bytes) const {
    if (bytes < kHugePageBytes) return static_cast<uchar*>(cv::fastMalloc(bytes));
    const size_t cap = Capacity(bytes);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (size_t i = 0; i < free_.size(); ++i)
        if (free_[i].second == cap) {
          uchar* p = free_[i].first;
          cached_ -= cap;
          free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(i));
          return p;
        }
    }
    void* p = nullptr;
    if (posix_memalign(&p, kHugePageBytes, cap) != 0 || !p) throw std::bad_alloc();
    detail::AdviseHugePages(p, cap);
    return static_cast<uchar*>(p);
  }
  void Give(uchar* p, size_t bytes) const {
    if (bytes < kHugePageBytes) {
      cv::fastFree(p);
      return;
    }
    const size_t cap = Capacity(bytes);
    const std::lock_guard<std::mutex> lock(mutex_);
    if (orphaned_) {
      std::free(p);
      return;
    }
    free_.emplace_back(p, cap);
    cached_ += cap;
    while (cached_ > kPoolBytes) {  // drop the oldest
      cached_ -= free_.front().second;
      std::free(free_.front().first);
      free_.erase(free_.begin());
    }
  }

  mutable std::mutex mutex_;
  mutable std::vector<std::pair<uchar*, size_t>> free_;
  mutable size_t cached_ = 0;
  mutable size_t live_ = 0;  // cv::UMatData handed out and not yet deallocated
  bool orphaned_ = false;
};

FramePool::FramePool() : blocks_(new Blocks) {}

FramePool::~FramePool() { blocks_->Orphan(); }

cv::Mat FramePool::Allocate(int rows, int cols, int type) {
  cv::Mat m;
  m.allocator = blocks_;
  m.create(rows, cols, type);
  // The image's data releases through its own UMatData; a later create() on this header (another size)
  // takes ordinary memory, so it never needs the pool to be alive.
  m.allocator = nullptr;
  return m;
}

size_t FramePool::CachedBytes() const { return blocks_->CachedBytes(); }

}  // namespace etalon
