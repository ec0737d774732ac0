# The etalon program run as a subprocess (ETALON_BINARY): bad input, exit codes, output files.
etalon_add_test(NAME apps_tests SOURCES render_cli_test.cpp ../support/run_etalon.cpp DEPS etalon::renderer)
target_include_directories(apps_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(apps_tests etalon)

# etalon bench: the library's units, and the command as a smoke run (--quick at its smallest) and on bad input.
etalon_add_test(NAME bench_tests SOURCES bench_report_test.cpp bench_cli_test.cpp ../support/run_etalon.cpp
                DEPS etalon::bench nlohmann_json::nlohmann_json)
target_include_directories(bench_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(bench_tests etalon)
