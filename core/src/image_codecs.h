// The light image path of image_io.cpp: PNG through libpng and JPEG through libjpeg(-turbo), called directly
// so that a process reading a photo and writing an overlay never loads OpenImageIO and its ~260 shared
// libraries. Each codec handles the common layouts and *declines* (returns false) the rest, which image_io
// then hands to the lazily loaded OpenImageIO module (oiio_module.h), so that every file keeps exactly the
// semantic it had when all I/O went through OpenImageIO:
//   PNG read:  grey / RGB, 1–16 bits (palette → RGB, 1/2/4-bit grey → 8-bit, as OpenImageIO does);
//              declined: any alpha (grey+alpha, RGBA, tRNS) — OpenImageIO premultiplies it on read.
//   PNG write: CV_8U / CV_16U with 1 or 3 channels; declined: alpha, 2 channels, float data.
//   JPEG read: grey / YCbCr (→ RGB); declined: CMYK / YCCK.
//   JPEG write: CV_8U with 1 or 3 channels, 4:2:0 (OpenImageIO's default), at the caller's quality (OpenImageIO's
//              default, 98, unless given); declined: the rest.
// Errors (corrupt file, I/O failure) throw InputError(path, "", "cannot read image (corrupt?): <reason>") or
// return the reason of a failed write; nothing is printed on stderr. An image beyond the limits of
// etalon/core/limits.h is refused from its header, before a row is decoded: InputError(path, "", SizeProblem).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "etalon/core/image_io.h"

namespace etalon::codec {

// "" when a width x height image of `channels` channels is within kMaxImagePixels and kMaxImageBytes (as
// 32-bit floats), else the problem ("image too large: ...").
std::string SizeProblem(std::int64_t width, std::int64_t height, int channels);

// Whether the file starts with the PNG / JPEG signature.
bool LooksLikePng(const std::string& path);
bool LooksLikeJpeg(const std::string& path);

// Reads `path` into CV_32F (R, G, B) in the file's units; false when the layout is declined.
bool ReadPng(const std::string& path, cv::Mat* image, int* bitDepth);
bool ReadJpeg(const std::string& path, cv::Mat* image, int* bitDepth);

// The size and channels of `path` from its header alone (PNG: the IHDR chunk; JPEG: up to the first SOF).
ImageInfo ReadPngInfo(const std::string& path);
ImageInfo ReadJpegInfo(const std::string& path);

// Whether the light writers take this image (depth and channel count) for the given extension.
bool CanWrite(const std::string& ext, const cv::Mat& image);

// Writes `image` to `file` (the temporary); returns "" on success, else the reason.
std::string WritePng(const std::string& file, const cv::Mat& image);
std::string WriteJpeg(const std::string& file, const cv::Mat& image, int quality);

}  // namespace etalon::codec
