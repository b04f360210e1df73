// What the map reader refuses before it spends time or memory: files that
// are not regular files, and images whose header claims too many pixels.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "formation/world/occupancy_map.hpp"
#include "support/thrown.hpp"

namespace formation::world {
namespace {

namespace fs = std::filesystem;

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

// PNG's CRC-32 (ISO 3309), bit by bit: the test needs no zlib.
std::uint32_t crc32_of(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

// A zlib stream of stored (uncompressed) deflate blocks.
std::vector<std::uint8_t> zlib_stored(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> out = {0x78, 0x01};
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + n == raw.size();
    out.push_back(last ? 1 : 0);
    out.push_back(static_cast<std::uint8_t>(n & 0xff));
    out.push_back(static_cast<std::uint8_t>(n >> 8));
    out.push_back(static_cast<std::uint8_t>(~n & 0xff));
    out.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xff));
    out.insert(out.end(), raw.begin() + static_cast<std::ptrdiff_t>(at),
               raw.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  } while (at < raw.size());
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (std::uint8_t byte : raw) {
    a = (a + byte) % 65521;
    b = (b + a) % 65521;
  }
  put_u32(out, (b << 16) | a);
  return out;
}

void put_chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put_u32(out, crc32_of(body));
}

// A whole, valid 1-bit grey PNG of w x h white pixels, written by hand;
// only its header when `header_only` (what a reader refusing from the
// header sees of a huge one).
std::vector<std::uint8_t> white_png(std::uint32_t w, std::uint32_t h, bool header_only = false) {
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  put_u32(ihdr, w);
  put_u32(ihdr, h);
  ihdr.insert(ihdr.end(), {1, 0, 0, 0, 0});  // depth 1, grey, deflate, no filter, no interlace
  put_chunk(out, "IHDR", ihdr);
  if (header_only) return out;
  const std::size_t line = 1 + (w + 7) / 8;
  std::vector<std::uint8_t> raw(line * h, 0xff);
  for (std::size_t y = 0; y < h; ++y) raw[y * line] = 0;  // filter type: none
  put_chunk(out, "IDAT", zlib_stored(raw));
  put_chunk(out, "IEND", {});
  return out;
}

std::string write_file(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const std::string path = ::testing::TempDir() + "/formation_test_map_limits_" + name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// What load_png says of a file it must refuse.
std::string load_error(const std::string& path, geometry::Vec2 origin, geometry::Vec2 size) {
  return ::formation::testing::thrown<MapError>([&] { OccupancyMap::load_png(path, origin, size); });
}

TEST(MapLimits, AHandWrittenPngIsRead) {
  const std::optional<OccupancyMap> map =
      OccupancyMap::load_png(write_file("small.png", white_png(10, 3)), {0, 0}, {10, 3});
  EXPECT_EQ(map->cols(), 10);
  EXPECT_EQ(map->rows(), 3);
  EXPECT_FALSE(map->occupied(0, 0));
}

// 20000 x 20000 (400 M pixels) is refused from its header (the CLI test
// gives the whole, compressed file).
TEST(MapLimits, TooManyPixelsAreRefusedFromTheHeader) {
  const std::string path = write_file("huge.png", white_png(20000, 20000, true));
  std::string why;
  why = load_error(path, {0, 0}, {10, 10});
  EXPECT_NE(why.find("20000 x 20000 px"), std::string::npos) << why;
  EXPECT_NE(why.find("at most 50000000 pixels"), std::string::npos) << why;
  // Too wide for cairo, though few pixels.
  why = load_error(write_file("wide.png", white_png(40000, 1, true)), {0, 0}, {10, 10});
  EXPECT_NE(why.find("on a side"), std::string::npos) << why;
}

TEST(MapLimits, AnEmptyOrHeaderlessImageIsRefused) {
  std::vector<std::uint8_t> zero_width = white_png(1, 1);
  zero_width[16 + 3] = 0;  // width 1 -> 0 (the CRC no longer matters: refused first)
  std::string why;
  why = ::formation::testing::thrown<MapError>([&] { OccupancyMap::decode_png(zero_width, {0, 0}, {1, 1}, "zero"); });
  EXPECT_NE(why.find("is empty"), std::string::npos) << why;
  const std::vector<std::uint8_t> signature_only = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  why = ::formation::testing::thrown<MapError>([&] {
    OccupancyMap::decode_png(signature_only, {0, 0}, {1, 1}, "short");
  });
  EXPECT_NE(why.find("IHDR"), std::string::npos) << why;
}

TEST(MapLimits, ABadCrcIsRefused) {
  std::vector<std::uint8_t> bytes = white_png(8, 8);
  bytes[bytes.size() - 20] ^= 0xff;  // inside the IDAT chunk
  std::string why;
  why = ::formation::testing::thrown<MapError>([&] { OccupancyMap::decode_png(bytes, {0, 0}, {1, 1}, "crc"); });
  EXPECT_FALSE(why.empty());
}

// A FIFO would block the reader forever, a directory has no bytes: both are
// refused as not regular files, at once.
TEST(MapLimits, OnlyARegularFileIsRead) {
  const std::string fifo = ::testing::TempDir() + "/formation_test_map_limits_fifo.png";
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  std::string why;
  why = load_error(fifo, {0, 0}, {1, 1});
  EXPECT_NE(why.find("not a regular file"), std::string::npos) << why;
  fs::remove(fifo);
  why = load_error(::testing::TempDir(), {0, 0}, {1, 1});
  EXPECT_NE(why.find("directory"), std::string::npos) << why;
}

}  // namespace
}  // namespace formation::world
