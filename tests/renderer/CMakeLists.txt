etalon_add_test(NAME renderer_tests
  SOURCES
    camera_test.cpp
    csg_test.cpp
    frame_pool_test.cpp
    primitive_test.cpp
    render_test.cpp
    patch_test.cpp
    span_test.cpp
    sun_position_test.cpp
  DEPS etalon::renderer nlohmann_json::nlohmann_json)
etalon_add_test(NAME renderer_stress_tests SOURCES stress_primitive_test.cpp stress_scene_test.cpp DEPS etalon::renderer)
etalon_add_test(NAME renderer_povray_tests SOURCES povray_crosscheck_test.cpp
  DEPS etalon::renderer etalon::datasets_synth opencv_imgproc nlohmann_json::nlohmann_json)
etalon_add_test(NAME renderer_io_tests SOURCES scene_io_test.cpp DEPS etalon::renderer)
etalon_add_test(NAME renderer_texture_tests SOURCES texture_test.cpp DEPS etalon::renderer)
etalon_add_test(NAME renderer_physics_tests SOURCES physics_test.cpp DEPS etalon::renderer nlohmann_json::nlohmann_json)
etalon_add_test(NAME renderer_optics_tests SOURCES optics_test.cpp clouds_test.cpp DEPS etalon::renderer nlohmann_json::nlohmann_json)
