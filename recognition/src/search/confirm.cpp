// The full-resolution confirmation with sample reuse (fig. 6.2.4a): the reference at the candidate's pose
// is synthesised coarse to fine from level min(L, 2) down to 0, every level reusing the coarser one's node
// samples and interpolating where four coarse corners agree (pyramid/reference_synthesis.h).
#include <algorithm>

#include "etalon/pyramid/reference_synthesis.h"
#include "search.h"

namespace etalon::search {

void Search::ConfirmAt(Candidate& c, double radius_px) {
  const auto g = GroundPointAt(stage_.camera, groundZ_, c.position_px);
  if (!g) {
    c.score = -1;
    return;
  }
  const auto t0 = Clock::now();
  ReferenceRequest rq;
  rq.stage = &stage_;
  rq.model = &ModelOf(c.model);
  rq.pose = Pose{*g, c.azimuth_deg};
  rq.psfSigma_px = psfSigma_px_;
  rq.margin_px = 3;
  rq.skyTwin = fitLight_;  // the sky-only twin from the same node samples (photometric_fit.h)
  rq.carried = carried_;
  ReferenceSynthesizer synthesizer(rq);
  for (int level = std::min(coarsestLevel_, 2); level >= 1; --level) synthesizer.Level(level);
  Reference ref = synthesizer.Level(0);
  MaskFixedShadow(ref, 0);
  counters_.renderNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  counters_.references += 1;
  counters_.rays += synthesizer.raysTraced();
  counters_.raysSaved += synthesizer.raysSaved();
  MatchAndFit(c, ref, 0, radius_px);
}

}  // namespace etalon::search
