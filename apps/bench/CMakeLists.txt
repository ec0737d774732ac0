# etalon_bench: the run-time-against-error benchmark of `etalon bench` (docs/benchmarks.md) and the
# run-and-score logic it shares with `etalon evaluate`.
add_library(etalon_bench STATIC
  src/run_case.cpp
  src/set_index.cpp
  src/bench_sets.cpp
  src/baselines.cpp
  src/sweep.cpp
  src/report.cpp)
add_library(etalon::bench ALIAS etalon_bench)
target_include_directories(etalon_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(etalon_bench PUBLIC etalon::datasets_synth etalon::recognition etalon::pyramid etalon::renderer
                      opencv_core opencv_imgproc nlohmann_json::nlohmann_json TBB::tbb fmt::fmt
                      PRIVATE etalon_options)
target_compile_definitions(etalon_bench PRIVATE
  ETALON_BENCH_LANDMARK_MODEL="${PROJECT_SOURCE_DIR}/models/landmarks/bench_hangar.json")

# etalon_render_bench: the renderer against POV-Ray 3.7 (docs/benchmarks.md), with the exporter that the
# cross-check tests and `etalon synth --povray` use (datasets_synth/povray_export.h).
add_executable(etalon_render_bench render_bench/render_bench.cpp render_bench/bench_scene.cpp render_bench/kernel_bench.cpp)
target_link_libraries(etalon_render_bench PRIVATE etalon::renderer etalon::datasets_synth CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                      opencv_core etalon_options)

# etalon_stage_bench: what building the stage once per photo saves per reference (Google Benchmark).
find_package(benchmark REQUIRED)
add_executable(etalon_stage_bench stage_bench.cpp)
target_link_libraries(etalon_stage_bench PRIVATE etalon::renderer benchmark::benchmark nlohmann_json::nlohmann_json
                      etalon_options)
target_compile_definitions(etalon_stage_bench PRIVATE ETALON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
