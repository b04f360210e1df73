// Teleoperation's state machines: joystick events as the kernel lays them
// out, the dead-man, the dead zone, and the keyboard's hold.

#include <gtest/gtest.h>

#include "formation/hardware/teleop.hpp"

namespace formation::hardware {
namespace {

JoystickEvent axis(std::uint8_t n, std::int16_t v) { return {0, v, JoystickEvent::kAxis, n}; }
JoystickEvent button(std::uint8_t n, std::int16_t v) { return {0, v, JoystickEvent::kButton, n}; }

TEST(JoystickEvent, DecodesTheKernelsEightBytes) {
  // struct js_event { __u32 time; __s16 value; __u8 type; __u8 number; }, little-endian.
  const std::array<std::uint8_t, 8> bytes{0x10, 0x27, 0x00, 0x00, 0x01, 0x80, 0x02, 0x01};
  const JoystickEvent e = decode_joystick_event(bytes);
  EXPECT_EQ(e.time_ms, 10000u);
  EXPECT_EQ(e.value, -32767);
  EXPECT_TRUE(e.axis());
  EXPECT_FALSE(e.button());
  EXPECT_EQ(e.number, 1);
  EXPECT_EQ(encode_joystick_event(e), bytes);
  const JoystickEvent init{5, 1, JoystickEvent::kButton | JoystickEvent::kInit, 3};
  EXPECT_TRUE(decode_joystick_event(encode_joystick_event(init)).button());
}

TEST(JoystickTeleop, MovesOnlyWhileTheDeadManIsHeld) {
  TeleopOptions o;
  o.max_speed_mps = 0.4;
  o.max_turn_radps = 1.0;
  JoystickTeleop t(o);
  t.feed(axis(1, -32767));  // full forward
  EXPECT_EQ(t.command().v, 0.0);
  t.feed(button(0, 1));
  EXPECT_DOUBLE_EQ(t.command().v, 0.4);
  t.feed(axis(0, -32767));  // full left
  EXPECT_DOUBLE_EQ(t.command().omega, 1.0);
  t.feed(button(2, 0));  // another button changes nothing
  EXPECT_TRUE(t.deadman());
  t.feed(button(0, 0));
  EXPECT_EQ(t.command().v, 0.0);
  EXPECT_EQ(t.command().omega, 0.0);
  t.feed(button(0, 1));
  t.feed(axis(1, 32767));  // full back
  EXPECT_DOUBLE_EQ(t.command().v, -0.4);
}

TEST(JoystickTeleop, ReadsAStickNearTheCentreAsCentredAndGrowsFromZero) {
  TeleopOptions o;
  o.max_speed_mps = 1.0;
  o.deadzone = 0.1;
  JoystickTeleop t(o);
  t.feed(button(0, 1));
  t.feed(axis(1, -3000));  // under 10 %
  EXPECT_EQ(t.command().v, 0.0);
  t.feed(axis(1, -3300));  // just past it: barely moving
  EXPECT_GT(t.command().v, 0.0);
  EXPECT_LT(t.command().v, 0.01);
  t.feed(axis(1, static_cast<std::int16_t>(-0.55 * 32767)));  // half way past the dead zone
  EXPECT_NEAR(t.command().v, 0.5, 1e-4);
  t.feed(axis(1, -32768));  // the kernel's extreme
  EXPECT_DOUBLE_EQ(t.command().v, 1.0);
}

TEST(KeyboardTeleop, HoldsAKeyForItsTimeoutThenStops) {
  TeleopOptions o;
  o.max_speed_mps = 0.3;
  o.max_turn_radps = 0.8;
  o.key_timeout_s = 0.5;
  KeyboardTeleop k(o);
  EXPECT_EQ(k.command(0.0).v, 0.0);
  EXPECT_TRUE(k.key('w', 1.0));
  EXPECT_DOUBLE_EQ(k.command(1.4).v, 0.3);
  EXPECT_EQ(k.command(1.6).v, 0.0);
  EXPECT_TRUE(k.key('a', 2.0));
  EXPECT_DOUBLE_EQ(k.command(2.1).omega, 0.8);
  EXPECT_TRUE(k.key('d', 2.2));
  EXPECT_DOUBLE_EQ(k.command(2.3).omega, -0.8);
  EXPECT_TRUE(k.key('s', 2.4));
  EXPECT_DOUBLE_EQ(k.command(2.5).v, -0.3);
  EXPECT_TRUE(k.key(' ', 2.6));
  EXPECT_EQ(k.command(2.7).v, 0.0);
  EXPECT_FALSE(k.key('x', 3.0));
}

}  // namespace
}  // namespace formation::hardware

namespace formation::hardware {
namespace {

std::vector<std::uint8_t> bytes_of(std::initializer_list<JoystickEvent> events) {
  std::vector<std::uint8_t> out;
  for (const JoystickEvent& e : events) {
    const auto b = encode_joystick_event(e);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

TEST(JoystickStream, CutsEventsFromAnyPiecesOfTheStream) {
  const auto wire = bytes_of({{10, 1, JoystickEvent::kButton, 0}, {20, -32767, JoystickEvent::kAxis, 1}});
  JoystickStream s;
  std::vector<JoystickEvent> got;
  for (std::uint8_t b : wire) {
    s.push(std::span<const std::uint8_t>(&b, 1));
    while (auto e = s.next()) got.push_back(*e);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(got[0].button());
  EXPECT_EQ(got[1].value, -32767);
  EXPECT_FALSE(s.out_of_step());
}

TEST(JoystickStream, StepsBackIntoLineAfterStrayBytesAndSaysSo) {
  std::vector<std::uint8_t> wire = {0xff, 0x00, 0x7f};
  const auto release = bytes_of({{900, 0, JoystickEvent::kButton, 0}});
  wire.insert(wire.end(), release.begin(), release.end());
  JoystickStream s;
  s.push(wire);
  const auto e = s.next();
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->button());
  EXPECT_EQ(e->value, 0);
  EXPECT_EQ(e->time_ms, 900u);
  EXPECT_EQ(s.dropped_bytes(), 3u);
  EXPECT_TRUE(s.out_of_step());
  EXPECT_FALSE(s.out_of_step()) << "said once";
}

TEST(JoystickStream, TakesOnlyWhatTheKernelCanSend) {
  EXPECT_TRUE(plausible({0, 1, JoystickEvent::kButton | JoystickEvent::kInit, 200}));
  EXPECT_TRUE(plausible({0, -32767, JoystickEvent::kAxis, 63}));
  EXPECT_FALSE(plausible({0, 2, JoystickEvent::kButton, 0})) << "a button is 0 or 1";
  EXPECT_FALSE(plausible({0, 0, JoystickEvent::kAxis, 64})) << "no axis past ABS_CNT";
  EXPECT_FALSE(plausible({0, 0, 0x00, 0}));
  EXPECT_FALSE(plausible({0, 0, 0x03, 0}));
  EXPECT_FALSE(plausible({0, 0, 0x11, 0}));
}

TEST(JoystickTeleop, ReleaseForgetsTheDeadManAndTheStick) {
  JoystickTeleop t(TeleopOptions{});
  t.feed({0, 1, JoystickEvent::kButton, 0});
  t.feed({0, -32767, JoystickEvent::kAxis, 1});
  EXPECT_GT(t.command().v, 0.0);
  t.release();
  EXPECT_FALSE(t.deadman());
  t.feed({0, 1, JoystickEvent::kButton, 0});
  EXPECT_EQ(t.command().v, 0.0) << "the stick must move again";
}

}  // namespace
}  // namespace formation::hardware
