etalon_add_test(NAME core_tests LABELS unit
  SOURCES
    allocator_test.cpp
    atomic_file_test.cpp
    colour_test.cpp
    datetime_test.cpp
    gaussian_test.cpp
    geometry2d_test.cpp
    image_io_test.cpp
    json_reader_test.cpp
    rng_test.cpp
  DEPS etalon::core)
