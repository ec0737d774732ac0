etalon_add_test(NAME recognition_tests LABELS unit
  SOURCES
    correlation_test.cpp
    psf_test.cpp
    recognizer_test.cpp
  DEPS etalon::recognition etalon::pyramid etalon::renderer)
