#include "formation/world/occupancy_map.hpp"

#include <cairo.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "world/grid_walk.hpp"

namespace formation::world {

using geometry::Rect;
using geometry::Vec2;

OccupancyMap::OccupancyMap(int cols, int rows, std::vector<std::uint8_t> occupied, Vec2 origin, Vec2 size)
    : cols_(cols), rows_(rows), cells_(std::move(occupied)), origin_(origin), size_(size) {
  assert(cols_ > 0 && rows_ > 0 && size_.x > 0.0 && size_.y > 0.0);
  assert(cells_.size() == static_cast<std::size_t>(cols_) * rows_);
  cell_ = {size_.x / cols_, size_.y / rows_};
  inv_cell_ = {cols_ / size_.x, rows_ / size_.y};
  build_clearance();
}

void OccupancyMap::build_clearance() {
  clear_.resize(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) clear_[i] = cells_[i] != 0 ? 0 : 255;
  detail::chessboard_distance(clear_, cols_, rows_);
}

int OccupancyMap::col_of(double x) const {
  // Clamped in double before the int cast, so a far point cannot overflow
  // it; then non-negative, so truncation is the floor.
  return static_cast<int>(std::clamp((x - origin_.x) * inv_cell_.x, 0.0, static_cast<double>(cols_ - 1)));
}

int OccupancyMap::row_of(double y) const {
  return static_cast<int>(std::clamp((y - origin_.y) * inv_cell_.y, 0.0, static_cast<double>(rows_ - 1)));
}

namespace {
// What a file that is not a PNG is, from its first bytes; empty for a PNG.
std::string not_png_because(const unsigned char* head, std::size_t n) {
  static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (n >= 8 && std::equal(kPng, kPng + 8, head)) return {};
  auto starts = [&](std::string_view magic) {
    return n >= magic.size() && std::equal(magic.begin(), magic.end(), head,
                                           [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; });
  };
  if (n == 0) return "it is empty";
  if (starts("\xff\xd8\xff")) return "it is a JPEG image";
  if (starts("GIF8")) return "it is a GIF image";
  if (starts("BM")) return "it is a BMP image";
  if (n >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6') return "it is a PGM/PPM/PBM image (netpbm)";
  return "it does not start with the PNG signature";
}
}  // namespace

namespace {

// A 4-byte big-endian number, as PNG writes them.
std::uint32_t big_endian(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// Feeds cairo the bytes of a PNG held in memory.
struct PngReader {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
};

cairo_status_t read_png_bytes(void* closure, unsigned char* out, unsigned int length) {
  auto* r = static_cast<PngReader*>(closure);
  if (r->bytes.size() - r->at < length) return CAIRO_STATUS_READ_ERROR;
  std::copy_n(r->bytes.data() + r->at, length, out);
  r->at += length;
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

OccupancyMap OccupancyMap::load_png(const std::string& path, Vec2 origin, Vec2 size) {
  // Only a regular file: a FIFO or a device would block or never end.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec) throw MapError("cannot open the map image '" + path + "': " + ec.message());
  if (!std::filesystem::is_regular_file(status)) {
    throw MapError("the map image '" + path + "' is not a regular file" +
                   (std::filesystem::is_directory(status) ? " (it is a directory)" : ""));
  }
  const auto bytes_on_disk = std::filesystem::file_size(path, ec);
  if (ec) throw MapError("cannot read the map image '" + path + "': " + ec.message());
  if (bytes_on_disk > kMaxPngBytes) {
    throw MapError("the map image '" + path + "' is " + std::to_string(bytes_on_disk) + " bytes; at most " +
                   std::to_string(kMaxPngBytes) + " are read");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MapError("cannot open the map image '" + path + "': " + std::strerror(errno));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(bytes_on_disk));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) {
    throw MapError("cannot read the map image '" + path + "': " + std::strerror(errno));
  }
  return decode_png(bytes, origin, size, "'" + path + "'");
}

OccupancyMap OccupancyMap::decode_png(std::span<const std::uint8_t> bytes, Vec2 origin, Vec2 size,
                                      const std::string& name) {
  // Cairo says "out of memory" of a file that is not a PNG: look first.
  const std::string because = not_png_because(bytes.data(), bytes.size());
  if (!because.empty())
    throw MapError("the map image " + name + " is not a PNG file: " + because + " (maps are read as PNG only)");
  // The image's size, from its header (the first chunk, IHDR), before
  // anything is decoded: a small file can claim a huge image.
  constexpr std::size_t kHeaderEnd = 8 + 4 + 4 + 8;  // signature, length, type, width and height
  if (bytes.size() < kHeaderEnd || big_endian(bytes.data() + 8) != 13 ||
      !std::equal(bytes.begin() + 12, bytes.begin() + 16, "IHDR")) {
    throw MapError("cannot read the PNG image " + name +
                   ": it does not start with an IHDR header (damaged or cut short)");
  }
  const std::uint32_t w = big_endian(bytes.data() + 16);
  const std::uint32_t h = big_endian(bytes.data() + 20);
  if (w == 0 || h == 0)
    throw MapError("the PNG image " + name + " is empty (" + std::to_string(w) + " x " + std::to_string(h) + " px)");
  if (w > kMaxMapSide || h > kMaxMapSide || std::uint64_t{w} * h > kMaxMapPixels) {
    throw MapError("the PNG image " + name + " is " + std::to_string(w) + " x " + std::to_string(h) +
                   " px; a map has at most " + std::to_string(kMaxMapPixels) + " pixels and " +
                   std::to_string(kMaxMapSide) + " on a side");
  }
  PngReader reader{bytes, 0};
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create_from_png_stream(&read_png_bytes, &reader), &cairo_surface_destroy);
  if (const cairo_status_t st = cairo_surface_status(surface.get()); st != CAIRO_STATUS_SUCCESS) {
    // A PNG signature on a file cairo cannot decode: cut short or damaged
    // (cairo reports those as out of memory or a read error too).
    throw MapError("cannot read the PNG image " + name + ": " +
                   (st == CAIRO_STATUS_NO_MEMORY || st == CAIRO_STATUS_READ_ERROR
                        ? std::string("the file is damaged or cut short")
                        : std::string(cairo_status_to_string(st))));
  }
  cairo_surface_t* s = surface.get();
  const int cols = cairo_image_surface_get_width(s);
  const int rows = cairo_image_surface_get_height(s);
  if (cols <= 0 || rows <= 0 || static_cast<std::uint32_t>(cols) != w || static_cast<std::uint32_t>(rows) != h) {
    throw MapError("cannot read the PNG image " + name + ": its size does not match its header");
  }
  const cairo_format_t format = cairo_image_surface_get_format(s);
  const int stride = cairo_image_surface_get_stride(s);
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(cols) * rows, 0);
  for (int y = 0; y < rows; ++y) {
    const int row = rows - 1 - y;  // image rows run top-down, map rows bottom-up
    const unsigned char* line = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < cols; ++x) {
      double lum = 1.0;
      double alpha = 1.0;
      if (format == CAIRO_FORMAT_A8) {
        alpha = line[x] / 255.0;
        lum = 0.0;
      } else if (format == CAIRO_FORMAT_ARGB32 || format == CAIRO_FORMAT_RGB24) {
        std::uint32_t px = 0;
        std::copy_n(line + 4 * static_cast<std::ptrdiff_t>(x), 4, reinterpret_cast<unsigned char*>(&px));
        const double a = (format == CAIRO_FORMAT_ARGB32) ? ((px >> 24) & 0xff) / 255.0 : 1.0;
        const double r = ((px >> 16) & 0xff) / 255.0;
        const double g = ((px >> 8) & 0xff) / 255.0;
        const double b = (px & 0xff) / 255.0;
        alpha = a;
        // Cairo stores premultiplied colour; undo it before judging darkness.
        lum = (a > 0.0) ? (0.2126 * r + 0.7152 * g + 0.0722 * b) / a : 1.0;
      } else if (format == CAIRO_FORMAT_A1) {
        const unsigned char byte = line[x / 8];
        alpha = ((byte >> (x % 8)) & 1) ? 1.0 : 0.0;
        lum = 0.0;
      }
      cells[static_cast<std::size_t>(row) * cols + x] = (alpha >= 0.5 && lum < 0.5) ? 1 : 0;
    }
  }
  return OccupancyMap(cols, rows, std::move(cells), origin, size);
}

void OccupancyMap::save_png(const std::string& path) const {
  // One bit a pixel in memory: cairo writes an A1 surface as a grey PNG,
  // set bits white, which load_png reads back as free.
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_A1, cols_, rows_), &cairo_surface_destroy);
  cairo_surface_t* s = surface.get();
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    throw MapError("cannot make a " + std::to_string(cols_) + " x " + std::to_string(rows_) +
                   " image: " + cairo_status_to_string(cairo_surface_status(s)));
  }
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < rows_; ++y) {
    const int row = rows_ - 1 - y;  // image rows run top-down, map rows bottom-up
    unsigned char* line = data + static_cast<std::ptrdiff_t>(y) * stride;
    std::fill(line, line + stride, static_cast<unsigned char>(0));
    for (int x = 0; x < cols_; ++x) {
      // Pixel x is bit x % 8 of its byte on this little-endian layout, as load_png reads it.
      if (!occupied(x, row)) line[x / 8] = static_cast<unsigned char>(line[x / 8] | (1u << (x % 8)));
    }
  }
  cairo_surface_mark_dirty(s);
  // Under a name of its own until whole: a failed write leaves nothing
  // under path (the world layer has no io::AtomicFile).
  const std::string partial = path + ".partial";
  const cairo_status_t st = cairo_surface_write_to_png(s, partial.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    std::remove(partial.c_str());
    throw MapError("cannot write '" + path + "': " + cairo_status_to_string(st));
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(partial.c_str());
    throw MapError("cannot write '" + path + "': " + std::strerror(err));
  }
}

Rect OccupancyMap::cell_rect(int col, int row) const {
  const Vec2 lo{origin_.x + col * cell_.x, origin_.y + row * cell_.y};
  return {lo, {lo.x + cell_.x, lo.y + cell_.y}};
}

std::optional<double> OccupancyMap::cast_ray(const geometry::Ray& ray) const {
  double t_enter = 0.0;
  double t_end = 0.0;
  if (!detail::clip_to_box(ray, {origin_, origin_ + size_}, t_enter, t_end)) return std::nullopt;
  // A grid traversal (Amanatides and Woo) that leaps wherever the
  // clearance field vouches for free cells around the current one.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dx = ray.direction.x;
  const double dy = ray.direction.y;
  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const double delta_x = dx != 0.0 ? cell_.x / std::abs(dx) : kInf;
  const double delta_y = dy != 0.0 ? cell_.y / std::abs(dy) : kInf;
  // The ray parameter that moves the point by one cell along x or y,
  // whichever comes first.
  const double per_cell = std::min(delta_x, delta_y);
  int cx = 0;
  int cy = 0;
  double next_x = kInf;  // where the ray leaves the current column
  double next_y = kInf;  // ... and row
  auto start = [&](double t) {
    const Vec2 p = ray.at(t);
    cx = col_of(p.x);
    cy = row_of(p.y);
    if (dx != 0.0) next_x = (origin_.x + (cx + (step_x > 0 ? 1 : 0)) * cell_.x - ray.origin.x) / dx;
    if (dy != 0.0) next_y = (origin_.y + (cy + (step_y > 0 ? 1 : 0)) * cell_.y - ray.origin.y) / dy;
  };
  start(t_enter);
  while (true) {
    const int room = clear_[static_cast<std::size_t>(cy) * cols_ + cx];
    if (room == 0) return std::max(0.0, t_enter);
    if (room >= 3) {
      // Every cell within room - 1 of this one is free, and from its
      // boundary a move of room - 1 cells along each axis cannot leave them.
      t_enter += (room - 1) * per_cell;
      if (t_enter > t_end) return std::nullopt;
      start(t_enter);
      continue;
    }
    // A cell entered exactly at max range is still visited: hits at
    // max range count.
    if (next_x < next_y) {
      if (next_x > t_end) return std::nullopt;
      t_enter = next_x;
      cx += step_x;
      next_x += delta_x;
    } else {
      if (next_y > t_end) return std::nullopt;
      t_enter = next_y;
      cy += step_y;
      next_y += delta_y;
    }
    if (cx < 0 || cy < 0 || cx >= cols_ || cy >= rows_) return std::nullopt;
  }
}

double OccupancyMap::free_radius(Vec2 p) const {
  const Rect whole{origin_, origin_ + size_};
  // Outside the image everything is free up to the image itself.
  if (!whole.contains(p)) return detail::distance_to_box(whole, p);
  const int k = clear_cells(col_of(p.x), row_of(p.y));
  return k >= 1 ? (k - 1) * std::min(cell_.x, cell_.y) : 0.0;
}

double OccupancyMap::signed_distance(Vec2 p, double max_dist) const {
  const Rect whole{origin_, origin_ + size_};
  if (whole.contains(p)) {
    // Nothing occupied lies within k - 1 whole cells of p's cell, and the
    // cell k away is occupied (unless k saturated): search no farther.
    const int k = clear_cells(col_of(p.x), row_of(p.y));
    const double near = (k - 1) * std::min(cell_.x, cell_.y);
    if (k >= 1 && near >= max_dist) return max_dist;
    if (k < 255) max_dist = std::min(max_dist, (k + 1) * std::hypot(cell_.x, cell_.y));
  }
  // Cell ranges clamped in double before the int cast, so a far point or a
  // huge max_dist cannot overflow it; an empty range is then lo > hi.
  auto index = [](double v, double lo, double size, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / size), -1.0, static_cast<double>(n)));
  };
  const int c0 = std::max(index(p.x - max_dist, origin_.x, cell_.x, cols_), 0);
  const int c1 = std::min(index(p.x + max_dist, origin_.x, cell_.x, cols_), cols_ - 1);
  const int r0 = std::max(index(p.y - max_dist, origin_.y, cell_.y, rows_), 0);
  const int r1 = std::min(index(p.y + max_dist, origin_.y, cell_.y, rows_), rows_ - 1);
  double best = max_dist;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (!occupied(c, r)) continue;
      const Rect box = cell_rect(c, r);
      if (box.contains(p)) {
        // Inside an occupied cell: as deep as the nearest side of that cell.
        const double depth = std::min({p.x - box.min.x, box.max.x - p.x, p.y - box.min.y, box.max.y - p.y});
        best = std::min(best, -depth);
      } else {
        best = std::min(best, detail::distance_to_box(box, p));
      }
    }
  }
  return best;
}

}  // namespace formation::world
