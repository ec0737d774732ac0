# The bottom of the module graph: errors, JSON reading, image I/O and codecs, date and time, colour,
# the seeded RNG, atomic file writing, small planar geometry and the one Gaussian kernel. Every other module depends on it.
etalon_add_module(NAME core
  SOURCES
    src/allocator.cpp
    src/atomic_file.cpp
    src/colour.cpp
    src/datetime.cpp
    src/error.cpp
    src/gaussian.cpp
    src/geometry2d.cpp
    src/image_codecs.cpp
    src/image_io.cpp
    src/json_reader.cpp
    src/rng.cpp
  DEPS glm::glm nlohmann_json::nlohmann_json fmt::fmt opencv_core opencv_imgproc)
target_link_libraries(etalon_core PRIVATE PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})

# OpenImageIO behind a C interface (src/oiio_module.h), dlopen'ed by image_io.cpp on the first image that
# the PNG/JPEG path does not take. Built beside the etalon executable, where image_io looks first.
add_library(etalon_oiio MODULE src/oiio_module.cpp)
target_link_libraries(etalon_oiio PRIVATE OpenImageIO::OpenImageIO etalon_options)
target_include_directories(etalon_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)  # etalon/core/limits.h
set_target_properties(etalon_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      CXX_VISIBILITY_PRESET hidden)
add_dependencies(etalon_core etalon_oiio)
set_source_files_properties(src/image_io.cpp PROPERTIES
  COMPILE_DEFINITIONS "ETALON_OIIO_MODULE_PATH=\"$<TARGET_FILE:etalon_oiio>\"")
