cmake_minimum_required(VERSION 3.25)
project(etalon VERSION 0.1.0 DESCRIPTION "Object recognition by adaptive synthesised references" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ETALON_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ETALON_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ETALON_WERROR "Treat warnings as errors" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EtalonHelpers)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
# PNG and JPEG are read and written through libpng / libjpeg directly; OpenImageIO (every other format) is
# linked only into the module libetalon_oiio.so, loaded on first use (core/src/image_io.cpp).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)

add_subdirectory(core)
add_subdirectory(renderer)
add_subdirectory(pyramid)
add_subdirectory(recognition)
add_subdirectory(datasets_synth)
add_subdirectory(apps)

if(ETALON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
