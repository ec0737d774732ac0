// Image I/O (core/src/image_io.cpp, image_codecs.cpp, oiio_module.cpp): PNG and JPEG through the light
// libpng / libjpeg path — exact round trips of 8/16-bit grey and RGB, JPEG read, corrupt and truncated
// files as one InputError — and the layouts and formats it hands to the lazily loaded OpenImageIO module
// (RGBA, float data, TIFF), which must keep OpenImageIO out of a process that only touches PNG and JPEG.
// ctest runs every case in its own process, so "loaded" below is the state this case left.
#include "etalon/core/image_io.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "etalon/core/error.h"
#include "etalon/core/limits.h"
#include "support/image_headers.h"
#include "support/input_error.h"
#include "support/temp_dir.h"

namespace etalon {
namespace {

namespace fs = std::filesystem;

class ImageIo : public test::TempDirTest {
 protected:
  std::string Path(const std::string& name) const { return tmp_.File(name); }
};

// Whether OpenImageIO is mapped into this process.
bool OiioLoaded() {
  std::ifstream maps("/proc/self/maps");
  std::ostringstream text;
  text << maps.rdbuf();
  return text.str().find("libOpenImageIO") != std::string::npos;
}

// Random pixels of the given type, seeded.
cv::Mat RandomImage(int type, unsigned seed, int rows = 37, int cols = 53) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
  return m;
}

void ExpectSameValues(const cv::Mat& written, const cv::Mat& read) {
  ASSERT_EQ(read.size(), written.size());
  ASSERT_EQ(read.channels(), written.channels());
  ASSERT_EQ(read.depth(), CV_32F);
  cv::Mat w;
  written.convertTo(w, CV_32F);
  EXPECT_EQ(cv::norm(w, read, cv::NORM_INF), 0.0);
}

TEST_F(ImageIo, PngRoundTripsExactly8And16BitGreyAndRgbWithoutOpenImageIO) {
  const unsigned seed = 2026;
  SCOPED_TRACE("seed " + std::to_string(seed));
  for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1, CV_16UC3}) {
    SCOPED_TRACE("type " + std::to_string(type));
    const cv::Mat img = RandomImage(type, seed + static_cast<unsigned>(type));
    const std::string p = Path("img.png");
    WriteImage(p, img);
    int bits = 0;
    const cv::Mat back = ReadImage(p, &bits);
    EXPECT_EQ(bits, CV_MAT_DEPTH(type) == CV_16U ? 16 : 8);
    ExpectSameValues(img, back);
  }
  // A non-continuous view (a region of a larger image) is written as its own pixels.
  const cv::Mat big = RandomImage(CV_8UC3, seed, 60, 80);
  const cv::Mat roi = big(cv::Rect(5, 7, 31, 17));
  WriteImage(Path("roi.png"), roi);
  ExpectSameValues(roi, ReadImage(Path("roi.png")));
  EXPECT_FALSE(OiioLoaded());
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(ImageIo, JpegReadsBackCloseWithoutOpenImageIO) {
  // A smooth image survives quality-98 JPEG within a few levels; grey stays one channel.
  cv::Mat rgb(48, 64, CV_8UC3), grey(48, 64, CV_8UC1);
  for (int i = 0; i < rgb.rows; ++i)
    for (int j = 0; j < rgb.cols; ++j) {
      rgb.at<cv::Vec3b>(i, j) = cv::Vec3b(static_cast<uchar>(40 + 3 * j), static_cast<uchar>(200 - 2 * i), 90);
      grey.at<uchar>(i, j) = static_cast<uchar>(30 + 2 * i + j);
    }
  for (const cv::Mat& img : {rgb, grey}) {
    WriteImage(Path("img.jpg"), img);
    int bits = 0;
    const cv::Mat back = ReadImage(Path("img.jpg"), &bits);
    EXPECT_EQ(bits, 8);
    ASSERT_EQ(back.channels(), img.channels());
    cv::Mat w;
    img.convertTo(w, CV_32F);
    EXPECT_LE(cv::norm(w, back, cv::NORM_INF), 6.0);
    EXPECT_LE(cv::norm(w, back, cv::NORM_L1) / static_cast<double>(w.total() * w.channels()), 1.5);
  }
  // The channel order is R, G, B: the red ramp is in channel 0.
  WriteImage(Path("rgb.jpeg"), rgb);
  const cv::Vec3f p = ReadImage(Path("rgb.jpeg")).at<cv::Vec3f>(10, 50);
  EXPECT_NEAR(p[0], 40 + 150, 6.0);
  EXPECT_NEAR(p[1], 200 - 20, 6.0);
  EXPECT_NEAR(p[2], 90, 6.0);
  EXPECT_FALSE(OiioLoaded());
}

// ImageWriteOptions::jpegQuality reaches libjpeg: a noisy image at quality 80 is a smaller file and further from
// the original than at the default 98, and still reads back as the same 8-bit RGB image within JPEG's error.
TEST_F(ImageIo, JpegQualityIsTheOneAskedFor) {
  cv::Mat img(64, 64, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 60, 190);
  cv::Mat w;
  img.convertTo(w, CV_32F);
  double size[2], error[2];
  const int quality[2] = {98, 80};
  for (int k = 0; k < 2; ++k) {
    const std::string file = Path("q" + std::to_string(quality[k]) + ".jpg");
    WriteImage(file, img, ImageWriteOptions{quality[k]});
    size[k] = static_cast<double>(fs::file_size(file));
    int bits = 0;
    const cv::Mat back = ReadImage(file, &bits);
    EXPECT_EQ(bits, 8);
    ASSERT_EQ(back.type(), CV_32FC3);
    error[k] = cv::norm(w, back, cv::NORM_L2) / std::sqrt(static_cast<double>(w.total() * 3));
  }
  EXPECT_LT(size[1], 0.8 * size[0]) << "quality 80: " << size[1] << " bytes, 98: " << size[0];
  EXPECT_GT(error[1], error[0]) << "rms error at 80: " << error[1] << ", at 98: " << error[0];
  EXPECT_LT(error[1], 40.0);
  EXPECT_FALSE(OiioLoaded());
}

TEST_F(ImageIo, PngChannelOrderIsRgb) {
  cv::Mat img(4, 4, CV_8UC3, cv::Scalar(10, 20, 30));  // channel 0 = 10 is red
  WriteImage(Path("c.png"), img);
  const cv::Vec3f p = ReadImage(Path("c.png")).at<cv::Vec3f>(1, 1);
  EXPECT_EQ(p, cv::Vec3f(10, 20, 30));
}

TEST_F(ImageIo, CorruptOrTruncatedFilesAreOneInputError) {
  const std::string sig("\x89PNG\r\n\x1a\n", 8);
  test::WriteFile(Path("junk.png"), sig + "this is not image data at all");
  const cv::Mat img = RandomImage(CV_8UC3, 7, 64, 64);
  WriteImage(Path("good.png"), img);
  WriteImage(Path("good.jpg"), img);
  const std::string png = test::ReadFile(Path("good.png")), jpg = test::ReadFile(Path("good.jpg"));
  test::WriteFile(Path("cut.png"), png.substr(0, png.size() / 2));
  test::WriteFile(Path("cut.jpg"), jpg.substr(0, jpg.size() / 2));
  test::WriteFile(Path("empty.png"), "");
  for (const std::string name : {"junk.png", "cut.png", "cut.jpg", "empty.png", "missing.png"}) {
    SCOPED_TRACE(name);
    try {
      ReadImage(Path(name));
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), Path(name));
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      EXPECT_FALSE(e.problem().empty());
    }
  }
}

TEST_F(ImageIo, RgbaFloatAndTiffGoThroughOpenImageIO) {
  // Opaque RGBA, 8 and 16 bit: exact.
  for (const int type : {CV_8UC4, CV_16UC4}) {
    cv::Mat img = RandomImage(type, 11);
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    ch[3].setTo(CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255);
    cv::merge(ch, img);
    WriteImage(Path("a.png"), img);
    int bits = 0;
    const cv::Mat back = ReadImage(Path("a.png"), &bits);
    EXPECT_EQ(bits, CV_MAT_DEPTH(type) == CV_16U ? 16 : 8);
    ExpectSameValues(img, back);
  }
  // Float data to PNG: 8-bit, [0, 1] scaled to 0–255.
  WriteImage(Path("f.png"), cv::Mat(3, 3, CV_32FC3, cv::Scalar(0.0, 0.5, 1.0)));
  int bits = 0;
  const cv::Vec3f f = ReadImage(Path("f.png"), &bits).at<cv::Vec3f>(1, 1);
  EXPECT_EQ(bits, 8);
  EXPECT_EQ(f[0], 0.0f);
  EXPECT_NEAR(f[1], 127.5f, 0.5f);
  EXPECT_EQ(f[2], 255.0f);
  // TIFF 16-bit RGB: exact.
  const cv::Mat tif = RandomImage(CV_16UC3, 13);
  WriteImage(Path("t.tif"), tif);
  ExpectSameValues(tif, ReadImage(Path("t.tif"), &bits));
  EXPECT_EQ(bits, 16);
  EXPECT_TRUE(OiioLoaded());
}

TEST_F(ImageIo, FormatIsTakenFromTheContentNotTheName) {
  // A TIFF named .png is still read (by OpenImageIO, as before); a PNG named .tif by libpng.
  const cv::Mat img = RandomImage(CV_8UC3, 17);
  WriteImage(Path("t.tif"), img);
  fs::rename(dir_ / "t.tif", dir_ / "t_really_tiff.png");
  ExpectSameValues(img, ReadImage(Path("t_really_tiff.png")));
  WriteImage(Path("p.png"), img);
  fs::rename(dir_ / "p.png", dir_ / "p_really_png.tif");
  ExpectSameValues(img, ReadImage(Path("p_really_png.tif")));
}

// Issue 20: the size an image declares is checked from its header, before a row is decoded — a 200-byte
// file that declares 30000 x 30000 pixels is refused at once, not after allocating gigabytes. Each format
// path: PNG and JPEG (light path), TIFF (OpenImageIO's header, no pixel read).
TEST_F(ImageIo, AnImageOverThePixelLimitIsRefusedFromItsHeader) {
  const std::string expected = "image too large: 30000x30000 pixels, more than the limit of 268435456 (16384x16384)";
  static_assert(kMaxImagePixels == 268435456, "the message above states the limit");
  tmp_.Write("huge.png", test::PngDeclaring(30000, 30000));
  tmp_.Write("huge.jpg", test::JpegDeclaring(30000, 30000));
  tmp_.Write("huge.tif", test::TiffDeclaring(30000, 30000));
  for (const char* name : {"huge.png", "huge.jpg", "huge.tif"}) {
    const ImageInfo info = ReadImageInfo(Path(name));
    EXPECT_EQ(info.width, 30000) << name;
    EXPECT_EQ(info.height, 30000) << name;
    EXPECT_EQ(info.channels, 1) << name;
    const InputError e = test::ErrorOf([&] { ReadImage(Path(name)); });
    EXPECT_EQ(e.file(), Path(name));
    EXPECT_EQ(e.problem(), expected) << name;
  }
  // Within the limit, a declared size is only a header: the truncated data are a corrupt image.
  tmp_.Write("small.png", test::PngDeclaring(64, 48));
  EXPECT_EQ(ReadImageInfo(Path("small.png")).width, 64);
  EXPECT_NE(test::ErrorOf([&] { ReadImage(Path("small.png")); }).problem().find("corrupt"), std::string::npos);
}

TEST_F(ImageIo, AnImageOverTheByteLimitIsRefusedFromItsHeader) {
  // 134 Mpx is within the pixel limit, but ten channels of floats would take 5 GiB.
  tmp_.Write("wide.tif", test::TiffDeclaring(16384, 8192, 10));
  EXPECT_EQ(ReadImageInfo(Path("wide.tif")).channels, 4);  // ReadImage keeps at most R, G, B, A
  EXPECT_EQ(test::ErrorOf([&] { ReadImage(Path("wide.tif")); }).problem(),
            "image too large: 16384x8192 pixels of 10 channels take 5.0 GiB as floats, more than the limit of 4 GiB");
}

TEST_F(ImageIo, APhotoOfAnotherSizeThanItsCameraIsRefusedFromItsHeader) {
  tmp_.Write("p.png", test::PngDeclaring(30000, 30000));
  const InputError e = test::ErrorOf([&] { CheckPhotoSize(Path("p.png"), 640, 480, "cond.json"); });
  EXPECT_EQ(e.file(), Path("p.png"));
  EXPECT_EQ(e.problem(), "the photo is 30000x30000 but cond.json says camera 640x480");
  WriteImage(Path("q.png"), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  CheckPhotoSize(Path("q.png"), 64, 48, "cond.json");  // no error
  EXPECT_EQ(ReadImageInfo(Path("q.png")).channels, 3);
  EXPECT_FALSE(OiioLoaded());
}

}  // namespace
}  // namespace etalon
