# Tests mirror the source tree: tests/<module>/<unit>_test.cpp tests <module>/src/<unit>.cpp.
# The POV-Ray exporter/runner of the cross-check tests is datasets_synth/include/etalon/datasets_synth/povray_export.h
# (also behind `etalon synth --povray`).

add_subdirectory(core)
add_subdirectory(renderer)

# Renderer benchmark smoke run (apps/bench): exit status only, never a timed assertion.
if(TARGET etalon_render_bench)
  add_test(NAME render_bench_smoke
           COMMAND $<TARGET_FILE:etalon_render_bench> --quick --out ${CMAKE_BINARY_DIR}/render_bench_smoke)
  set_tests_properties(render_bench_smoke PROPERTIES TIMEOUT 600 LABELS cli)
endif()
add_subdirectory(apps)
add_subdirectory(recognition)
add_subdirectory(datasets_synth)
add_subdirectory(pyramid)
