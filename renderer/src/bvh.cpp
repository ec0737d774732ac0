#include "etalon/renderer/bvh.h"

#include <algorithm>

namespace etalon {

void Bvh::Build(const std::vector<Bounds3>& boxes, int leafSize) {
  nodes_.clear();
  items_.resize(boxes.size());
  if (boxes.empty()) return;
  std::vector<Vec3> centroids(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    items_[i] = static_cast<std::int32_t>(i);
    centroids[i] = boxes[i].Center();
  }
  nodes_.reserve(2 * boxes.size());
  nodes_.emplace_back();
  BuildRange(boxes, centroids, 0, static_cast<int>(boxes.size()), leafSize, 0, 0);
}

void Bvh::BuildRange(const std::vector<Bounds3>& boxes, std::vector<Vec3>& centroids, int begin, int end, int leafSize,
                     int nodeIndex, int depth) {
  Bounds3 box, cbox;
  for (int i = begin; i < end; ++i) {
    box.Extend(boxes[static_cast<size_t>(items_[static_cast<size_t>(i)])]);
    cbox.Extend(centroids[static_cast<size_t>(items_[static_cast<size_t>(i)])]);
  }
  nodes_[static_cast<size_t>(nodeIndex)].box = box;
  const Vec3 ext = cbox.Diagonal();
  // Depth is capped well below the traversal stack (64) to stay safe with degenerate inputs.
  if (end - begin <= leafSize || depth >= 48 || (ext.x <= 0 && ext.y <= 0 && ext.z <= 0)) {
    nodes_[static_cast<size_t>(nodeIndex)].first = begin;
    nodes_[static_cast<size_t>(nodeIndex)].count = end - begin;
    return;
  }
  const int axis = (ext.x >= ext.y && ext.x >= ext.z) ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int mid = (begin + end) / 2;
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                   [&](std::int32_t a, std::int32_t b) {
                     return centroids[static_cast<size_t>(a)][axis] < centroids[static_cast<size_t>(b)][axis];
                   });
  const int left = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[static_cast<size_t>(nodeIndex)].first = left;
  nodes_[static_cast<size_t>(nodeIndex)].count = 0;
  BuildRange(boxes, centroids, begin, mid, leafSize, left, depth + 1);
  BuildRange(boxes, centroids, mid, end, leafSize, left + 1, depth + 1);
}

}  // namespace etalon
