#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "formation/render/final_image.hpp"
#include "support/png_probe.hpp"
#include "support/thrown.hpp"

// fontconfig 2.14 leaks a little while parsing its configuration the first
// time cairo picks a font; that is not ours to fix, so LeakSanitizer is told
// to ignore allocations made inside it (only a sanitizer build calls this hook).
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }

namespace formation::render {
namespace {

using ::formation::testing::Rgb8;

using geometry::Pose2;
using geometry::Rect;
using geometry::Vec2;

using Png = ::formation::testing::PngImage;

// Colour classes, wide enough that antialiasing and palette tweaks pass.
bool is_white(Rgb8 c) { return c.r >= 245 && c.g >= 245 && c.b >= 245; }
bool is_mid_grey(Rgb8 c) { return c.r >= 90 && c.r <= 170 && std::abs(c.r - c.g) <= 12 && std::abs(c.r - c.b) <= 12; }
bool is_dark(Rgb8 c) { return c.r <= 90 && c.g <= 90 && c.b <= 90; }
bool is_magenta(Rgb8 c) { return c.r >= 170 && c.b >= 170 && c.g <= 80; }
bool is_red(Rgb8 c) { return c.r >= 170 && c.g <= 80 && c.b <= 80; }
bool is_blue(Rgb8 c) { return c.b >= 160 && c.b >= c.r + 80 && c.b >= c.g + 40; }
bool is_saturated(Rgb8 c) {
  const int hi = std::max({c.r, c.g, c.b});
  const int lo = std::min({c.r, c.g, c.b});
  return hi - lo >= 80;
}

// Cairo caches font faces (and their fontconfig patterns) for the life of
// the process; freeing them at exit keeps LeakSanitizer's report to our own leaks.
class CairoStaticData : public ::testing::Environment {
 public:
  void TearDown() override { cairo_debug_reset_static_data(); }
};
const ::testing::Environment* const kCairoStaticData = ::testing::AddGlobalTestEnvironment(new CairoStaticData);

std::string temp_path(const std::string& name) { return (std::filesystem::path(::testing::TempDir()) / name).string(); }

// A 6 m x 4 m arena with a 1 m square obstacle and a circle.
world::World small_world() {
  std::vector<geometry::Polygon> polygons;
  polygons.push_back(*geometry::try_make_polygon({{2.0, 1.0}, {3.0, 1.0}, {3.0, 2.0}, {2.0, 2.0}}));
  std::vector<geometry::Circle> circles{{{1.0, 2.5}, 0.4}};
  return world::World(std::move(polygons), std::move(circles), Rect{{0.0, 0.0}, {6.0, 4.0}}, std::nullopt);
}

constexpr double kRadiusM = 0.19;
const Pose2 kFinalPose{{4.0, 1.0}, geometry::kPi / 2.0};
const Vec2 kGoal{5.0, 3.0};

Scene small_scene(const world::World& world) {
  RobotTrack robot{"r0", sim::Role::navigator, kRadiusM, {}};
  // A curve along the bottom, from (0.5, 0.5) to the final pose.
  constexpr int kSteps = 50;
  for (int i = 0; i <= kSteps; ++i) {
    const double s = static_cast<double>(i) / kSteps;
    robot.poses.push_back({{0.5 + 3.5 * s, 0.5 + 0.5 * s * s}, std::atan2(s, 3.5)});
  }
  robot.poses.push_back(kFinalPose);
  Scene scene{&world, {robot}, {{kGoal, 0.3}}, 12.34, "unit test"};
  return scene;
}

TEST(render_final_image, ImageSizeFollowsTheBoundsMarginAndOptions) {
  const world::World world = small_world();
  const Scene scene = small_scene(world);
  const std::string path = temp_path("render_size.png");

  // The box is 7 m x 5 m with the margin, drawn below the header band:
  // the width limits first (100 px/m) ...
  const ImageOptions wide{700, 1000, 0.5};
  ASSERT_NO_THROW(write_png(scene, path, wide));
  {
    const Png png(path);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 700);
    EXPECT_EQ(png.height(), 500 + header_height_px(wide));
  }
  // ... then the height does: what is left of 260 px under the header.
  const ImageOptions low{700, 260, 0.5};
  const int world_h = 260 - header_height_px(low);
  ASSERT_NO_THROW(write_png(scene, path, low));
  {
    const Png png(path);
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), static_cast<int>(std::lround(7.0 * world_h / 5.0)));
    EXPECT_EQ(png.height(), 260);
  }
  // Without caption and scale bar there is no header.
  ImageOptions bare{700, 1000, 0.5};
  bare.layers.caption = false;
  bare.layers.scale_bar = false;
  EXPECT_EQ(header_height_px(bare), 0);
}

TEST(render_final_image, WorldToPixelPutsTheViewBoxOnTheImageWithYUp) {
  const world::World world = small_world();
  const Scene scene = small_scene(world);
  const ImageOptions opt{700, 1000, 0.5};
  constexpr double kTolPx = 1e-9;
  const double top = header_height_px(opt);
  const Vec2 top_left = world_to_pixel(scene, opt, {-0.5, 4.5});
  EXPECT_NEAR(top_left.x, 0.0, kTolPx);
  EXPECT_NEAR(top_left.y, top, kTolPx);
  const Vec2 bottom_right = world_to_pixel(scene, opt, {6.5, -0.5});
  EXPECT_NEAR(bottom_right.x, 700.0, kTolPx);
  EXPECT_NEAR(bottom_right.y, top + 500.0, kTolPx);
}

TEST(render_final_image, WithoutBoundsTheBoxHoldsObstaclesGoalsAndTrails) {
  std::vector<geometry::Circle> circles{{{0.0, 0.0}, 1.0}};
  const world::World world({}, std::move(circles), std::nullopt, std::nullopt);
  Scene scene{&world, {}, {{{4.0, 0.0}, 0.5}}, 0.0, ""};
  scene.robots.push_back({"r", sim::Role::navigator, 0.25, {{{2.0, -1.5}, 0.0}, {{2.0, 0.5}, 0.0}}});
  // x: circle -1 .. goal 4.5; y: trail -1.75 .. circle 1; plus 0.5 m: 6.5 m x 3.75 m.
  const ImageOptions opt{650, 1000, 0.5};
  const std::string path = temp_path("render_no_bounds.png");
  ASSERT_NO_THROW(write_png(scene, path, opt));
  const Png png(path);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 650);
  EXPECT_EQ(png.height(), 375 + header_height_px(opt));
  const Vec2 corner = world_to_pixel(scene, opt, {-1.5, 1.5});
  EXPECT_NEAR(corner.x, 0.0, 1e-9);
  EXPECT_NEAR(corner.y, header_height_px(opt), 1e-9);
}

TEST(render_final_image, ProbesFindObstaclesGoalRobotAndFreeSpace) {
  const world::World world = small_world();
  const Scene scene = small_scene(world);
  const ImageOptions opt{700, 1000, 0.5};
  const std::string path = temp_path("render_probes.png");
  ASSERT_NO_THROW(write_png(scene, path, opt));
  const Png png(path);
  ASSERT_TRUE(png.ok());
  auto probe = [&](Vec2 world_point) { return png.at(world_to_pixel(scene, opt, world_point)); };

  EXPECT_PRED1(is_mid_grey, probe({2.5, 1.5})) << probe({2.5, 1.5});  // the square's interior
  EXPECT_PRED1(is_mid_grey, probe({1.0, 2.5})) << probe({1.0, 2.5});  // the circle's centre
  EXPECT_PRED1(is_magenta, probe(kGoal)) << probe(kGoal);
  EXPECT_PRED1(is_dark, probe({3.0, 0.0})) << probe({3.0, 0.0});     // the bottom wall
  EXPECT_PRED1(is_white, probe({1.5, 3.2})) << probe({1.5, 3.2});    // free floor
  EXPECT_PRED1(is_white, probe({6.25, 2.0})) << probe({6.25, 2.0});  // the margin outside the wall

  // Behind the centre, away from the heading line, which points forward.
  const Vec2 in_disc = kFinalPose.to_world({-0.5 * kRadiusM, 0.0});
  const Rgb8 disc = probe(in_disc);
  EXPECT_PRED1(is_saturated, disc) << disc;
  EXPECT_FALSE(is_red(disc) || is_blue(disc) || is_magenta(disc)) << "a navigator has its own colour: " << disc;
  // The heading line, halfway to the rim, is not the disc colour.
  const Rgb8 heading = probe(kFinalPose.to_world({0.5 * kRadiusM, 0.0}));
  EXPECT_FALSE(is_saturated(heading)) << heading;
}

TEST(render_final_image, LeaderIsRedAndFollowerBlue) {
  const world::World world = small_world();
  Scene scene{&world, {}, {}, 3.0, "roles"};
  const Pose2 leader{{4.5, 3.0}, 0.0};
  const Pose2 follower{{3.5, 3.0}, 0.0};
  scene.robots.push_back({"leader", sim::Role::leader, kRadiusM, {{{4.0, 3.0}, 0.0}, leader}});
  scene.robots.push_back({"f1", sim::Role::follower, kRadiusM, {{{3.0, 3.0}, 0.0}, follower}});
  const ImageOptions opt{700, 1000, 0.5};
  const std::string path = temp_path("render_roles.png");
  ASSERT_NO_THROW(write_png(scene, path, opt));
  const Png png(path);
  ASSERT_TRUE(png.ok());
  const Rgb8 red = png.at(world_to_pixel(scene, opt, leader.to_world({-0.5 * kRadiusM, 0.0})));
  const Rgb8 blue = png.at(world_to_pixel(scene, opt, follower.to_world({-0.5 * kRadiusM, 0.0})));
  EXPECT_PRED1(is_red, red) << red;
  EXPECT_PRED1(is_blue, blue) << blue;
}

TEST(render_final_image, OccupiedMapCellsAreGrey) {
  // 4 x 2 cells of 0.5 m from (1, 1); the bottom row has a run of three.
  std::vector<std::uint8_t> cells{0, 1, 1, 1,   // row 0, at y 1.0 .. 1.5
                                  1, 0, 0, 0};  // row 1, at y 1.5 .. 2.0
  world::OccupancyMap map(4, 2, std::move(cells), {1.0, 1.0}, {2.0, 1.0});
  const world::World world({}, {}, Rect{{0.0, 0.0}, {4.0, 3.0}}, std::move(map));
  const Scene scene{&world, {}, {}, 0.0, ""};
  const ImageOptions opt{500, 500, 0.5};
  const std::string path = temp_path("render_map.png");
  ASSERT_NO_THROW(write_png(scene, path, opt));
  const Png png(path);
  ASSERT_TRUE(png.ok());
  auto probe = [&](Vec2 world_point) { return png.at(world_to_pixel(scene, opt, world_point)); };
  EXPECT_PRED1(is_mid_grey, probe({1.75, 1.25})) << probe({1.75, 1.25});
  EXPECT_PRED1(is_mid_grey, probe({2.75, 1.25})) << probe({2.75, 1.25});
  EXPECT_PRED1(is_mid_grey, probe({1.25, 1.75})) << probe({1.25, 1.75});
  EXPECT_PRED1(is_white, probe({1.25, 1.25})) << probe({1.25, 1.25});
  EXPECT_PRED1(is_white, probe({2.25, 1.75})) << probe({2.25, 1.75});
}

TEST(render_final_image, WritingIntoAMissingDirectoryIsAFileErrorNamingThePath) {
  const world::World world = small_world();
  const Scene scene = small_scene(world);
  const std::string path = temp_path("no_such_dir_for_render/out.png");
  const std::string error = ::formation::testing::thrown<io::FileError>([&] { write_png(scene, path); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(render_final_image, BadOptionsAreRefusedSayingWhich) {
  const world::World world = small_world();
  const Scene scene = small_scene(world);
  const std::string path = temp_path("render_bad.png");
  const auto refusal = [&](const ImageOptions& opt) {
    return ::formation::testing::thrown<std::invalid_argument>([&] { write_png(scene, path, opt); });
  };
  EXPECT_NE(refusal({0, 100, 0.5}).find("width and height"), std::string::npos);
  EXPECT_NE(refusal({100, 100, -1.0}).find("margin"), std::string::npos);
  EXPECT_NE(refusal({100, 100, std::nan("")}).find("margin"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(render_final_image, EmptyAndOddTracksStillDraw) {
  const world::World world;
  Scene scene{&world, {}, {}, 0.0, ""};
  scene.robots.push_back({"none", sim::Role::navigator, kRadiusM, {}});
  scene.robots.push_back({"nan", sim::Role::navigator, kRadiusM, {{{std::nan(""), 0.0}, 0.0}, {{1.0, 1.0}, 0.0}}});
  EXPECT_NO_THROW(write_png(scene, temp_path("render_odd.png")));
}

}  // namespace
}  // namespace formation::render
