etalon_add_test(NAME recognition_tests LABELS unit
  SOURCES
    abel_test.cpp
    correlation_test.cpp
    edge_photo.cpp
    noise_test.cpp
    psf_model_test.cpp
    psf_test.cpp
    recognizer_test.cpp
  DEPS etalon::recognition etalon::pyramid etalon::renderer)
etalon_add_test(NAME recognition_io_tests LABELS unit SOURCES conditions_writer_test.cpp
  DEPS etalon::recognition etalon::datasets_synth etalon::renderer)
