#pragma once

// The least separation of a set of discs, for whoever needs it exactly
// and at once (the simulation's first measure of sparse robots, the
// separation plot of a recorded run), private to the library.

#include <cstddef>
#include <span>
#include <vector>

#include "formation/geometry/vec2.hpp"

namespace formation::world {

/// The least separation over all pairs of discs i < j: centre distance
/// minus both radii, distance(c_i, c_j) - r_i - r_j exactly as written
/// there; +infinity for fewer than two. Discs whose centre or radius is not
/// finite are left out. By sort and sweep: sorted by their low end along
/// the axis they spread most on, a disc is compared only with those whose
/// low end is nearer than the best separation so far beyond its own high
/// end, since the separation is at least that gap; a typical set costs
/// O(n log n), not O(n^2). Reuses its buffer from call to call.
class LeastSeparation {
 public:
  double operator()(std::span<const geometry::Vec2> centers, std::span<const double> radii);

 private:
  struct Disc {
    double low;  // along the sweep axis, less the radius
    double high;
    std::size_t id;
  };
  std::vector<Disc> discs_;
};

}  // namespace formation::world
