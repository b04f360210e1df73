#include <gtest/gtest.h>

#include <cmath>

#include "render/scene_builder.hpp"

namespace formation::render {
namespace {

// Three robots facing a wall 2 m ahead in a 6 m box, recorded over 11 frames.
sim::Recording facing_wall() {
  sim::Recording rec;
  rec.dt_s = 0.1;
  const sim::Goal goal{{1.0, -2.0}, 0.1};
  rec.robots.push_back({"lead", sim::Role::leader, robot::x80(), goal});
  rec.robots.push_back({"f1", sim::Role::follower, robot::x80(), goal});
  rec.robots.push_back({"f2", sim::Role::follower, robot::x80(), sim::Goal{{2.0, 1.0}, 0.1}});
  for (int f = 0; f <= 10; ++f) {
    rec.times.push_back(0.1 * f);
    for (int id = 0; id < 3; ++id) {
      rec.poses.push_back({{0.01 * f, -1.0 + 1.0 * id}, 0.0});
      rec.twists.push_back({0.1, 0.0});
    }
  }
  return rec;
}

const world::World kBox({}, {}, geometry::Rect{{-3, -3}, {2, 3}}, std::nullopt);

TEST(SceneBuilder, TrailsGoalsAndLinksOfAFrame) {
  const sim::Recording rec = facing_wall();
  SceneOptions opt;
  const Scene s = scene_at(kBox, rec, 6, "t", opt);
  EXPECT_NEAR(s.time_s, 0.6, 1e-12);
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robots[0].poses.size(), 7u);  // frames 0..6
  EXPECT_EQ(s.robots[2].poses.back().position, rec.frame_poses(6)[2].position);
  EXPECT_EQ(s.goals.size(), 2u);  // a shared goal once
  ASSERT_EQ(s.links.size(), 2u);  // leader to each follower
  EXPECT_EQ(s.links[0], std::make_pair(std::size_t{0}, std::size_t{1}));
  EXPECT_TRUE(s.beams.empty());
  opt.trail_window_s = 0.25;
  EXPECT_EQ(scene_at(kBox, rec, 6, "t", opt).robots[0].poses.size(), 4u);  // frames 3..6
  opt.max_trail_points = 3;
  EXPECT_LE(scene_at(kBox, rec, 10, "t", opt).robots[0].poses.size(), 4u);
}

TEST(SceneBuilder, BeamsAreTheSensorsReadingsAtTheFrame) {
  const sim::Recording rec = facing_wall();
  SceneOptions opt;
  opt.beams = true;
  const Scene s = scene_at(kBox, rec, 0, "t", opt);
  ASSERT_EQ(s.beams.size(), 3 * robot::x80().sensors.size());
  // The front sonar (sensor 1) of the middle robot, at x 0.19, sees the wall at x = 2.
  const Beam& front = s.beams[robot::x80().sensors.size() + 1];
  EXPECT_EQ(front.robot, 1u);
  EXPECT_TRUE(front.hit);
  EXPECT_NEAR(front.from.x, 0.19, 1e-12);
  EXPECT_NEAR(front.to.x, 2.0, 1e-3);
  // Its rear sonar looks 3 m back to the wall at x = -3: out of its 2.55 m range.
  const Beam& rear = s.beams[robot::x80().sensors.size() + 4];
  EXPECT_FALSE(rear.hit);
  EXPECT_NEAR(distance(rear.from, rear.to), 2.55, 1e-9);
  // The left IR of the bottom robot sees the middle robot 0.62 m away (1 m apart, radii and mount).
  const Beam& left = s.beams[12];
  EXPECT_TRUE(left.hit);
  EXPECT_NEAR(left.to.y, -0.19, 5e-3);  // the nearer of its two rays, off the axis
}

TEST(SceneBuilder, RecordedReadingsAreDrawnAsTheyWereSensed) {
  // Readings the geometry would not give (a noisy sensor, a real robot):
  // every sensor of every robot read 40 % of its range.
  sim::Recording rec = facing_wall();
  const auto& sensors = robot::x80().sensors;
  rec.reading_offsets = {0, sensors.size(), 2 * sensors.size(), 3 * sensors.size()};
  for (std::size_t f = 0; f < rec.frame_count(); ++f) {
    for (int id = 0; id < 3; ++id) {
      for (const auto& s : sensors) rec.readings.push_back(sim::quantise({0.4 * s.max_range_m, true}, s.max_range_m));
    }
  }
  // ... but the rear sonar of the middle robot saw nothing in frame 2.
  rec.readings[2 * 3 * sensors.size() + sensors.size() + 4] = sim::kNoHit;
  SceneOptions opt;
  opt.beams = true;
  const Scene s = scene_at(kBox, rec, 2, "t", opt);
  ASSERT_EQ(s.beams.size(), 3 * sensors.size());
  for (std::size_t b = 0; b < s.beams.size(); ++b) {
    const auto& spec = sensors[b % sensors.size()];
    if (b == sensors.size() + 4) {
      EXPECT_FALSE(s.beams[b].hit);
      EXPECT_NEAR(distance(s.beams[b].from, s.beams[b].to), spec.max_range_m, 1e-9);
      continue;
    }
    EXPECT_TRUE(s.beams[b].hit) << b;
    EXPECT_NEAR(distance(s.beams[b].from, s.beams[b].to), 0.4 * spec.max_range_m, spec.max_range_m / 510.0) << b;
  }
}

TEST(SceneBuilder, TheBeamsLayerDrawsHitPointsInRed) {
  const sim::Recording rec = facing_wall();
  SceneOptions so;
  so.beams = true;
  const Scene s = scene_at(kBox, rec, 0, "t", so);
  ImageOptions opt;
  PixelBuffer with, without;
  opt.layers.beams = true;
  ASSERT_NO_THROW(draw_pixels(s, opt, with));
  opt.layers.beams = false;
  ASSERT_NO_THROW(draw_pixels(s, opt, without));
  ASSERT_EQ(with.width, without.width);
  // Where the middle robot's front sonar meets the wall, just inside it.
  const geometry::Vec2 px = world_to_pixel(s, opt, {1.99, 0.0});
  auto red_at = [&](const PixelBuffer& b) {
    const auto* p = b.data.data() + static_cast<std::size_t>(px.y) * b.stride + 4 * static_cast<std::size_t>(px.x);
    return p[2] > 180 && p[1] < 100 && p[0] < 100;  // B, G, R
  };
  EXPECT_TRUE(red_at(with));
  EXPECT_FALSE(red_at(without));
}

}  // namespace
}  // namespace formation::render
