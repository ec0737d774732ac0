#include "etalon/renderer/frame_pool.h"

#include <gtest/gtest.h>

#include <cstring>

#include "etalon/renderer/render.h"
#include "etalon/renderer/scene_io.h"
#include "etalon/renderer/stage.h"

namespace etalon {
namespace {

constexpr int kRows = 1024, kCols = 1024;  // 12 MiB of CV_32FC3: whole huge-page blocks

TEST(FramePool, AReleasedFrameIsReusedForTheNextOfItsSize) {
  FramePool pool;
  const uchar* first = nullptr;
  {
    const cv::Mat m = pool.Allocate(kRows, kCols, CV_32FC3);
    first = m.data;
    EXPECT_EQ(pool.CachedBytes(), 0u);
  }
  EXPECT_EQ(pool.CachedBytes(), size_t{12} << 20);
  const cv::Mat again = pool.Allocate(kRows, kCols, CV_32FC3);
  EXPECT_EQ(again.data, first);
  EXPECT_EQ(pool.CachedBytes(), 0u);
}

TEST(FramePool, SmallImagesAreNotCached) {
  FramePool pool;
  { const cv::Mat m = pool.Allocate(16, 16, CV_8U); }
  EXPECT_EQ(pool.CachedBytes(), 0u);
}

TEST(FramePool, FramesMayOutliveThePool) {
  cv::Mat big, small;
  {
    FramePool pool;
    big = pool.Allocate(kRows, kCols, CV_32FC3);
    small = pool.Allocate(4, 4, CV_8U);
  }
  big.setTo(cv::Scalar(1, 2, 3));  // still valid memory
  small.setTo(cv::Scalar(7));
  EXPECT_EQ(big.at<cv::Vec3f>(kRows - 1, kCols - 1)[2], 3.f);
  big.release();               // freed, the pool being gone (ASan would see a leak or a use after free)
  small.create(8, 8, CV_16U);  // a header from the pool takes ordinary memory once it is re-created
  EXPECT_EQ(small.rows, 8);
}

TEST(FramePool, RenderingThroughAPoolGivesTheSameBits) {
  SceneDescription d = LoadSceneDescription(ETALON_SOURCE_DIR "/models/scenes/demo.json");
  d.camera.width = 640;  // 4.7 MB of radiance: whole blocks from the pool
  d.camera.height = 640;
  d.settings.samplesPerPixel = 1;
  const Scene s = BuildScene(d);
  FramePool pool;
  RenderOptions pooled;
  pooled.framePool = &pool;
  const RenderOutput plain = Render(s, RenderWindow::Full(s.camera));
  for (int k = 0; k < 2; ++k) {  // the second render reuses the first one's blocks
    const RenderOutput r = Render(s, RenderWindow::Full(s.camera), pooled);
    for (const auto& [a, b] : {std::pair{&plain.radiance, &r.radiance}, std::pair{&plain.normal, &r.normal},
                               std::pair{&plain.depth, &r.depth}, std::pair{&plain.id, &r.id}})
      ASSERT_EQ(std::memcmp(a->data, b->data, a->total() * a->elemSize()), 0);
  }
}

}  // namespace
}  // namespace etalon
