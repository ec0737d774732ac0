# Shared build settings and the one helper that adds a module or a test.

add_library(etalon_options INTERFACE)
target_compile_options(etalon_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  # errno is never read: sqrt/pow compile to plain instructions and loops over them vectorise.
  -fno-math-errno
  $<$<BOOL:${ETALON_WERROR}>:-Werror>)
if(ETALON_SANITIZE)
  target_compile_options(etalon_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(etalon_options INTERFACE -fsanitize=address,undefined)
endif()

# etalon_add_module(NAME <name> SOURCES ... DEPS ...)
# A static library whose public headers live in <dir>/include/etalon/<name>/.
function(etalon_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(etalon_${M_NAME} STATIC ${M_SOURCES})
  add_library(etalon::${M_NAME} ALIAS etalon_${M_NAME})
  target_include_directories(etalon_${M_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(etalon_${M_NAME} PUBLIC ${M_DEPS} PRIVATE etalon_options)
endfunction()

# The labels of the test suite (docs/testing.md): every ctest test carries exactly one, so that
# `ctest -L unit` runs the fast deterministic tests only; plain `ctest` still runs them all.
#   unit        fast, deterministic unit and seeded property tests
#   stress      the million-ray stress suites and the other long seeded stress runs
#   crosscheck  the POV-Ray cross-checks (anything that runs the external povray)
#   cli         a project program (etalon, etalon_render_bench) run as a subprocess: exit codes, stderr,
#               output files
set(ETALON_TEST_LABELS unit stress crosscheck cli)

# etalon_add_test(NAME <name> LABELS <label> SOURCES ... DEPS ...)
# One GoogleTest executable; ctest discovers each case and gives it the label (exactly one).
function(etalon_add_test)
  cmake_parse_arguments(T "" "NAME;LABELS" "SOURCES;DEPS" ${ARGN})
  if(NOT T_LABELS IN_LIST ETALON_TEST_LABELS)
    message(FATAL_ERROR "etalon_add_test(${T_NAME}): LABELS must be one of ${ETALON_TEST_LABELS}, not '${T_LABELS}'")
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main etalon_options)
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${T_NAME} PRIVATE
    ETALON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ETALON_BINARY="$<TARGET_FILE:etalon>")
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${T_LABELS})
endfunction()

# etalon_add_test_support(NAME <name> SOURCES ... DEPS ...)
# A static library of test helpers (generators, reference solvers, fixtures) shared by test executables;
# its includes are rooted at tests/ like the tests' own ("renderer/support/ray_comparison.h").
function(etalon_add_test_support)
  cmake_parse_arguments(S "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(${S_NAME} STATIC ${S_SOURCES})
  target_include_directories(${S_NAME} PUBLIC ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${S_NAME} PUBLIC ${S_DEPS} GTest::gtest PRIVATE etalon_options)
endfunction()
