etalon_add_test(NAME pyramid_tests LABELS unit
  SOURCES
    image_pyramid_test.cpp
    reference_test.cpp
    reference_synthesis_test.cpp
  DEPS etalon::pyramid etalon::renderer)
