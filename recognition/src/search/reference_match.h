// Correlating one reference with one level of the photo's pyramid, over the placements whose model origin
// falls inside a region (§6.2: OpenCV matchTemplate, the global maximum over positions).
#pragma once

#include <atomic>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "etalon/core/math.h"
#include "etalon/pyramid/reference.h"

namespace etalon::search {

// Work counters summed over the search's threads.
struct WorkCounters {
  std::atomic<std::int64_t> renderNs{0}, correlateNs{0}, references{0}, rays{0}, raysSaved{0};
};

struct Match {
  double score = 0;
  Vec2 origin_px{0.0};  // full-resolution image position of the model origin
};

// Correlates a level-`level` reference with the photo's level for every placement whose model origin falls
// inside `originRegion` (full-resolution px) and returns the best `maxPeaks` placements, best first.
// Placements that would push the template over the photo's border are searched with a cut template (the
// part inside the photo), as long as it keeps 60 % of the object. `corrOut` (optional) receives the whole
// template's correlation map. `photoSupport` (optional, CV_8U, the level's size): the photo's pixels that
// may take part — with known fixed content, all but it and its shadow; the reference's own fixed content
// (Reference::fixedMask) is then left out too (CorrelateNormedMasked). `supportMargin` ≥ 0 (level px):
// the template takes part only on its own support — object ∪ shadow (Reference::mask) grown by that many
// pixels — so that what lies around the part in the photo (belt texture, clutter, a neighbour) is not
// compared with the reference's plain belt; < 0: the whole template window.
struct MatchSupport {
  const cv::Mat* photo = nullptr;
  int margin = -1;
};
std::vector<Match> MatchReference(const Reference& ref, const cv::Mat& photoLevel, int level,
                                  const cv::Rect2d& originRegion, int maxPeaks, WorkCounters& counters,
                                  cv::Mat* corrOut = nullptr, const MatchSupport& support = {});

}  // namespace etalon::search
