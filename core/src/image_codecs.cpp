#include "image_codecs.h"

#include <fmt/format.h>
#include <png.h>

#include "etalon/core/error.h"
#include "etalon/core/limits.h"
// jpeglib.h needs FILE and size_t declared before it.
#include <jpeglib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

namespace etalon::codec {
namespace {

// A FILE* closed on scope exit.
class File {
 public:
  File(const std::string& path, const char* mode) : f_(std::fopen(path.c_str(), mode)) {}
  ~File() {
    if (f_) std::fclose(f_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  FILE* get() const { return f_; }
  // Closes now and reports whether every buffered byte reached the file.
  bool Close() {
    const bool ok = f_ && std::fflush(f_) == 0 && !std::ferror(f_);
    const bool closed = f_ && std::fclose(f_) == 0;
    f_ = nullptr;
    return ok && closed;
  }

 private:
  FILE* f_;
};

bool StartsWith(const std::string& path, const unsigned char* sig, size_t n) {
  File f(path, "rb");
  if (!f.get()) return false;
  std::array<unsigned char, 8> buf{};
  return std::fread(buf.data(), 1, n, f.get()) == n && std::memcmp(buf.data(), sig, n) == 0;
}

void CheckOpened(const File& f, const std::string& path) {
  if (!f.get()) throw InputError(path, "", fmt::format("cannot read image: {}", std::strerror(errno)));
}

[[noreturn]] void Corrupt(const std::string& path, const char* why) {
  throw InputError(path, "", fmt::format("cannot read image (corrupt?): {}", why[0] ? why : "unknown error"));
}

// ---------------------------------------------------------------- PNG
// libpng reports errors by calling the error function, which must not return: it longjmps back to the
// setjmp in the decoding function. Every object with a destructor lives in the caller's frame (PngJob), so
// the jump skips none.

struct PngJob {
  std::jmp_buf jump;
  char message[200] = "";
  ImageInfo info;  // from the header
  cv::Mat raw;     // CV_8UC(n) / CV_16UC(n), as decoded
  std::vector<png_bytep> rows;
};

void PngError(png_structp png, png_const_charp msg) {
  auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
  std::snprintf(job->message, sizeof job->message, "%s", msg ? msg : "libpng error");
  std::longjmp(job->jump, 1);
}

void PngWarning(png_structp, png_const_charp) {}  // not fatal, and stderr stays clean

// kRefused: the header declares an image over the limits (job.message says which).
enum class Outcome { kDone, kDeclined, kFailed, kRefused };

// Whether the image of `info` (from the header) is within the limits; else the problem in `message`.
bool WithinLimits(const ImageInfo& info, char* message, size_t size) {
  const std::string problem = SizeProblem(info.width, info.height, info.channels);
  std::snprintf(message, size, "%s", problem.c_str());
  return problem.empty();
}

// With headerOnly, stops after the header (job.info) and returns kDone.
Outcome DecodePng(FILE* f, PngJob& job, bool headerOnly) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &job, PngError, PngWarning);
  if (!png) {
    std::snprintf(job.message, sizeof job.message, "out of memory");
    return Outcome::kFailed;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(job.message, sizeof job.message, "out of memory");
    return Outcome::kFailed;
  }
  if (setjmp(job.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Outcome::kFailed;
  }
  png_init_io(png, f);
  // libpng's own width and height limits (10^6 by default) would refuse a large IHDR as a libpng error; the
  // size is checked below against etalon's limits, with their message.
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  const bool alpha = (colour & PNG_COLOR_MASK_ALPHA) || png_get_valid(png, info, PNG_INFO_tRNS);
  job.info = {static_cast<int>(width), static_cast<int>(height), ((colour & PNG_COLOR_MASK_COLOR) ? 3 : 1) + alpha};
  const bool refused = !WithinLimits(job.info, job.message, sizeof job.message);
  if (headerOnly || refused) {
    png_destroy_read_struct(&png, &info, nullptr);
    return refused && !headerOnly ? Outcome::kRefused : Outcome::kDone;
  }
  if (alpha) {
    png_destroy_read_struct(&png, &info, nullptr);
    return Outcome::kDeclined;
  }
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (depth == 16) png_set_swap(png);  // PNG is big-endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const int outDepth = png_get_bit_depth(png, info);
  job.raw.create(static_cast<int>(height), static_cast<int>(width),
                 CV_MAKETYPE(outDepth == 16 ? CV_16U : CV_8U, channels));
  job.rows.resize(height);
  for (png_uint_32 i = 0; i < height; ++i) job.rows[i] = job.raw.ptr(static_cast<int>(i));
  png_read_image(png, job.rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return Outcome::kDone;
}

Outcome EncodePng(FILE* f, const cv::Mat& image, PngJob& job) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job, PngError, PngWarning);
  if (!png) {
    std::snprintf(job.message, sizeof job.message, "out of memory");
    return Outcome::kFailed;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(job.message, sizeof job.message, "out of memory");
    return Outcome::kFailed;
  }
  if (setjmp(job.jump)) {
    png_destroy_write_struct(&png, &info);
    return Outcome::kFailed;
  }
  png_init_io(png, f);
  const bool wide = image.depth() == CV_16U;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), wide ? 16 : 8,
               image.channels() == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (wide) png_set_swap(png);
  png_write_image(png, job.rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return Outcome::kDone;
}

// ---------------------------------------------------------------- JPEG
// libjpeg's error_exit must not return either. Warnings (corrupt data, premature end of file) are treated as
// errors too, as OpenImageIO does: a damaged photo is refused rather than silently filled with grey.

struct JpegJob {
  jpeg_error_mgr err{};
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX + 200] = "";
  ImageInfo info;  // from the header
  cv::Mat raw;
};

void JpegErrorExit(j_common_ptr cinfo) {
  auto* job = static_cast<JpegJob*>(cinfo->client_data);
  (*cinfo->err->format_message)(cinfo, job->message);
  std::longjmp(job->jump, 1);
}

void JpegEmit(j_common_ptr cinfo, int level) {
  if (level < 0) JpegErrorExit(cinfo);  // a warning: corrupt data
}

void JpegInitErrors(JpegJob& job) {
  jpeg_std_error(&job.err);
  job.err.error_exit = JpegErrorExit;
  job.err.emit_message = JpegEmit;
}

// With headerOnly, stops after the header (job.info) and returns kDone.
Outcome DecodeJpeg(FILE* f, JpegJob& job, bool headerOnly) {
  jpeg_decompress_struct cinfo{};
  JpegInitErrors(job);
  cinfo.err = &job.err;
  cinfo.client_data = &job;
  if (setjmp(job.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return Outcome::kFailed;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, f);
  jpeg_read_header(&cinfo, TRUE);
  job.info = {static_cast<int>(cinfo.image_width), static_cast<int>(cinfo.image_height),
              cinfo.jpeg_color_space == JCS_GRAYSCALE ? 1 : cinfo.num_components};
  const bool refused = !WithinLimits(job.info, job.message, sizeof job.message);
  if (headerOnly || refused) {
    jpeg_destroy_decompress(&cinfo);
    return refused && !headerOnly ? Outcome::kRefused : Outcome::kDone;
  }
  if (cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK) {
    jpeg_destroy_decompress(&cinfo);
    return Outcome::kDeclined;
  }
  cinfo.out_color_space = cinfo.jpeg_color_space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&cinfo);
  job.raw.create(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width),
                 CV_8UC(cinfo.output_components));
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = job.raw.ptr(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return Outcome::kDone;
}

Outcome EncodeJpeg(FILE* f, const cv::Mat& image, int quality, JpegJob& job) {
  jpeg_compress_struct cinfo{};
  JpegInitErrors(job);
  cinfo.err = &job.err;
  cinfo.client_data = &job;
  if (setjmp(job.jump)) {
    jpeg_destroy_compress(&cinfo);
    return Outcome::kFailed;
  }
  jpeg_create_compress(&cinfo);
  jpeg_stdio_dest(&cinfo, f);
  cinfo.image_width = static_cast<JDIMENSION>(image.cols);
  cinfo.image_height = static_cast<JDIMENSION>(image.rows);
  cinfo.input_components = image.channels();
  cinfo.in_color_space = image.channels() == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&cinfo);  // 4:2:0 chroma subsampling, as OpenImageIO writes by default
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    // libjpeg takes non-const rows but only reads them.
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr(static_cast<int>(cinfo.next_scanline)));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return Outcome::kDone;
}

cv::Mat ToFloat(const cv::Mat& raw) {
  cv::Mat m;
  raw.convertTo(m, CV_32F);  // the file's units: integers 0–255 / 0–65535
  return m;
}

}  // namespace

std::string SizeProblem(std::int64_t width, std::int64_t height, int channels) {
  const std::int64_t pixels = width * height;
  if (pixels > kMaxImagePixels)
    return fmt::format("image too large: {}x{} pixels, more than the limit of {} (16384x16384)", width, height,
                       kMaxImagePixels);
  const std::int64_t bytes = pixels * std::max(channels, 1) * static_cast<std::int64_t>(sizeof(float));
  if (bytes > kMaxImageBytes)
    return fmt::format(
        "image too large: {}x{} pixels of {} channels take {:.1f} GiB as floats, more than the limit "
        "of {} GiB",
        width, height, channels, static_cast<double>(bytes) / (1 << 30), kMaxImageBytes >> 30);
  return "";
}

bool LooksLikePng(const std::string& path) {
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return StartsWith(path, kSig, 8);
}

bool LooksLikeJpeg(const std::string& path) {
  static const unsigned char kSig[3] = {0xff, 0xd8, 0xff};
  return StartsWith(path, kSig, 3);
}

bool ReadPng(const std::string& path, cv::Mat* image, int* bitDepth) {
  File f(path, "rb");
  CheckOpened(f, path);
  PngJob job;
  const Outcome o = DecodePng(f.get(), job, false);
  if (o == Outcome::kDeclined) return false;
  if (o == Outcome::kFailed) Corrupt(path, job.message);
  if (o == Outcome::kRefused) throw InputError(path, "", job.message);
  *image = ToFloat(job.raw);
  *bitDepth = job.raw.depth() == CV_16U ? 16 : 8;
  return true;
}

bool ReadJpeg(const std::string& path, cv::Mat* image, int* bitDepth) {
  File f(path, "rb");
  CheckOpened(f, path);
  JpegJob job;
  const Outcome o = DecodeJpeg(f.get(), job, false);
  if (o == Outcome::kDeclined) return false;
  if (o == Outcome::kFailed) Corrupt(path, job.message);
  if (o == Outcome::kRefused) throw InputError(path, "", job.message);
  *image = ToFloat(job.raw);
  *bitDepth = 8;
  return true;
}

ImageInfo ReadPngInfo(const std::string& path) {
  File f(path, "rb");
  CheckOpened(f, path);
  PngJob job;
  if (DecodePng(f.get(), job, true) != Outcome::kDone) Corrupt(path, job.message);
  return job.info;
}

ImageInfo ReadJpegInfo(const std::string& path) {
  File f(path, "rb");
  CheckOpened(f, path);
  JpegJob job;
  if (DecodeJpeg(f.get(), job, true) != Outcome::kDone) Corrupt(path, job.message);
  return job.info;
}

bool CanWrite(const std::string& ext, const cv::Mat& image) {
  const bool layout = image.channels() == 1 || image.channels() == 3;
  if (ext == ".png") return layout && (image.depth() == CV_8U || image.depth() == CV_16U);
  if (ext == ".jpg" || ext == ".jpeg") return layout && image.depth() == CV_8U;
  return false;
}

std::string WritePng(const std::string& file, const cv::Mat& image) {
  File f(file, "wb");
  if (!f.get()) return std::strerror(errno);
  PngJob job;
  const cv::Mat c = image.isContinuous() ? image : image.clone();
  job.rows.resize(static_cast<size_t>(c.rows));
  // libpng takes non-const rows but only reads them when writing.
  for (int i = 0; i < c.rows; ++i) job.rows[static_cast<size_t>(i)] = const_cast<png_bytep>(c.ptr(i));
  if (EncodePng(f.get(), c, job) != Outcome::kDone) return job.message;
  if (!f.Close()) return std::strerror(errno);
  return "";
}

std::string WriteJpeg(const std::string& file, const cv::Mat& image, int quality) {
  File f(file, "wb");
  if (!f.get()) return std::strerror(errno);
  JpegJob job;
  if (EncodeJpeg(f.get(), image, quality, job) != Outcome::kDone) return job.message;
  if (!f.Close()) return std::strerror(errno);
  return "";
}

}  // namespace etalon::codec
