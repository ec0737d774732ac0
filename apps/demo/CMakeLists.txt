# The two applications of §6.2: the conveyor-robot cell and the landing-approach position fix (docs/demos.md).
etalon_add_module(NAME demo
  SOURCES
    src/conveyor.cpp
    src/demo_common.cpp
    src/landing.cpp
  DEPS etalon::datasets_synth etalon::recognition etalon::pyramid etalon::renderer opencv_core opencv_imgproc
       nlohmann_json::nlohmann_json fmt::fmt)
# The landmark model is found in the source tree whatever the working directory.
target_compile_definitions(etalon_demo PRIVATE ETALON_DEMO_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
