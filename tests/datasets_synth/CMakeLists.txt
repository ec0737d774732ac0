etalon_add_test(NAME datasets_synth_tests LABELS unit
  SOURCES
    photo_chain_test.cpp
    random_parts_test.cpp
    synth_test.cpp
  DEPS etalon::datasets_synth etalon::renderer nlohmann_json::nlohmann_json)
# `synth --povray`: runs the external POV-Ray.
etalon_add_test(NAME datasets_synth_povray_tests LABELS crosscheck SOURCES synth_povray_test.cpp
  DEPS etalon::datasets_synth etalon::renderer)
