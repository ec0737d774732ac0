# The photo pyramid and coarse-to-fine reference synthesis (§6.2.3).
etalon_add_module(NAME pyramid
  SOURCES
    src/image_pyramid.cpp
    src/reference.cpp
    src/reference_synthesis.cpp
  DEPS etalon::renderer opencv_imgproc TBB::tbb)
