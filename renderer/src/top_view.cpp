#include "etalon/renderer/top_view.h"

#include <cmath>

#include "etalon/core/error.h"
#include "etalon/renderer/render.h"

namespace etalon {

TopView RenderTopView(const Model& model, double azimuth_deg, double side_m, double pixel_m, int threads) {
  ETALON_CHECK(side_m > 0 && pixel_m > 0 && side_m / pixel_m < 1e5, "RenderTopView: bad grid");
  // An odd count, so that the origin is a pixel centre.
  const int n = 2 * static_cast<int>(std::ceil(side_m / (2 * pixel_m))) + 1;
  CameraSpec spec;
  spec.model = CameraModel::kOrthographic;
  spec.viewWidth_m = n * pixel_m;
  // Straight down from above the tallest part: the up vector is parallel to the view, so north is up.
  spec.position = Vec3(0, 0, std::max(1.0, 2 * model.bounds.hi.z));
  spec.lookAt = Vec3(0.0);
  spec.width = spec.height = n;
  spec.hfov_deg.reset();
  Scene scene;
  scene.camera = Camera(spec);
  scene.ground.reset();
  scene.AddObject(model, Vec3(0.0), azimuth_deg);
  scene.Finalize();
  RenderOptions options;
  options.threads = threads;
  const VisibleSurfaces seen = TraceVisible(scene, RenderWindow::Full(scene.camera), options);
  TopView view;
  view.pixel_m = pixel_m;
  view.height_m = cv::Mat(n, n, CV_32F, cv::Scalar(0));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const SurfaceSample& s = seen.At(i, j, seen.AovSample());
      if (s.id >= 2) view.height_m.at<float>(i, j) = static_cast<float>(s.p.z);
    }
  return view;
}

int CountDifferentPixels(const TopView& a, const TopView& b, double tolerance_m) {
  ETALON_CHECK(a.height_m.size() == b.height_m.size(), "CountDifferentPixels: the views differ in size");
  cv::Mat diff;
  cv::absdiff(a.height_m, b.height_m, diff);
  return cv::countNonZero(diff > tolerance_m);
}

}  // namespace etalon
