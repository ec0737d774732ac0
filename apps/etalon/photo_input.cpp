#include "photo_input.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

#include "etalon/core/image_io.h"

namespace etalon::app {
namespace {

// Points file descriptor 2 at /dev/null while alive; restores it on destruction (also when unwinding).
class SilencedStderr {
 public:
  SilencedStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && devnull >= 0) ::dup2(devnull, 2);
    if (devnull >= 0) ::close(devnull);
  }
  ~SilencedStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  SilencedStderr(const SilencedStderr&) = delete;
  SilencedStderr& operator=(const SilencedStderr&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

cv::Mat ReadPhoto(const std::string& path, int* bitDepth) {
  const SilencedStderr quiet;
  return ReadImage(path, bitDepth);
}

cv::Mat ReadCameraPhoto(const std::string& path, int* bitDepth, int width, int height, const std::string& source) {
  const SilencedStderr quiet;
  CheckPhotoSize(path, width, height, source);
  return ReadImage(path, bitDepth);
}

}  // namespace etalon::app
