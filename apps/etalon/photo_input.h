// Reading the photo of `recognize`, `psf` and `evaluate`.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace etalon::app {

// ReadImage (renderer/image_io.h) with the process's stderr silenced for the duration of the read: image
// libraries (libpng through OpenImageIO) print their own diagnostics on a corrupt file before the read
// fails, and the contract allows exactly one line — the InputError, which already carries the library's
// reason. Not thread-safe with respect to other output on stderr (the commands read before they compute).
cv::Mat ReadPhoto(const std::string& path, int* bitDepth);

// ReadPhoto of the photo of a camera of width x height (given by the file `source`): a photo of another size
// is refused from its header, before it is decoded (CheckPhotoSize, image_io.h).
cv::Mat ReadCameraPhoto(const std::string& path, int* bitDepth, int width, int height, const std::string& source);

}  // namespace etalon::app
