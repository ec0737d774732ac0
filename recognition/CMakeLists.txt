# Recognition by adaptive references (§6.2).
etalon_add_module(NAME recognition
  SOURCES
    src/conditions.cpp
    src/conditions_writer.cpp
    src/correlation.cpp
    src/evaluation.cpp
    src/photometry.cpp
    src/psf/abel.cpp
    src/psf/edge_detection.cpp
    src/psf/edge_model.cpp
    src/psf/esf.cpp
    src/psf/gaussian_fit.cpp
    src/psf/grey_image.cpp
    src/psf/kernel_fit.cpp
    src/psf/measured_fit.cpp
    src/psf/noise.cpp
    src/psf/psf.cpp
    src/psf/psf_model.cpp
    src/recognizer.cpp
    src/search/azimuth_sweep.cpp
    src/search/candidate_pool.cpp
    src/search/coarse_passes.cpp
    src/search/confirm.cpp
    src/search/hypotheses.cpp
    src/search/instances.cpp
    src/search/reference_match.cpp
    src/search/refine.cpp
    src/search/photometric_fit.cpp
    src/search/search.cpp
    src/search/shape_scale.cpp
  DEPS etalon::pyramid etalon::renderer opencv_imgproc Eigen3::Eigen TBB::tbb fmt::fmt)
