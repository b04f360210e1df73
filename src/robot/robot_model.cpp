#include "formation/robot/robot_model.hpp"

#include "formation/geometry/angle.hpp"

namespace formation::robot {

RobotModel x80() {
  using geometry::deg_to_rad;
  RobotModel m;
  m.name = "x80";
  m.radius_m = 0.19;
  m.v_max_mps = 1.0;  // top speed 1 m/s (thesis section 5.1)
  // The X80's wheels are 0.31 m apart; at 1 m/s wheel speed that is ~6.5 rad/s.
  // Controllers ask for far less (omega_max 0.5 rad/s in appendix H).
  m.omega_max_radps = 6.0;
  struct Mount {
    double x, y, yaw_deg;
  };
  // x, y [m], yaw [deg] in the robot frame, as listed in DESIGN.md.
  const Mount sonars[] = {{0.14, 0.14, 45},      {0.19, 0.0, 0},    {0.14, -0.14, -45},
                          {-0.12, -0.125, -135}, {-0.18, 0.0, 180}, {-0.12, 0.125, 135}};
  const Mount irs[] = {{0.16, 0.10, 40},  {0.17, 0.04, 10},  {0.17, -0.04, -10}, {0.16, -0.10, -40},
                       {0.0, -0.12, -90}, {-0.18, 0.0, 180}, {0.0, 0.12, 90}};
  for (const Mount& s : sonars) {
    m.sensors.push_back({SensorKind::sonar, {{s.x, s.y}, deg_to_rad(s.yaw_deg)}, 0.08, 2.55, deg_to_rad(10.0), 3, 0.0});
  }
  for (const Mount& s : irs) {
    m.sensors.push_back(
        {SensorKind::infrared, {{s.x, s.y}, deg_to_rad(s.yaw_deg)}, 0.10, 0.80, deg_to_rad(5.0), 2, 0.0});
  }
  return m;
}

}  // namespace formation::robot
