#include <gtest/gtest.h>

#include <cmath>

#include "formation/geometry/angle.hpp"
#include "formation/robot/robot_model.hpp"

namespace formation::robot {
namespace {

using geometry::deg_to_rad;

constexpr double kTol = 1e-9;
// The thesis puts the front corner sonars at (0.14, +-0.14), 0.198 m from
// the centre: 8 mm outside the 0.19 m disc. Mounts may stick out this much.
constexpr double kMountProtrusionTol_m = 0.01;

struct Mount {
  double x_m, y_m, yaw_deg;
};

// DESIGN.md / thesis tables 7.4 and 7.6.
constexpr Mount kSonars[] = {{0.14, 0.14, 45},      {0.19, 0.0, 0},    {0.14, -0.14, -45},
                             {-0.12, -0.125, -135}, {-0.18, 0.0, 180}, {-0.12, 0.125, 135}};
constexpr Mount kInfrared[] = {{0.16, 0.10, 40},  {0.17, 0.04, 10},  {0.17, -0.04, -10}, {0.16, -0.10, -40},
                               {0.0, -0.12, -90}, {-0.18, 0.0, 180}, {0.0, 0.12, 90}};

void expect_mount(const RangeSensorSpec& s, const Mount& m, int index) {
  EXPECT_NEAR(s.mount.position.x, m.x_m, kTol) << "sensor " << index;
  EXPECT_NEAR(s.mount.position.y, m.y_m, kTol) << "sensor " << index;
  // 180 and -180 are the same mounting; compare as directions.
  EXPECT_NEAR(geometry::angle_diff(s.mount.theta, deg_to_rad(m.yaw_deg)), 0.0, kTol) << "sensor " << index;
  EXPECT_GT(s.mount.theta, -geometry::kPi) << "sensor " << index;
  EXPECT_LE(s.mount.theta, geometry::kPi) << "sensor " << index;
}

TEST(X80, FootprintAndDriveLimits) {
  const RobotModel m = x80();
  EXPECT_EQ(m.name, "x80");
  EXPECT_NEAR(m.radius_m, 0.19, kTol);  // 0.38 m diameter disc
  EXPECT_NEAR(m.v_max_mps, 1.0, kTol);  // top speed 1 m/s
  EXPECT_GT(m.omega_max_radps, 0.0);
}

TEST(X80, SixSonarsThenSevenInfrared) {
  const RobotModel m = x80();
  ASSERT_EQ(m.sensors.size(), 13u);
  ASSERT_EQ(kX80FirstInfrared, 6);
  for (int i = 0; i < 6; ++i) {
    const RangeSensorSpec& s = m.sensors[static_cast<std::size_t>(i)];
    EXPECT_EQ(s.kind, SensorKind::sonar) << "sensor " << i;
    EXPECT_NEAR(s.min_range_m, 0.08, kTol);
    EXPECT_NEAR(s.max_range_m, 2.55, kTol);
    EXPECT_NEAR(s.fov_rad, deg_to_rad(10.0), kTol);
    EXPECT_EQ(s.rays, 3);
    expect_mount(s, kSonars[i], i);
  }
  for (int i = 0; i < 7; ++i) {
    const RangeSensorSpec& s = m.sensors[static_cast<std::size_t>(kX80FirstInfrared + i)];
    EXPECT_EQ(s.kind, SensorKind::infrared) << "infrared " << i;
    EXPECT_NEAR(s.min_range_m, 0.10, kTol);
    EXPECT_NEAR(s.max_range_m, 0.80, kTol);
    EXPECT_NEAR(s.fov_rad, deg_to_rad(5.0), kTol);
    EXPECT_EQ(s.rays, 2);
    expect_mount(s, kInfrared[i], kX80FirstInfrared + i);
  }
}

TEST(X80, MountsSitOnTheFootprintAndLookOutward) {
  const RobotModel m = x80();
  int strictly_inside = 0;
  for (std::size_t i = 0; i < m.sensors.size(); ++i) {
    const RangeSensorSpec& s = m.sensors[i];
    const double r = geometry::norm(s.mount.position);
    EXPECT_LE(r, m.radius_m + kMountProtrusionTol_m) << "sensor " << i;
    if (r <= m.radius_m + kTol) ++strictly_inside;
    // Each sensor looks away from the centre: a mirrored yaw (the thesis
    // code's fault) would point it across the body.
    EXPECT_GT(geometry::dot(s.mount.position, geometry::unit(s.mount.theta)), 0.5 * r) << "sensor " << i;
    EXPECT_GE(s.noise_sd_m, 0.0);
  }
  // Only the two front corner sonars stick out.
  EXPECT_EQ(strictly_inside, 11);
}

}  // namespace
}  // namespace formation::robot
