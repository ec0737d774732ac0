// The resource limits of etalon, one constant each; docs/limits.md lists them with where each is enforced and
// its message. Every limit is checked before the work or the memory it bounds: an input beyond one is
// refused with one line naming the file (exit code 2), never stopped by the kernel's out-of-memory killer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace etalon {

// ---- Images read (photos, textures, the images of POV-Ray and Blender), checked from the file's header
// before any pixel is decoded.
// Pixels in one image: 2^28 = 268 435 456 (16384 x 16384). The largest single-shot camera sensors have
// 100–150 Mpx; the recogniser works on photos of a few Mpx. (libpng's own default allows 10^12 pixels and
// OpenImageIO's 32 GB, far beyond this machine's memory.)
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 28;
// Bytes of the decoded image, all channels as 32-bit floats (etalon's working type): 4 GiB, the float image
// of the largest allowed RGBA image. It matters for files of many channels (multi-layer EXR, TIFF with extra
// samples), which the pixel limit alone does not bound.
inline constexpr std::int64_t kMaxImageBytes = std::int64_t{4} << 30;

// ---- Cameras (and so every rendered and written image): each side, and width x height <= kMaxImagePixels.
inline constexpr int kMaxCameraSide = 32768;

// ---- JSON files (models, scenes, conditions, set indexes, truth files).
inline constexpr std::uintmax_t kMaxJsonBytes = std::uintmax_t{256} << 20;  // 256 MiB
inline constexpr std::size_t kMaxJsonDepth = 256;                           // nested arrays / objects

// ---- Models and scenes.
// CSG nesting: deeper trees are certainly mistakes, and they would exhaust the stack of the recursive tree code.
inline constexpr int kMaxCsgDepth = 256;
// CSG nodes (primitives and operators) in one model: a machined part has tens to hundreds.
inline constexpr int kMaxCsgNodes = 100000;
// Objects in one scene: the id image is 16-bit (0 nothing, 1 ground, 2 + i objects[i]).
inline constexpr int kMaxSceneObjects = 65534;
// Bicubic patches in one bezier_patch surface (its patch index is 15-bit).
inline constexpr int kMaxPatchesPerSurface = 32767;
// Ellipsoids of all clouds of a scene together (the cloud tracer keeps them in a fixed array).
inline constexpr int kMaxCloudEllipsoids = 64;
// The ray tree: render.max_depth, the reflection / refraction depth.
inline constexpr int kMaxRayTreeDepth = 64;
// Samples per pixel (render.samples_per_pixel) and point samples of one extended light (lights[i].samples).
inline constexpr int kMaxSamplesPerPixel = 1024;
inline constexpr int kMaxLightSamples = 4096;

}  // namespace etalon
