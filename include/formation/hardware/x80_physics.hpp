#pragma once

// What the X80's raw numbers mean (thesis appendix M, X80_Constants.h, and
// appendix F, the Player driver): sonar centimetres, infrared AD values
// through the sensor's voltage-to-distance curve, encoder counts that wrap
// and a right wheel mounted the other way round, wheel speeds in encoder
// ticks, odometry, and the low-pass filter on the readings. Both sides use
// these: the driver to read a robot, the emulator to answer like one.

#include <array>
#include <cstdint>
#include <optional>

#include "formation/geometry/angle.hpp"
#include "formation/geometry/pose2.hpp"
#include "formation/hardware/x80_protocol.hpp"

namespace formation::hardware::x80 {

inline constexpr double kWheelDiameterM = 0.17;   ///< X80_WHEEL_DIAMETER
inline constexpr double kWheelToCentreM = 0.155;  ///< X80_MIN_TURN_RADIUS: half the track
inline constexpr int kTicksPerRevolution = 800;   ///< X80_WHEEL_TICKS_PER_REV
/// The encoder counter restarts after this many ticks (X80_MAX_ENCODER_TICKS):
/// it counts 0 .. 32766 and wraps.
inline constexpr int kEncoderModulus = 32767;
inline constexpr double kMetresPerTick = geometry::kPi * kWheelDiameterM / kTicksPerRevolution;
/// How often the board sends each requested feedback stream (20 Hz) [s].
inline constexpr double kFeedbackPeriodS = 0.05;
/// The X80's top wheel speed (the board clips set points beyond it) [m/s].
inline constexpr double kTopWheelSpeedMps = 1.0;
/// The AD converter: 12 bits over 0 to 3 V (X80_AD_MULTIPLIER).
inline constexpr double kAdFullScaleV = 3.0;
inline constexpr int kAdMax = 4095;
/// A sonar reads this many centimetres when nothing echoes within range.
inline constexpr std::uint8_t kSonarNothing = 255;
inline constexpr double kSonarMaxM = kSonarNothing / 100.0;
/// The farthest the infrared curve reaches (its last point, 0.4 V) [m].
inline constexpr double kInfraredMaxM = 0.80;
inline constexpr int kSonars = 6;
inline constexpr int kInfrareds = 7;

/// A reading as the controllers take it: nearest hit, or nothing in range.
struct Range {
  double range_m = 0.0;
  bool hit = false;
};

/// A sonar's centimetres as a range: kSonarNothing is no echo.
Range sonar_range(std::uint8_t cm);
/// The centimetres a sonar reports for an echo at range_m, or for none.
std::uint8_t sonar_cm(const Range& r);

double ad_volts(std::uint16_t ad);
/// The AD value nearest a voltage, clamped to the converter's range.
std::uint16_t ad_value(double volts);

/// The distance an infrared sensor's voltage means, linear between the
/// points of its curve (0.1 m at 2.3 V ... 0.8 m at 0.4 V); below 0.4 V
/// nothing is within 0.8 m; above 2.3 V the object is 0.1 m away or closer.
Range infrared_range(double volts);
/// The voltage the sensor puts out for an object at distance_m (the curve
/// inverted), or for nothing in range.
double infrared_volts(const Range& r);

/// Ticks a counter moved from `previous` to `current`, wrap-around taken
/// into account: the change modulo kEncoderModulus nearest zero.
int encoder_delta(std::uint16_t previous, std::uint16_t current);
/// The counter after moving `ticks` (negative: backwards) from `count`.
std::uint16_t encoder_advance(std::uint16_t count, int ticks);

/// A wheel's speed [m/s] as encoder ticks per second, rounded and clamped
/// to what the message carries.
std::int16_t ticks_per_s(double speed_mps);
double speed_mps(double ticks_per_second);

/// The wheel speeds of a unicycle twist: v -/+ omega times half the track.
struct WheelSpeeds {
  double left_mps = 0.0;
  double right_mps = 0.0;
};
WheelSpeeds wheel_speeds(double v_mps, double omega_radps);
/// The two velocity messages (26) that drive the robot at (v, omega), left
/// then right; the right wheel is mounted reversed, so it is sent the
/// negated speed, as the thesis' driver does.
std::array<Frame, 2> drive(double v_mps, double omega_radps);

/// Dead reckoning from the two encoders. The first counts only set the
/// reference; after that each pair of counts moves the pose along the arc
/// the two wheels' travel describe (exact for constant wheel speeds
/// between samples). The right encoder counts down as its wheel rolls
/// forward.
class Odometry {
 public:
  explicit Odometry(const geometry::Pose2& start) : pose_(start) {}

  void update(std::uint16_t left_count, std::uint16_t right_count);
  /// The same, from the travel of each wheel [m] since the last update.
  void advance(double left_m, double right_m);

  const geometry::Pose2& pose() const { return pose_; }
  bool started() const { return started_; }

 private:
  geometry::Pose2 pose_;
  bool started_ = false;
  std::uint16_t left_ = 0;
  std::uint16_t right_ = 0;
};

/// The driver's low-pass filter y[i] = alpha x[i] + (1 - alpha) y[i-1];
/// the first value passes unfiltered; alpha 1 is no filter.
class LowPass {
 public:
  explicit LowPass(double alpha = 1.0);
  double operator()(double x);
  void reset() { y_.reset(); }

 private:
  double alpha_;
  std::optional<double> y_;
};

}  // namespace formation::hardware::x80
