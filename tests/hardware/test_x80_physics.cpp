// What the X80's raw numbers mean, against worked examples: sonar
// centimetres, the infrared curve, the encoder wrap-around and the right
// wheel's reversed sense, wheel speeds and odometry, the low-pass filter.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "formation/hardware/x80_physics.hpp"

namespace formation::hardware::x80 {
namespace {

TEST(X80Sonar, CentimetresAreMetresAnd255IsNoEcho) {
  EXPECT_EQ(sonar_range(0).range_m, 0.0);
  EXPECT_TRUE(sonar_range(0).hit);
  EXPECT_DOUBLE_EQ(sonar_range(37).range_m, 0.37);
  EXPECT_TRUE(sonar_range(254).hit);
  EXPECT_FALSE(sonar_range(255).hit);
  EXPECT_DOUBLE_EQ(sonar_range(255).range_m, 2.55);
  EXPECT_EQ(sonar_cm({1.234, true}), 123);
  EXPECT_EQ(sonar_cm({9.0, true}), 254);  // an echo is never "no echo"
  EXPECT_EQ(sonar_cm({1.0, false}), 255);
  for (int cm = 0; cm <= 255; ++cm) EXPECT_EQ(sonar_cm(sonar_range(static_cast<std::uint8_t>(cm))), cm);
}

TEST(X80Infrared, AdValuesAreVoltsOnAThreeVoltScale) {
  EXPECT_EQ(ad_volts(0), 0.0);
  EXPECT_DOUBLE_EQ(ad_volts(4095), 3.0);
  EXPECT_NEAR(ad_volts(1228), 0.8996, 1e-4);
  EXPECT_EQ(ad_value(3.0), 4095);
  EXPECT_EQ(ad_value(5.0), 4095);
  EXPECT_EQ(ad_value(-1.0), 0);
  for (int ad = 0; ad <= 4095; ++ad) EXPECT_EQ(ad_value(ad_volts(static_cast<std::uint16_t>(ad))), ad);
}

TEST(X80Infrared, TheCurveThroughItsPoints) {
  // The points of the sensor's data plot (thesis appendix F).
  const double points[][2] = {{2.3, 0.10},  {2.0, 0.12}, {1.7, 0.15}, {1.36, 0.20}, {0.9, 0.30},
                              {0.81, 0.35}, {0.7, 0.40}, {0.5, 0.60}, {0.4, 0.80}};
  for (const auto& p : points) {
    const Range r = infrared_range(p[0]);
    EXPECT_TRUE(r.hit) << p[0];
    EXPECT_NEAR(r.range_m, p[1], 1e-12) << p[0];
  }
  // Half way between 0.5 V (0.6 m) and 0.7 V (0.4 m), and between 1.36 V and 1.7 V.
  EXPECT_NEAR(infrared_range(0.6).range_m, 0.5, 1e-12);
  EXPECT_NEAR(infrared_range(1.53).range_m, 0.175, 1e-12);
  // Between 0.8 and 0.81 V on the segment of 0.81 V, not extrapolated from
  // the next (the thesis' table switches segments at 0.8 V).
  EXPECT_NEAR(infrared_range(0.805).range_m, 0.35 + 0.005 / 0.11 * 0.05, 1e-12);
  EXPECT_FALSE(infrared_range(0.39).hit);
  EXPECT_FALSE(infrared_range(0.0).hit);
  EXPECT_FALSE(infrared_range(std::nan("")).hit);
  EXPECT_TRUE(infrared_range(2.9).hit);
  EXPECT_EQ(infrared_range(2.9).range_m, 0.10);
}

TEST(X80Infrared, TheCurveFallsWithoutJumpsAndInvertsOnTheEmulatorsSide) {
  double last = infrared_range(0.4).range_m;
  for (double v = 0.401; v <= 2.3; v += 0.001) {
    const double d = infrared_range(v).range_m;
    EXPECT_LE(d, last + 1e-12) << v;
    EXPECT_LT(last - d, 0.0021) << v;  // at most the steepest segment's slope times the step
    last = d;
  }
  for (double d = 0.10; d <= 0.80; d += 0.005) {
    const Range back = infrared_range(infrared_volts({d, true}));
    EXPECT_TRUE(back.hit);
    EXPECT_NEAR(back.range_m, d, 1e-9) << d;
    // Through the 12-bit converter, as on the wire: within a millimetre or so.
    EXPECT_NEAR(infrared_range(ad_volts(ad_value(infrared_volts({d, true})))).range_m, d, 2e-3) << d;
  }
  EXPECT_FALSE(infrared_range(ad_volts(ad_value(infrared_volts({0.9, true})))).hit);
  EXPECT_FALSE(infrared_range(ad_volts(ad_value(infrared_volts({0.5, false})))).hit);
  EXPECT_EQ(infrared_range(infrared_volts({0.05, true})).range_m, 0.10);
}

TEST(X80Encoders, WrapAroundAt32767) {
  // Forward over the top: 32700 -> 32766 is 66 ticks, -> 0 one more, -> 50 fifty more.
  EXPECT_EQ(encoder_delta(32700, 50), 117);
  EXPECT_EQ(encoder_delta(50, 32700), -117);
  EXPECT_EQ(encoder_delta(0, 32766), -1);
  EXPECT_EQ(encoder_delta(32766, 0), 1);
  EXPECT_EQ(encoder_delta(100, 900), 800);
  EXPECT_EQ(encoder_delta(900, 100), -800);
  EXPECT_EQ(encoder_delta(5, 5), 0);
  EXPECT_EQ(encoder_advance(32766, 1), 0);
  EXPECT_EQ(encoder_advance(0, -1), 32766);
  EXPECT_EQ(encoder_advance(10, 2 * kEncoderModulus + 3), 13);
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> count(0, kEncoderModulus - 1), ticks(-16000, 16000);
  for (int i = 0; i < 10000; ++i) {
    const auto c = static_cast<std::uint16_t>(count(rng));
    const int t = ticks(rng);
    const std::uint16_t after = encoder_advance(c, t);
    ASSERT_LT(after, kEncoderModulus);
    ASSERT_EQ(encoder_delta(c, after), t) << c << " + " << t;
  }
}

TEST(X80Wheels, SpeedsInTicksAndTheReversedRightWheel) {
  // One revolution (800 ticks) is pi * 0.17 m: 1 m/s is 1497.9 ticks/s.
  EXPECT_NEAR(kMetresPerTick, std::acos(-1.0) * 0.17 / 800.0, 1e-15);
  EXPECT_EQ(ticks_per_s(1.0), 1498);
  EXPECT_EQ(ticks_per_s(0.2), 300);
  EXPECT_EQ(ticks_per_s(-0.2), -300);
  EXPECT_EQ(ticks_per_s(100.0), 32767);
  EXPECT_EQ(ticks_per_s(-100.0), -32768);
  EXPECT_EQ(ticks_per_s(std::nan("")), 0);
  // Turning left at 1 rad/s while going 0.2 m/s: the left wheel 0.155 m/s slower.
  const WheelSpeeds w = wheel_speeds(0.2, 1.0);
  EXPECT_NEAR(w.left_mps, 0.045, 1e-12);
  EXPECT_NEAR(w.right_mps, 0.355, 1e-12);
  const auto frames = drive(0.2, 0.0);
  EXPECT_EQ(frames[0], motor_velocity(Wheel::left, 300));
  EXPECT_EQ(frames[1], motor_velocity(Wheel::right, -300));
}

TEST(X80Odometry, StraightSpinAndArcAsWorkedOut) {
  const double rev = std::acos(-1.0) * 0.17;  // one wheel revolution [m]
  {
    // Both wheels one revolution forward: the right counter runs down.
    Odometry odo({{1.0, 2.0}, 0.0});
    odo.update(0, 0);
    EXPECT_EQ(odo.pose().position.x, 1.0);  // the first counts only set the reference
    odo.update(800, encoder_advance(0, -800));
    EXPECT_NEAR(odo.pose().position.x, 1.0 + rev, 1e-12);
    EXPECT_NEAR(odo.pose().position.y, 2.0, 1e-12);
    EXPECT_NEAR(odo.pose().theta, 0.0, 1e-12);
  }
  {
    // Half a revolution back on the left and forward on the right (both
    // counters down 400): a spin in place of rev / 0.31 rad.
    Odometry odo({{0.0, 0.0}, 0.0});
    odo.update(1000, 1000);
    odo.update(600, 600);
    EXPECT_NEAR(odo.pose().position.x, 0.0, 1e-12);
    EXPECT_NEAR(odo.pose().position.y, 0.0, 1e-12);
    EXPECT_NEAR(odo.pose().theta, rev / 0.31, 1e-12);
  }
  {
    // Left half a revolution, right a whole one: an arc about a centre
    // 3 x 0.155 m to the left, turning (rev / 2) / 0.31 rad.
    Odometry odo({{0.0, 0.0}, 0.0});
    odo.update(0, 0);
    odo.update(400, encoder_advance(0, -800));
    const double turn = 0.5 * rev / 0.31;
    const double radius = 3.0 * 0.155;
    EXPECT_NEAR(odo.pose().theta, turn, 1e-12);
    EXPECT_NEAR(odo.pose().position.x, radius * std::sin(turn), 1e-12);
    EXPECT_NEAR(odo.pose().position.y, radius * (1.0 - std::cos(turn)), 1e-12);
  }
  {
    // Across the counters' wrap, in small samples, it is one straight revolution.
    Odometry odo({{0.0, 0.0}, 0.0});
    std::uint16_t l = 32500, r = 200;
    odo.update(l, r);
    for (int i = 0; i < 16; ++i) {
      l = encoder_advance(l, 50);
      r = encoder_advance(r, -50);
      odo.update(l, r);
    }
    EXPECT_NEAR(odo.pose().position.x, rev, 1e-12);
    EXPECT_NEAR(odo.pose().theta, 0.0, 1e-12);
  }
}

TEST(X80LowPass, SmoothsWithItsFactorAndPassesTheFirstValue) {
  LowPass half(0.5);
  EXPECT_EQ(half(1.0), 1.0);
  EXPECT_EQ(half(3.0), 2.0);
  EXPECT_EQ(half(3.0), 2.5);
  half.reset();
  EXPECT_EQ(half(7.0), 7.0);
  LowPass none(1.0);
  EXPECT_EQ(none(1.0), 1.0);
  EXPECT_EQ(none(5.0), 5.0);
}

}  // namespace
}  // namespace formation::hardware::x80
