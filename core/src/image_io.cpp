#include "etalon/core/image_io.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <utility>
#include <vector>

#include "etalon/core/atomic_file.h"
#include "etalon/core/colour.h"
#include "etalon/core/error.h"
#include "image_codecs.h"
#include "oiio_module.h"

namespace etalon {

std::string ExtensionOf(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

cv::Mat EncodeDisplay(const cv::Mat& rad, double exposure, int bits) {
  ETALON_CHECK(rad.type() == CV_32FC3, "EncodeDisplay expects CV_32FC3");
  ETALON_CHECK(bits == 8 || bits == 16, "bits must be 8 or 16");
  // A 4096-entry table of the sRGB curve over [0, 1], interpolated: exact to < 0.5 of a 16-bit step.
  static const std::vector<float> lut = [] {
    std::vector<float> t(4097);
    for (int i = 0; i <= 4096; ++i) t[static_cast<size_t>(i)] = static_cast<float>(SrgbEncode(i / 4096.0));
    return t;
  }();
  const double maxv = bits == 8 ? 255.0 : 65535.0;
  cv::Mat out(rad.size(), bits == 8 ? CV_8UC3 : CV_16UC3);
  for (int i = 0; i < rad.rows; ++i) {
    const float* src = rad.ptr<float>(i);
    for (int j = 0; j < rad.cols * 3; ++j) {
      double x = static_cast<double>(src[j]) * exposure;
      x = std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0;
      const double f = x * 4096.0;
      const int k = std::min(static_cast<int>(f), 4095);
      const double lo = lut[static_cast<size_t>(k)], hi = lut[static_cast<size_t>(k) + 1];
      const double e = lo + (f - k) * (hi - lo);
      const double q = std::round(e * maxv);
      if (bits == 8)
        out.ptr<std::uint8_t>(i)[j] = static_cast<std::uint8_t>(q);
      else
        out.ptr<std::uint16_t>(i)[j] = static_cast<std::uint16_t>(q);
    }
  }
  return out;
}

namespace {

// An OpenImageIO message for a one-line error: newlines folded, the temporary's name replaced by the target's.
std::string OneLine(std::string msg, const std::string& tmp, const std::string& target) {
  for (size_t pos = 0; !tmp.empty() && (pos = msg.find(tmp, pos)) != std::string::npos; pos += target.size())
    msg.replace(pos, tmp.size(), target);
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  std::replace(msg.begin(), msg.end(), '\r', ' ');
  while (!msg.empty() && msg.back() == ' ') msg.pop_back();
  return msg.empty() ? "unknown error" : msg;
}

}  // namespace

namespace {

// Where libetalon_oiio.so may be: $ETALON_OIIO_MODULE, beside the executable, in ../lib from it (an installed
// layout), and where the build put it.
std::vector<std::string> ModuleCandidates() {
  std::vector<std::string> c;
  if (const char* env = std::getenv("ETALON_OIIO_MODULE"); env && *env) c.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    c.push_back((exe.parent_path() / "libetalon_oiio.so").string());
    c.push_back((exe.parent_path() / ".." / "lib" / "libetalon_oiio.so").string());
  }
  c.emplace_back(ETALON_OIIO_MODULE_PATH);
  return c;
}

// OpenImageIO, loaded on first use. Throws InputError(path, "", ...) naming what failed when the module
// cannot be loaded (the file needed a format only OpenImageIO reads or writes).
const EtalonOiioApi& Oiio(const std::string& path) {
  static const std::pair<const EtalonOiioApi*, std::string> loaded =
      []() -> std::pair<const EtalonOiioApi*, std::string> {
    std::string why = "not found";
    for (const std::string& file : ModuleCandidates()) {
      std::error_code ec;
      if (!std::filesystem::exists(file, ec)) continue;
      void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* e = ::dlerror();
        why = e ? e : "dlopen failed";
        continue;
      }
      const auto fn = reinterpret_cast<EtalonOiioApiFn>(::dlsym(handle, "etalon_oiio_api"));
      const EtalonOiioApi* api = fn ? fn() : nullptr;
      if (api && api->abi == ETALON_OIIO_ABI) return {api, ""};
      why = fmt::format("{} is not a compatible etalon OpenImageIO module", file);
      ::dlclose(handle);
    }
    return {nullptr, why};
  }();
  if (!loaded.first)
    throw InputError(
        path, "",
        fmt::format("this format needs the OpenImageIO module libetalon_oiio.so, which cannot be loaded: {}",
                    OneLine(loaded.second, "", "")));
  return *loaded.first;
}

}  // namespace

void WriteImage(const std::string& path, const cv::Mat& image, int jpegQuality) {
  ETALON_CHECK(jpegQuality >= 1 && jpegQuality <= 100, "WriteImage: a JPEG quality is 1 to 100");
  int depth = 0;
  switch (image.depth()) {
    case CV_8U:
      depth = 8;
      break;
    case CV_16U:
      depth = 16;
      break;
    case CV_32F:
      depth = 32;
      break;
    default:
      ETALON_CHECK(false, "WriteImage: unsupported depth");
  }
  const std::string ext = ExtensionOf(path);
  if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff" && ext != ".jpg" && ext != ".jpeg")
    throw InputError(path, "", "unknown output format (use .exr, .png, .tif or .jpg)");
  CheckWritable(path);
  const bool light = codec::CanWrite(ext, image);
  const EtalonOiioApi* oiio = light ? nullptr : &Oiio(path);
  const cv::Mat c = image.isContinuous() ? image : image.clone();
  WriteAtomically(path, [&](const std::string& tmp) {
    std::string err;
    if (light) {
      err = ext == ".png" ? codec::WritePng(tmp, c) : codec::WriteJpeg(tmp, c, jpegQuality);
    } else {
      char buf[512] = "";
      if (oiio->write(tmp.c_str(), c.cols, c.rows, c.channels(), depth, c.data, buf, sizeof buf) != kEtalonOiioOk)
        err = buf[0] ? buf : "unknown error";
    }
    if (!err.empty()) throw InputError(tmp, "", fmt::format("cannot write: {}", OneLine(err, tmp, path)));
  });
}

namespace {

// Throws the InputError of a failed OpenImageIO read or info call.
void CheckOiioStatus(const std::string& path, int status, std::string msg) {
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  if (status == kEtalonOiioCannotOpen)
    throw InputError(path, "", fmt::format("cannot read image: {}", msg.empty() ? "not a readable image" : msg));
  if (status == kEtalonOiioEmpty) throw InputError(path, "", "the image is empty");
  if (status != kEtalonOiioOk) throw InputError(path, "", fmt::format("cannot read image (corrupt?): {}", msg));
}

// The header through OpenImageIO (no pixel read).
ImageInfo InfoThroughOiio(const std::string& path) {
  EtalonOiioImage img{};
  char err[512] = "";
  CheckOiioStatus(path, Oiio(path).info(path.c_str(), &img, err, sizeof err), err);
  return {img.width, img.height, std::min(img.channels, 4)};
}

// Through OpenImageIO: its float data scaled back to the file's units. The size is checked from the header
// before OpenImageIO allocates the pixels.
cv::Mat ReadThroughOiio(const std::string& path, int* bits) {
  const EtalonOiioApi& oiio = Oiio(path);
  EtalonOiioImage img{};
  char err[512] = "";
  CheckOiioStatus(path, oiio.info(path.c_str(), &img, err, sizeof err), err);
  if (const std::string problem = codec::SizeProblem(img.width, img.height, img.channels); !problem.empty())
    throw InputError(path, "", problem);
  CheckOiioStatus(path, oiio.read(path.c_str(), &img, err, sizeof err), err);
  const std::unique_ptr<float, void (*)(float*)> owned(img.pixels, oiio.free);
  const double scale = img.bits == 8 ? 255.0 : img.bits == 16 ? 65535.0 : 1.0;
  const bool integer = img.bits != 32;
  const int nch = std::min(img.channels, 4);
  cv::Mat m(img.height, img.width, CV_MAKETYPE(CV_32F, nch));
  for (int i = 0; i < img.height; ++i) {
    float* dst = m.ptr<float>(i);
    const float* src =
        img.pixels + static_cast<size_t>(i) * static_cast<size_t>(img.width) * static_cast<size_t>(img.channels);
    for (int j = 0; j < img.width; ++j)
      for (int ch = 0; ch < nch; ++ch) {
        float v = src[static_cast<size_t>(j) * static_cast<size_t>(img.channels) + static_cast<size_t>(ch)] *
                  static_cast<float>(scale);
        // Integer files: OpenImageIO's v / 255 · 255 can miss the integer by an ulp; the light path (and the
        // file) hold exact integers, so round back to them.
        if (integer) v = std::nearbyint(v);
        dst[j * nch + ch] = std::isfinite(v) ? v : 0.0f;
      }
  }
  *bits = img.bits;
  return m;
}

}  // namespace

namespace {

void CheckImageFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "cannot open image: no such file");
  if (std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) == 0)
    throw InputError(path, "", "cannot read image: the file is empty");
}

}  // namespace

ImageInfo ReadImageInfo(const std::string& path) {
  CheckImageFile(path);
  if (codec::LooksLikePng(path)) return codec::ReadPngInfo(path);
  if (codec::LooksLikeJpeg(path)) return codec::ReadJpegInfo(path);
  return InfoThroughOiio(path);
}

void CheckPhotoSize(const std::string& path, int width, int height, const std::string& source) {
  const ImageInfo info = ReadImageInfo(path);
  if (info.width != width || info.height != height)
    throw InputError(
        path, "",
        fmt::format("the photo is {}x{} but {} says camera {}x{}", info.width, info.height, source, width, height));
}

cv::Mat ReadImage(const std::string& path, int* bitDepth) {
  CheckImageFile(path);
  cv::Mat m;
  int bits = 8;
  // PNG and JPEG (recognised by their signature, whatever the name) through the light path; the layouts it
  // declines and every other format through OpenImageIO.
  const bool light = (codec::LooksLikePng(path) && codec::ReadPng(path, &m, &bits)) ||
                     (codec::LooksLikeJpeg(path) && codec::ReadJpeg(path, &m, &bits));
  if (!light) m = ReadThroughOiio(path, &bits);
  if (m.empty()) throw InputError(path, "", "the image is empty");
  if (bitDepth) *bitDepth = bits;
  return m;
}

}  // namespace etalon
