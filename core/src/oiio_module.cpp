// libetalon_oiio.so: image I/O through OpenImageIO for image_io.cpp (see oiio_module.h).
#include "oiio_module.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "etalon/core/limits.h"

namespace {

int Fail(int status, const std::string& message, char* error, size_t errorSize) {
  if (error && errorSize > 0) std::snprintf(error, errorSize, "%s", message.c_str());
  return status;
}

// Opens `path` and fills `out` from its header; nullptr (and the status in *status) when it fails.
std::unique_ptr<OIIO::ImageInput> Open(const char* path, EtalonOiioImage* out, int* status, char* error,
                                       size_t errorSize) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    *status = Fail(kEtalonOiioCannotOpen, OIIO::geterror(), error, errorSize);
    return nullptr;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    *status = Fail(kEtalonOiioEmpty, "", error, errorSize);
    return nullptr;
  }
  out->width = spec.width;
  out->height = spec.height;
  out->channels = spec.nchannels;
  out->bits = spec.format == OIIO::TypeDesc::UINT8 ? 8 : spec.format == OIIO::TypeDesc::UINT16 ? 16 : 32;
  out->pixels = nullptr;
  *status = kEtalonOiioOk;
  return in;
}

int Info(const char* path, EtalonOiioImage* out, char* error, size_t errorSize) {
  int status = kEtalonOiioOk;
  Open(path, out, &status, error, errorSize);
  return status;
}

int Read(const char* path, EtalonOiioImage* out, char* error, size_t errorSize) {
  int status = kEtalonOiioOk;
  auto in = Open(path, out, &status, error, errorSize);
  if (!in) return status;
  const OIIO::ImageSpec& spec = in->spec();
  const size_t pixels = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height);
  const size_t n = pixels * static_cast<size_t>(spec.nchannels);
  if (pixels > static_cast<size_t>(etalon::kMaxImagePixels) ||
      n * sizeof(float) > static_cast<size_t>(etalon::kMaxImageBytes))
    return Fail(kEtalonOiioFailed, "image too large", error, errorSize);
  out->pixels = static_cast<float*>(std::malloc(n * sizeof(float)));
  if (!out->pixels) return Fail(kEtalonOiioFailed, "out of memory", error, errorSize);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out->pixels)) {
    std::free(out->pixels);
    out->pixels = nullptr;
    return Fail(kEtalonOiioFailed, in->geterror(), error, errorSize);
  }
  in->close();
  return kEtalonOiioOk;
}

void Free(float* pixels) { std::free(pixels); }

int Write(const char* path, int width, int height, int channels, int depth, const void* data, char* error,
          size_t errorSize) {
  const OIIO::TypeDesc type = depth == 8    ? OIIO::TypeDesc::UINT8
                              : depth == 16 ? OIIO::TypeDesc::UINT16
                                            : OIIO::TypeDesc::FLOAT;
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return Fail(kEtalonOiioCannotOpen, "no image writer for this format", error, errorSize);
  OIIO::ImageSpec spec(width, height, channels, type);
  const std::string p(path);
  if (p.size() >= 4 && p.compare(p.size() - 4, 4, ".exr") == 0) spec.attribute("compression", "zip");
  if (!out->open(path, spec)) return Fail(kEtalonOiioFailed, out->geterror(), error, errorSize);
  if (!(out->write_image(type, data) && out->close()))
    return Fail(kEtalonOiioFailed, out->geterror(), error, errorSize);
  return kEtalonOiioOk;
}

const EtalonOiioApi kApi = {ETALON_OIIO_ABI, Read, Free, Write, Info};

}  // namespace

extern "C" __attribute__((visibility("default"))) const EtalonOiioApi* etalon_oiio_api(void) { return &kApi; }
