// The code half of the Blender Python script that the Cycles export writes (private to datasets_synth); the
// data half is the SCENE dictionary that cycles_export.cpp puts before it.
#pragma once

namespace etalon::cycles {

// Python 3 for Blender 3.4: builds the scene from SCENE, renders it with Cycles, writes the two EXR files. It
// defines main(); on a failure it prints "etalon-cycles: error: ..." and exits with status 3.
const char* CyclesRuntimeScript();

}  // namespace etalon::cycles
