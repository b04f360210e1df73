#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "formation/geometry/vec2.hpp"
#include "random/stream.hpp"

// What the generated worlds (the standard worlds and the world families)
// share: their numbers in whole millimetres, and the cave's automaton.
// Private to the library.
namespace formation::world::detail {

// Positions are whole millimetres: k / 1000.0 is the double nearest the
// decimal k/1000, so the shortest decimal that to_yaml writes reads back as
// the very same double.
constexpr double kPerMetre = 1000.0;
inline double to_mm(double v) { return std::round(v * kPerMetre) / kPerMetre; }
inline geometry::Vec2 to_mm(geometry::Vec2 p) { return {to_mm(p.x), to_mm(p.y)}; }

// A cave's cellular automaton on an m x m grid (1 rock, 0 free; row-major):
// each cell rock with chance rock_fill, then rounds in which a cell is rock
// when at least 5 of its 3 x 3 block are (outside counts as rock, so the
// cave closes off at the edges).
std::vector<std::uint8_t> cave_automaton(int m, double rock_fill, random::Stream& rng);

}  // namespace formation::world::detail
