# Seeded synthetic photos with ground truth (docs/datasets.md).
etalon_add_module(NAME datasets_synth
  SOURCES
    src/capture_perturbation.cpp
    src/case_lens.cpp
    src/case_render.cpp
    src/cycles_export.cpp
    src/cycles_export_mesh.cpp
    src/cycles_export_run.cpp
    src/cycles_export_script.cpp
    src/distractors.cpp
    src/external_process.cpp
    src/framing.cpp
    src/part_csg.cpp
    src/part_families_arms.cpp
    src/part_families_bars.cpp
    src/part_families_plates.cpp
    src/part_features.cpp
    src/part_shape.cpp
    src/photo_chain.cpp
    src/povray_export.cpp
    src/primitive_shapes.cpp
    src/random_parts.cpp
    src/scene_layout.cpp
    src/sun_sampling.cpp
    src/synth.cpp
    src/synth_io.cpp
  DEPS etalon::renderer opencv_core opencv_imgproc nlohmann_json::nlohmann_json TBB::tbb fmt::fmt)
# The bank used when no models are given: the source tree's models/parts ($ETALON_MODELS_DIR overrides it).
target_compile_definitions(etalon_datasets_synth PRIVATE
  ETALON_DEFAULT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models/parts")
