# etalon_bench: the run-time-against-error benchmark of `etalon bench` (docs/benchmarks.md) and the
# run-and-score logic it shares with `etalon evaluate`.
add_library(etalon_bench STATIC
  src/run_case.cpp
  src/bench_sets.cpp
  src/baselines.cpp
  src/sweep.cpp
  src/report.cpp)
add_library(etalon::bench ALIAS etalon_bench)
target_include_directories(etalon_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etalon_bench PUBLIC etalon::datasets_synth etalon::recognition etalon::pyramid etalon::renderer
                      opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json TBB::tbb fmt::fmt
                      PRIVATE etalon_options)
target_compile_definitions(etalon_bench PRIVATE
  ETALON_BENCH_LANDMARK_MODEL="${PROJECT_SOURCE_DIR}/models/landmarks/bench_hangar.json")

# etalon_render_bench: the renderer against POV-Ray 3.7 (docs/benchmarks.md). The POV-Ray exporter is the
# one the cross-check tests use (tests/support), compiled in so the benchmark builds without the tests.
add_executable(etalon_render_bench
  render_bench.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/povray_export.cpp)
target_include_directories(etalon_render_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(etalon_render_bench PRIVATE etalon::renderer CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      opencv_core etalon_options)
