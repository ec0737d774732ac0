# The etalon program run as a subprocess (ETALON_BINARY): bad input, exit codes, output files.
etalon_add_test(NAME apps_tests LABELS cli SOURCES render_cli_test.cpp recognize_cli_test.cpp evaluate_cli_test.cpp DEPS etalon::renderer opencv_imgproc nlohmann_json::nlohmann_json)
add_dependencies(apps_tests etalon)
# The applications (apps/demo): tiny streams of both demos, and `etalon demo` on bad input.
etalon_add_test(NAME demo_tests LABELS cli SOURCES demo_test.cpp DEPS etalon::demo)
add_dependencies(demo_tests etalon)

# etalon bench: the library's units, and the command as a smoke run (--quick at its smallest) and on bad input.
etalon_add_test(NAME bench_tests LABELS cli SOURCES bench_report_test.cpp bench_cli_test.cpp
                DEPS etalon::bench nlohmann_json::nlohmann_json)
target_include_directories(bench_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(bench_tests etalon)
