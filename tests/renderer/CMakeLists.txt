# The stress tests' library (tests/renderer/support/): the long-double reference solvers, the random test
# primitives and scenes, the ray comparison and its statistics, the analytic cube grid.
etalon_add_test_support(NAME renderer_test_support
  SOURCES
    support/cube_grid.cpp
    support/random_scene.cpp
    support/ray_comparison.cpp
    support/reference_primitive.cpp
    support/stress_case.cpp
    support/stress_scene.cpp
    support/stress_stats.cpp
  DEPS etalon::renderer)

# OpenCV's calibration module is the independent check of the lens distortion model (cv::projectPoints,
# cv::initUndistortRectifyMap); the library itself never links it.
find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)
etalon_add_test(NAME renderer_tests LABELS unit
  SOURCES
    camera_test.cpp
    csg_test.cpp
    frame_pool_test.cpp
    lens_distortion_test.cpp
    primitive_test.cpp
    render_test.cpp
    patch_test.cpp
    span_test.cpp
    special_rays_test.cpp
    sun_position_test.cpp
  DEPS etalon::renderer renderer_test_support nlohmann_json::nlohmann_json opencv_calib3d opencv_imgproc)
etalon_add_test(NAME renderer_stress_tests LABELS stress
  SOURCES
    stress_cube_grid_test.cpp
    stress_degenerate_render_test.cpp
    stress_near_degenerate_test.cpp
    stress_primitive_test.cpp
    stress_random_scene_test.cpp
  DEPS etalon::renderer renderer_test_support)
etalon_add_test(NAME renderer_povray_tests LABELS crosscheck SOURCES povray_crosscheck_test.cpp
  DEPS etalon::renderer etalon::datasets_synth opencv_imgproc nlohmann_json::nlohmann_json)
etalon_add_test(NAME renderer_io_tests LABELS unit SOURCES scene_io_test.cpp scene_writer_test.cpp DEPS etalon::renderer)
etalon_add_test(NAME renderer_texture_tests LABELS unit SOURCES texture_test.cpp DEPS etalon::renderer)
etalon_add_test(NAME renderer_physics_tests LABELS unit SOURCES physics_test.cpp
  DEPS etalon::renderer nlohmann_json::nlohmann_json)
etalon_add_test(NAME renderer_optics_tests LABELS unit SOURCES optics_test.cpp clouds_test.cpp
  DEPS etalon::renderer nlohmann_json::nlohmann_json)
