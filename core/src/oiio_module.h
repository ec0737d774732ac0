// The C interface of libetalon_oiio.so, the one part of etalon linked to OpenImageIO. image_io.cpp loads it
// with dlopen on the first image that the light PNG/JPEG path (image_codecs.h) does not take — TIFF, EXR,
// HDR, PNG with alpha, CMYK JPEG, float data to PNG, ... — so that OpenImageIO's ~260 shared libraries are
// loaded only by processes that need them. A plain C interface: no C++ types cross the boundary.
#pragma once

#include <cstddef>

extern "C" {

// Version of this interface; image_io refuses a module that reports another.
#define ETALON_OIIO_ABI 2

enum EtalonOiioStatus {
  kEtalonOiioOk = 0,
  kEtalonOiioCannotOpen = 1,  // read: no reader took the file / write: no writer for the format
  kEtalonOiioEmpty = 2,       // read: zero width, height or channels
  kEtalonOiioFailed = 3       // read: the pixels could not be read (corrupt) / write: open, write or close failed
};

struct EtalonOiioImage {
  int width, height, channels;
  int bits;       // 8, 16 (integer files) or 32 (everything else)
  float* pixels;  // width × height × channels, OpenImageIO's float conversion (integers scaled to [0, 1]);
                  // allocated by the module, released with etalon_oiio_free
};

struct EtalonOiioApi {
  int abi;  // ETALON_OIIO_ABI
  // read refuses (kEtalonOiioFailed) an image over kMaxImagePixels or kMaxImageBytes before allocating it; the
  // caller checks the size from info first (with its own message), this guards a file changed in between.
  int (*read)(const char* path, EtalonOiioImage* out, char* error, size_t errorSize);
  void (*free)(float* pixels);
  // depth: 8 (uint8), 16 (uint16) or 32 (float); data: height × width × channels, rows contiguous.
  int (*write)(const char* path, int width, int height, int channels, int depth, const void* data, char* error,
               size_t errorSize);
  // The header alone (OpenImageIO's open reads no pixel): out->pixels stays null. The same statuses as read.
  int (*info)(const char* path, EtalonOiioImage* out, char* error, size_t errorSize);
};

// The module's one exported symbol.
const EtalonOiioApi* etalon_oiio_api(void);
typedef const EtalonOiioApi* (*EtalonOiioApiFn)(void);
}
