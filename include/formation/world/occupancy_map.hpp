#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "formation/geometry/ray.hpp"
#include "formation/geometry/shapes.hpp"

namespace formation::world {

/// A map image that cannot be read or written; the message names the file
/// and says why.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A bitmap of occupied cells placed in the world, as Stage places a map:
/// the image covers `size` metres with its lower-left corner at `origin`.
/// Cell (col, row) has row 0 at the bottom (the image's last line).
class OccupancyMap {
 public:
  /// cols x rows cells, row-major from the bottom row; occupied[i] != 0 is occupied.
  OccupancyMap(int cols, int rows, std::vector<std::uint8_t> occupied, geometry::Vec2 origin, geometry::Vec2 size);

  /// The most pixels a map image may have: 50 million (about 300 MB while
  /// it is read, 100 MB once held), and at most this many on a side (what
  /// cairo decodes). Larger images are refused from their header, before
  /// anything is decoded.
  static constexpr std::uint64_t kMaxMapPixels = 50'000'000;
  static constexpr std::uint32_t kMaxMapSide = 32767;
  /// The largest map file read [bytes]; a PNG of kMaxMapPixels is far smaller.
  static constexpr std::uintmax_t kMaxPngBytes = 256u << 20;

  /// Loads a PNG: a pixel is occupied when it is dark (luminance < 0.5) and
  /// opaque (alpha >= 0.5). Only a regular file of at most kMaxPngBytes is
  /// read. Throws MapError naming the file when it is unreadable, not a
  /// PNG, damaged or too large.
  static OccupancyMap load_png(const std::string& path, geometry::Vec2 origin, geometry::Vec2 size);
  /// The same from the bytes of a PNG file; `name` names it in the error.
  static OccupancyMap decode_png(std::span<const std::uint8_t> bytes, geometry::Vec2 origin, geometry::Vec2 size,
                                 const std::string& name);

  /// Writes the map as a PNG that load_png reads back cell for cell: black
  /// occupied, white free, the top row first. Throws MapError when the file
  /// cannot be written.
  void save_png(const std::string& path) const;

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  geometry::Vec2 origin() const { return origin_; }
  geometry::Vec2 size() const { return size_; }
  /// Cell width and height [m].
  geometry::Vec2 cell_size() const { return cell_; }
  /// Whether a cell is occupied; cells outside the image are free.
  bool occupied(int col, int row) const {
    return col >= 0 && row >= 0 && col < cols_ && row < rows_ &&
           cells_[static_cast<std::size_t>(row) * cols_ + col] != 0;
  }
  /// The rectangle a cell covers.
  geometry::Rect cell_rect(int col, int row) const;
  /// Distance along the ray to the first occupied cell, if in range: a
  /// cell-by-cell grid traversal next to occupied cells, and leaps across
  /// the free space the clearance field vouches for elsewhere.
  std::optional<double> cast_ray(const geometry::Ray& ray) const;
  /// How many cells a cell is from the nearest occupied one in the
  /// chessboard metric (0: occupied; 1: an occupied cell touches it; capped
  /// at 255); every cell closer than that is free.
  int clear_cells(int col, int row) const { return clear_[static_cast<std::size_t>(row) * cols_ + col]; }
  /// A distance within which no cell around p is occupied (a lower bound
  /// of signed_distance from the clearance field; outside the image it
  /// counts only to the image's edge) [m].
  double free_radius(geometry::Vec2 p) const;
  /// Distance from p to the nearest occupied cell, negative inside one,
  /// capped at max_dist [m].
  double signed_distance(geometry::Vec2 p, double max_dist) const;

 private:
  int cols_;
  int rows_;
  std::vector<std::uint8_t> cells_;
  std::vector<std::uint8_t> clear_;  // clear_cells() of every cell
  geometry::Vec2 origin_;
  geometry::Vec2 size_;
  geometry::Vec2 cell_;
  geometry::Vec2 inv_cell_;  // cells per metre

  void build_clearance();
  // The cell holding p, clamped to the image.
  int col_of(double x) const;
  int row_of(double y) const;
};

}  // namespace formation::world
