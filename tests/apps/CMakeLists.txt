# The etalon program run as a subprocess (ETALON_BINARY): bad input, exit codes, output files, the help and
# docs/cli.md against it; `etalon bench` as a smoke run (--quick at its smallest).
etalon_add_test(NAME apps_tests LABELS cli
  SOURCES
    bench_cli_test.cpp
    cli_help_test.cpp
    demo_cli_test.cpp
    evaluate_cli_test.cpp
    recognize_cli_test.cpp
    render_cli_test.cpp
    synth_cli_test.cpp
  DEPS etalon::renderer etalon::datasets_synth opencv_imgproc nlohmann_json::nlohmann_json)
add_dependencies(apps_tests etalon)
# The applications (apps/demo): tiny streams of both demos.
etalon_add_test(NAME demo_tests LABELS unit SOURCES demo_test.cpp DEPS etalon::demo)
# etalon bench: the library's units (the report, the sweep, the sets).
etalon_add_test(NAME bench_tests LABELS unit SOURCES bench_report_test.cpp bench_run_case_test.cpp bench_sets_test.cpp DEPS etalon::bench nlohmann_json::nlohmann_json)
# The progress helper of synth, evaluate and bench (apps/etalon/progress.h), with a fake clock.
etalon_add_test(NAME progress_tests LABELS unit
  SOURCES progress_test.cpp ${PROJECT_SOURCE_DIR}/apps/etalon/progress.cpp DEPS fmt::fmt)
target_include_directories(progress_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/etalon)
