// Test support: tiny image files whose headers declare a huge image (the hostile input of issue 20: a few
// bytes that ask a decoder for gigabytes). Only the header is valid: a reader that decodes before checking
// the size allocates the whole image, then fails on the missing pixel data.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace etalon::test {

namespace detail {

inline std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}

inline std::string BigEndian32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

inline std::string PngChunk(const std::string& type, const std::string& data) {
  return BigEndian32(static_cast<std::uint32_t>(data.size())) + type + data + BigEndian32(Crc32(type + data));
}

inline std::string LittleEndian(std::uint32_t v, int bytes) {
  std::string s;
  for (int i = 0; i < bytes; ++i) s += static_cast<char>(v >> (8 * i));
  return s;
}

}  // namespace detail

// A PNG of width x height 8-bit pixels (colour type 0 grey, 2 RGB) whose one IDAT holds a few bytes only.
inline std::string PngDeclaring(std::uint32_t width, std::uint32_t height, int colourType = 0) {
  const std::string ihdr =
      detail::BigEndian32(width) + detail::BigEndian32(height) + std::string{8, static_cast<char>(colourType), 0, 0, 0};
  // A zlib stream of one stored block of one zero byte (the first row's filter byte).
  const std::string idat("\x78\x01\x01\x01\x00\xfe\xff\x00\x00\x01\x00\x01", 12);
  return std::string("\x89PNG\r\n\x1a\n", 8) + detail::PngChunk("IHDR", ihdr) + detail::PngChunk("IDAT", idat) +
         detail::PngChunk("IEND", "");
}

// A baseline JPEG header (SOI, one quantisation table, SOF0 of width x height grey, one Huffman table, SOS)
// without entropy-coded data.
inline std::string JpegDeclaring(std::uint16_t width, std::uint16_t height) {
  std::string j("\xff\xd8", 2);
  j += std::string("\xff\xdb\x00\x43\x00", 5) + std::string(64, '\x01');  // DQT 0: all ones
  j += std::string("\xff\xc0\x00\x0b\x08", 5);                            // SOF0, 8-bit
  j += {static_cast<char>(height >> 8), static_cast<char>(height), static_cast<char>(width >> 8),
        static_cast<char>(width)};
  j += std::string("\x01\x01\x11\x00", 4);  // 1 component: id 1, 1x1 sampling, table 0
  // DHT DC 0: one code of length 1 for the symbol 0.
  j += std::string("\xff\xc4\x00\x14\x00", 5) + std::string("\x01", 1) + std::string(15, '\0') + std::string(1, '\0');
  j += std::string("\xff\xda\x00\x08\x01\x01\x00\x00\x3f\x00", 10);  // SOS
  j += std::string("\x00\x00\xff\xd9", 4);
  return j;
}

// A little-endian baseline TIFF header of width x height, `samples` 8-bit samples a pixel (minisblack,
// uncompressed, one strip) whose strip holds a few bytes only.
inline std::string TiffDeclaring(std::uint32_t width, std::uint32_t height, int samples = 1) {
  using detail::LittleEndian;
  struct Entry {
    std::uint16_t tag, type;
    std::uint32_t value;
  };
  const std::array<Entry, 9> entries = {{{256, 4, width},  // ImageWidth (LONG)
                                         {257, 4, height},
                                         {258, 3, 8},  // BitsPerSample: 8 (one value stands for all)
                                         {259, 3, 1},  // no compression
                                         {262, 3, 1},  // minisblack
                                         {273, 4, 8},  // StripOffsets: right after the header
                                         {277, 3, static_cast<std::uint32_t>(samples)},
                                         {278, 4, height},  // RowsPerStrip
                                         {279, 4, 16}}};    // StripByteCounts
  std::string t = "II" + LittleEndian(42, 2) + LittleEndian(8 + 16, 4) + std::string(16, '\0');
  t += LittleEndian(static_cast<std::uint32_t>(entries.size()), 2);
  for (const Entry& e : entries)
    t += LittleEndian(e.tag, 2) + LittleEndian(e.type, 2) + LittleEndian(1, 4) + LittleEndian(e.value, 4);
  return t + LittleEndian(0, 4);
}

}  // namespace etalon::test
