#pragma once

// The cave world's bitmap: a cellular automaton on a coarse grid,
// upsampled, roughened and blurred into smooth walls, cut to one connected
// region of the free area asked for (docs/worlds.md). Private to the
// library; the scenario layer sizes the arena and places the robots.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "random/stream.hpp"

namespace formation::world {

/// A square bitmap, row-major from the bottom row (OccupancyMap's layout).
struct CaveBitmap {
  int n = 0;                         ///< cells per side
  std::vector<std::uint8_t> rock;    ///< 1: occupied
  std::vector<std::uint8_t> centre;  ///< 1: a footprint centred anywhere in the cell is clear
  std::size_t free_cells = 0;
};

/// Cell (col, row)'s index in an n x n bitmap.
inline std::size_t cave_cell(int n, int col, int row) { return static_cast<std::size_t>(row) * n + col; }

/// Builds an n x n cave with target_cells free cells into `out`: the
/// threshold is set from the field's histogram so that the walls thicken
/// or thin evenly to the area asked for (a couple of rounds, since filling
/// pockets and slivers takes some), and the small excess is trimmed from
/// the region's far end in breadth-first order, which keeps it connected
/// (each cell joins after the neighbour it was reached from). Returns the
/// free cells it could offer; when fewer than asked, `out` is unchanged
/// (the caller draws again, or grows).
std::size_t make_cave(int n, std::size_t target_cells, random::Stream& rng, CaveBitmap& out);

}  // namespace formation::world
