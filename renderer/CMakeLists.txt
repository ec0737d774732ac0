etalon_add_module(NAME renderer
  SOURCES
    src/atmosphere.cpp
    src/bvh.cpp
    src/camera.cpp
    src/camera_physics.cpp
    src/clouds.cpp
    src/csg.cpp
    src/patch.cpp
    src/primitive.cpp
    src/json_values.cpp
    src/material_io.cpp
    src/model_io.cpp
    src/ray_tree.cpp
    src/render.cpp
    src/scene.cpp
    src/scene_io.cpp
    src/scene_lighting.cpp
    src/shapes.cpp
    src/span.cpp
    src/stage.cpp
    src/sun_from_json.cpp
    src/sun_position.cpp
    src/texture.cpp
  DEPS etalon::core glm::glm fmt::fmt TBB::tbb opencv_core)
