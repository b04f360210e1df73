// libFuzzer target for the map reader: any bytes, read as a map image,
// must either give a map of at most OccupancyMap::kMaxMapPixels whose
// queries answer sanely, or be refused with a reason; never crash or trip
// a sanitizer. Built with clang (-fsanitize=fuzzer,address,undefined,
// float-cast-overflow) and run for a bounded time by `make test`
// (tests/CMakeLists.txt).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "formation/geometry/ray.hpp"
#include "formation/world/occupancy_map.hpp"

namespace world = formation::world;
using formation::geometry::Vec2;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Vec2 origin{-1.0, -2.0};
  const Vec2 extent{8.0, 6.0};
  std::optional<world::OccupancyMap> map;
  try {
    map = world::OccupancyMap::decode_png(std::span(data, size), origin, extent, "fuzz.png");
  } catch (const world::MapError& e) {
    // Refused, as it may be; never without a reason. Any other exception
    // escapes and is a finding.
    if (std::string(e.what()).empty()) __builtin_trap();
    return 0;
  }
  const auto pixels = static_cast<std::uint64_t>(map->cols()) * static_cast<std::uint64_t>(map->rows());
  if (map->cols() <= 0 || map->rows() <= 0 || pixels > world::OccupancyMap::kMaxMapPixels) __builtin_trap();
  // Points inside, on the edge of and outside the image; rays across it.
  const Vec2 points[] = {{0.0, 0.0}, {-1.0, -2.0}, {7.0, 4.0}, {3.3, 1.7}, {-50.0, 20.0}, {1e6, -1e6}};
  for (const Vec2 p : points) {
    const double d = map->signed_distance(p, 2.0);
    if (std::isnan(d) || d > 2.0) __builtin_trap();
    if (map->free_radius(p) < 0.0) __builtin_trap();
    for (int k = 0; k < 8; ++k) {
      const double a = 0.785398 * k + 0.1;
      const auto hit = map->cast_ray({p, {std::cos(a), std::sin(a)}, 5.0});
      if (hit && (*hit < 0.0 || *hit > 5.0)) __builtin_trap();
    }
  }
  return 0;
}
