#include "etalon/recognition/recognizer.h"

#include "search/search.h"

namespace etalon {

RecognitionResult Recognize(const cv::Mat& photo, int bitDepth, const Conditions& conditions,
                            const std::vector<LoadedModel>& models, const RecognizeOptions& options) {
  search::Search s(photo, bitDepth, conditions, models, options);
  return s.Run();
}

}  // namespace etalon
