etalon_add_test(NAME datasets_synth_tests LABELS unit
  SOURCES
    capture_perturbation_test.cpp
    cycles_export_test.cpp
    photo_chain_test.cpp
    random_parts_test.cpp
    synth_scenes_test.cpp
    synth_test.cpp
  DEPS etalon::datasets_synth etalon::renderer nlohmann_json::nlohmann_json)
# `synth --povray`: runs the external POV-Ray.
etalon_add_test(NAME datasets_synth_povray_tests LABELS crosscheck SOURCES synth_povray_test.cpp
  DEPS etalon::datasets_synth etalon::renderer)
# The Cycles export's geometry against etalon's id images, and `synth --cycles`: runs the external Blender.
etalon_add_test(NAME datasets_synth_cycles_tests LABELS crosscheck SOURCES cycles_crosscheck_test.cpp synth_cycles_test.cpp
  DEPS etalon::datasets_synth etalon::renderer nlohmann_json::nlohmann_json)
