etalon_add_module(NAME renderer
  SOURCES
    src/atmosphere.cpp
    src/bvh.cpp
    src/camera.cpp
    src/camera_physics.cpp
    src/clouds.cpp
    src/csg.cpp
    src/frame_pool.cpp
    src/huge_pages.cpp
    src/patch.cpp
    src/primitive.cpp
    src/ray_tree.cpp
    src/render.cpp
    src/scene.cpp
    src/scene_io.cpp
    src/shader.cpp
    src/shadow_rays.cpp
    src/shapes.cpp
    src/shells.cpp
    src/spa_series.cpp
    src/span.cpp
    src/sun_from_json.cpp
    src/sun_position.cpp
    src/texture.cpp
    src/tracer.cpp
  DEPS etalon::core glm::glm fmt::fmt TBB::tbb opencv_core)
