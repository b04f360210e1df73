#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "world/disc_index.hpp"

namespace formation::world {
namespace {

using geometry::Vec2;

std::vector<std::uint32_t> near_ids(const DiscIndex& index, Vec2 p, double reach) {
  std::vector<std::uint32_t> ids;
  index.visit_near(p, reach, [&](const DiscIndex::Entry& e) { ids.push_back(e.id); });
  return ids;
}

TEST(DiscIndex, FindsEveryPointWithinReachOnceAgainstBruteForce) {
  std::mt19937_64 rng(5);
  for (int world = 0; world < 40; ++world) {
    std::uniform_int_distribution<int> count(1, 600);
    std::uniform_real_distribution<double> side(0.5, 80.0);
    const int n = count(rng);
    const double w = side(rng);
    std::uniform_real_distribution<double> coord(-w, w);
    std::vector<Vec2> pts;
    for (int i = 0; i < n; ++i) pts.push_back({coord(rng), coord(rng)});
    DiscIndex index;
    index.rebuild(pts, std::uniform_real_distribution<double>(0.2, 3.0)(rng));
    ASSERT_EQ(index.size(), pts.size());
    std::uniform_real_distribution<double> reach(0.0, w);
    for (int q = 0; q < 50; ++q) {
      // Queries inside and well outside the points' box.
      const Vec2 p{1.5 * coord(rng), 1.5 * coord(rng)};
      const double r = reach(rng);
      auto got = near_ids(index, p, r);
      std::vector<std::uint32_t> sorted = got;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_TRUE(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) << "an id visited twice";
      for (std::uint32_t id = 0; id < pts.size(); ++id) {
        if (distance(pts[id], p) <= r) {
          ASSERT_TRUE(std::binary_search(sorted.begin(), sorted.end(), id))
              << "world " << world << " query " << q << " missed id " << id;
        }
      }
      // The entries carry their points.
      index.visit_near(p, r, [&](const DiscIndex::Entry& e) { ASSERT_EQ(e.center, pts[e.id]); });
    }
  }
}

TEST(DiscIndex, FarApartPointsGetCoarserCellsNotAHugeGrid) {
  const std::vector<Vec2> pts = {{0.0, 0.0}, {1.0e7, -1.0e7}, {0.5, 0.5}};
  DiscIndex index;
  index.rebuild(pts, 1.0);
  EXPECT_GT(index.cell_size(), 1.0e4);
  EXPECT_EQ(near_ids(index, {1.0e7, -1.0e7}, 1.0).size() >= 1, true);
  const auto near_origin = near_ids(index, {0.0, 0.0}, 1.0);
  EXPECT_NE(std::find(near_origin.begin(), near_origin.end(), 2u), near_origin.end());
}

TEST(DiscIndex, RebuildReplacesThePointsAndEmptyIsEmpty) {
  DiscIndex index;
  index.rebuild(std::vector<Vec2>{{0, 0}, {1, 1}}, 1.0);
  index.rebuild(std::vector<Vec2>{{5, 5}}, 1.0);
  auto ids = near_ids(index, {5, 5}, 0.1);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], 0u);
  index.visit_near({0, 0}, 0.5, [](const DiscIndex::Entry& e) { EXPECT_EQ(e.center, (Vec2{5, 5})); });
  index.rebuild({}, 1.0);
  EXPECT_TRUE(near_ids(index, {5, 5}, 100.0).empty());
}

}  // namespace
}  // namespace formation::world
