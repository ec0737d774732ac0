etalon_add_module(NAME renderer
  SOURCES
    src/atmosphere.cpp
    src/bvh.cpp
    src/camera.cpp
    src/camera_physics.cpp
    src/clouds.cpp
    src/csg.cpp
    src/datetime.cpp
    src/error.cpp
    src/image_codecs.cpp
    src/image_io.cpp
    src/json_reader.cpp
    src/patch.cpp
    src/primitive.cpp
    src/ray_tree.cpp
    src/render.cpp
    src/scene.cpp
    src/scene_io.cpp
    src/shapes.cpp
    src/span.cpp
    src/sun_from_json.cpp
    src/sun_position.cpp
    src/texture.cpp
  DEPS glm::glm nlohmann_json::nlohmann_json fmt::fmt TBB::tbb opencv_core)
target_link_libraries(etalon_renderer PRIVATE PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})

# OpenImageIO behind a C interface (src/oiio_module.h), dlopen'ed by image_io.cpp on the first image that
# the PNG/JPEG path does not take. Built beside the etalon executable, where image_io looks first.
add_library(etalon_oiio MODULE src/oiio_module.cpp)
target_link_libraries(etalon_oiio PRIVATE OpenImageIO::OpenImageIO etalon_options)
set_target_properties(etalon_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      CXX_VISIBILITY_PRESET hidden)
add_dependencies(etalon_renderer etalon_oiio)
set_source_files_properties(src/image_io.cpp PROPERTIES
  COMPILE_DEFINITIONS "ETALON_OIIO_MODULE_PATH=\"$<TARGET_FILE:etalon_oiio>\"")
