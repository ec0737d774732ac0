add_subdirectory(demo)

add_executable(etalon
  etalon/main.cpp
  etalon/demo_command.cpp
  etalon/render_command.cpp
  etalon/evaluate_command.cpp
  etalon/psf_command.cpp
  etalon/recognize_command.cpp
  etalon/sun_command.cpp
  etalon/synth_command.cpp
  etalon/photo_input.cpp
  etalon/flag_values.cpp
  etalon/progress.cpp
  etalon/search_options.cpp
  etalon/bench_command.cpp)
target_link_libraries(etalon PRIVATE etalon::demo etalon::bench etalon::datasets_synth etalon::recognition etalon::pyramid etalon::renderer opencv_imgproc CLI11::CLI11 fmt::fmt etalon_options)
target_compile_definitions(etalon PRIVATE ETALON_VERSION="${PROJECT_VERSION}")

add_subdirectory(bench)
