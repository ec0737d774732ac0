# Recognition by adaptive references (§6.2).
etalon_add_module(NAME recognition
  SOURCES
    src/conditions.cpp
    src/correlation.cpp
    src/evaluation.cpp
    src/photometry.cpp
    src/psf.cpp
    src/recognizer.cpp
    src/search/azimuth_sweep.cpp
    src/search/candidate_pool.cpp
    src/search/coarse_passes.cpp
    src/search/confirm.cpp
    src/search/hypotheses.cpp
    src/search/reference_match.cpp
    src/search/refine.cpp
    src/search/search.cpp
  DEPS etalon::pyramid etalon::renderer opencv_imgproc Eigen3::Eigen TBB::tbb fmt::fmt)
