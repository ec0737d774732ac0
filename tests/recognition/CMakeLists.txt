etalon_add_test(NAME recognition_tests LABELS unit
  SOURCES
    abel_test.cpp
    conditions_test.cpp
    correlation_test.cpp
    edge_photo.cpp
    evaluation_test.cpp
    noise_test.cpp
    psf_model_test.cpp
    psf_test.cpp
    recognizer_test.cpp
  DEPS etalon::recognition etalon::pyramid etalon::renderer)
etalon_add_test(NAME recognition_io_tests LABELS unit SOURCES conditions_writer_test.cpp
  DEPS etalon::recognition etalon::datasets_synth etalon::renderer)
# The search's private steps (recognition/src/search), tested through their own headers.
etalon_add_test(NAME recognition_search_tests LABELS unit SOURCES search/shape_scale_test.cpp
  search/photometric_fit_test.cpp
  DEPS etalon::recognition etalon::renderer)
target_include_directories(recognition_search_tests PRIVATE ${PROJECT_SOURCE_DIR}/recognition/src/search)
