// The X80 protocol codec: the CRC and whole frames against vectors derived
// from the protocol's description, every command and feedback packet
// round-tripped, and the streaming decoder fed split, garbled and cut
// frames.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string_view>
#include <vector>

#include "formation/hardware/x80_protocol.hpp"

namespace formation::hardware::x80 {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes bytes_of(std::string_view s) { return Bytes(s.begin(), s.end()); }

TEST(X80Crc, MatchesValuesDerivedByHand) {
  // One byte 0x01 from a zero register, bit by bit (least significant
  // first; xor 0x8C whenever the data bit differs from the bit shifted
  // out): the first bit feeds back (0x8C), the next seven are zero and
  // step the register 0x8C -> 0x46 -> 0x23 -> 0x9D -> 0xC2 -> 0x61 -> 0xBC -> 0x5E.
  EXPECT_EQ(crc8(Bytes{0x01}), 0x5E);
  // This register is CRC-8/MAXIM (polynomial 0x31 reflected, initial 0),
  // whose published check value over "123456789" is 0xA1.
  EXPECT_EQ(crc8(bytes_of("123456789")), 0xA1);
  EXPECT_EQ(crc8(Bytes{}), 0x00);
}

TEST(X80Crc, ContinuesOverBytesAlreadySeen) {
  const Bytes all = bytes_of("formation-x80");
  for (std::size_t cut = 0; cut <= all.size(); ++cut) {
    const auto head = std::span<const std::uint8_t>(all).first(cut);
    const auto tail = std::span<const std::uint8_t>(all).subspan(cut);
    EXPECT_EQ(crc8(tail, crc8(head)), crc8(all)) << cut;
  }
}

// Whole frames as the description lays them out, their CRCs over the bytes
// from the device through the payload computed by a separate bit-by-bit
// transcription of the description (in Python, checked against the hand
// values above), not by this code.
TEST(X80Frames, MatchVectorsDerivedFromTheDescription) {
  EXPECT_EQ(encode_frame(keep_alive()), (Bytes{0x5E, 0x02, 0x01, 0x00, 0xFF, 0x01, 0x01, 0x85, 0x5E, 0x0D}));
  EXPECT_EQ(encode_frame(suspend()), (Bytes{0x5E, 0x02, 0x01, 0x00, 0x1E, 0x01, 0x00, 0xB7, 0x5E, 0x0D}));
  EXPECT_EQ(encode_frame(request_feedback(Feedback::all, true)),
            (Bytes{0x5E, 0x02, 0x01, 0x00, 0x7F, 0x00, 0x21, 0x5E, 0x0D}));
  EXPECT_EQ(encode_frame(motor_velocity(Wheel::left, 100)),
            (Bytes{0x5E, 0x02, 0x01, 0x00, 0x1A, 0x03, 0x00, 0x64, 0x00, 0x15, 0x5E, 0x0D}));
  // -100 ticks/s: two's complement 0xFF9C, little-endian.
  EXPECT_EQ(encode_frame(motor_velocity(Wheel::right, -100)),
            (Bytes{0x5E, 0x02, 0x01, 0x00, 0x1A, 0x03, 0x01, 0x9C, 0xFF, 0x64, 0x5E, 0x0D}));
}

TEST(X80Frames, DecodeChecksFramingLengthAndCrc) {
  const Bytes good = encode_frame(motor_pwm(Wheel::right, 16384));
  const auto f = decode_frame(good);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(*f, motor_pwm(Wheel::right, 16384));
  for (std::size_t i = 0; i < good.size(); ++i) {
    Bytes bad = good;
    bad[i] ^= 0x10;
    EXPECT_FALSE(decode_frame(bad).has_value()) << "flipped byte " << i;
  }
  EXPECT_FALSE(decode_frame(std::span<const std::uint8_t>(good).first(good.size() - 1)).has_value());
  Bytes longer = good;
  longer.push_back(0);
  EXPECT_FALSE(decode_frame(longer).has_value());
  EXPECT_FALSE(decode_frame(Bytes{}).has_value());
}

TEST(X80Frames, CarryTheLongestPayload) {
  Frame f{0, 0, 42, Bytes(kMaxPayload, 0xA5)};
  const Bytes wire = encode_frame(f);
  EXPECT_EQ(wire.size(), kMaxFrame);
  EXPECT_EQ(decode_frame(wire), f);
}

std::vector<Command> every_command() {
  std::vector<Command> all;
  for (Wheel w : {Wheel::left, Wheel::right}) {
    for (std::int16_t t : {std::int16_t{0}, std::int16_t{1}, std::int16_t{-1}, std::int16_t{1498}, std::int16_t{-32768},
                           std::int16_t{32767}})
      all.push_back(MotorVelocityCommand{w, t});
    for (std::uint16_t pwm : {std::uint16_t{0}, std::uint16_t{16384}, std::uint16_t{32767}, std::uint16_t{65535}})
      all.push_back(MotorPwmCommand{w, pwm});
    all.push_back(PolarityCommand{w, 1});
    all.push_back(PolarityCommand{w, -1});
    for (ControlSensor s :
         {ControlSensor::single_potentiometer, ControlSensor::double_potentiometer, ControlSensor::quadrature_encoder})
      all.push_back(ControlSensorCommand{w, s});
    for (ControlMethod m : {ControlMethod::pwm, ControlMethod::position, ControlMethod::velocity})
      all.push_back(ControlMethodCommand{w, m});
    for (SystemParam loop : {SystemParam::velocity_pid, SystemParam::position_pid})
      for (PidGain g : {PidGain::kp, PidGain::kd, PidGain::ki}) all.push_back(PidGainCommand{loop, w, g, 300});
  }
  all.push_back(SuspendResumeCommand{false});
  all.push_back(SuspendResumeCommand{true});
  for (Feedback s : {Feedback::motor, Feedback::custom, Feedback::sensor, Feedback::all}) {
    all.push_back(FeedbackRequest{s, true});
    all.push_back(FeedbackRequest{s, false});
  }
  all.push_back(KeepAlive{});
  return all;
}

TEST(X80Commands, EveryCommandRoundTripsThroughTheWire) {
  for (const Command& c : every_command()) {
    const Frame sent = encode_command(c);
    EXPECT_EQ(sent.device, static_cast<std::uint8_t>(Device::pms5005));
    const auto received = decode_frame(encode_frame(sent));
    ASSERT_TRUE(received.has_value());
    const auto back = decode_command(*received);
    ASSERT_TRUE(back.has_value()) << "data id " << int{sent.id};
    EXPECT_EQ(*back, c) << "data id " << int{sent.id};
  }
}

TEST(X80Commands, PayloadsAreLaidOutAsTheBoardReadsThem) {
  EXPECT_EQ(wheel_polarity(Wheel::right, -1).payload, (Bytes{0x06, 0x01, 0xFF}));
  EXPECT_EQ(control_sensor(Wheel::left, ControlSensor::quadrature_encoder).payload, (Bytes{0x0D, 0x00, 0x02}));
  EXPECT_EQ(control_method(Wheel::right, ControlMethod::velocity).payload, (Bytes{0x0E, 0x01, 0x02}));
  EXPECT_EQ(pid_gain(SystemParam::velocity_pid, Wheel::left, PidGain::kd, 0x0102).payload,
            (Bytes{0x08, 0x00, 0x02, 0x02, 0x01}));
  EXPECT_EQ(motor_pwm(Wheel::left, 0x4000).id, 5);
  EXPECT_EQ(motor_velocity(Wheel::left, 0).id, 26);
  EXPECT_EQ(request_feedback(Feedback::sensor, false).payload, (Bytes{0}));
  EXPECT_TRUE(request_feedback(Feedback::motor, true).payload.empty());
  EXPECT_EQ(keep_alive_ack().device, static_cast<std::uint8_t>(Device::host));
}

TEST(X80Commands, UnknownOrMalformedAreNotCommands) {
  const std::vector<Frame> bad = {
      {1, 0, 99, {}},                 // an id the board's driver never sends
      {1, 0, 26, {0, 1}},             // velocity without its high byte
      {1, 0, 26, {2, 0, 0}},          // a third wheel
      {1, 0, 30, {2}},                // suspend/resume neither
      {1, 0, 7, {0x06, 0, 0}},        // polarity 0
      {1, 0, 7, {0x0d, 0, 9}},        // an unknown sensor
      {1, 0, 7, {0x08, 0, 4, 0, 0}},  // an unknown gain
      {1, 0, 7, {0x08, 0, 1, 0}},     // a gain without its high byte
      {1, 0, 7, {0x42, 0, 0}},        // an unknown parameter
      {1, 0, 125, {1}},               // a stream request that is neither on nor off
      {1, 0, 255, {}},                // a keep-alive without its byte
  };
  for (const Frame& f : bad) EXPECT_FALSE(decode_command(f).has_value()) << "data id " << int{f.id};
}

template <class Packet>
void randomize(Packet& p, std::mt19937& rng);

template <>
void randomize(MotorFeedback& p, std::mt19937& rng) {
  std::uniform_int_distribution<int> u16(0, 65535), u8(0, 255);
  for (auto& v : p.potentiometer) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.current) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.encoder_pulse) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.encoder_speed) v = static_cast<std::uint16_t>(u16(rng));
  p.encoder_direction = static_cast<std::uint8_t>(u8(rng));
}

template <>
void randomize(CustomFeedback& p, std::mt19937& rng) {
  std::uniform_int_distribution<int> u16(0, 65535), u8(0, 255);
  for (auto& v : p.ad) v = static_cast<std::uint16_t>(u16(rng));
  p.io_port = static_cast<std::uint8_t>(u8(rng));
  for (auto& v : p.distance_left) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.distance_right) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.transponder_id) v = static_cast<std::uint8_t>(u8(rng));
}

template <>
void randomize(SensorFeedback& p, std::mt19937& rng) {
  std::uniform_int_distribution<int> u16(0, 65535), u8(0, 255);
  for (auto& v : p.sonar_cm) v = static_cast<std::uint8_t>(u8(rng));
  for (auto& v : p.human_alarm) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.human_detect) v = static_cast<std::uint16_t>(u16(rng));
  for (auto& v : p.overheat) v = static_cast<std::uint16_t>(u16(rng));
  p.tilt_x = static_cast<std::uint16_t>(u16(rng));
  p.tilt_y = static_cast<std::uint16_t>(u16(rng));
  p.temperature = static_cast<std::uint16_t>(u16(rng));
  p.infrared_range = static_cast<std::uint16_t>(u16(rng));
  p.infrared_command = static_cast<std::uint32_t>(u16(rng)) << 16 | static_cast<std::uint32_t>(u16(rng));
  p.main_battery = static_cast<std::uint16_t>(u16(rng));
  p.dc_battery = static_cast<std::uint16_t>(u16(rng));
  p.servo_battery = static_cast<std::uint16_t>(u16(rng));
  p.reference_voltage = static_cast<std::uint16_t>(u16(rng));
  p.potentiometer_voltage = static_cast<std::uint16_t>(u16(rng));
}

TEST(X80Feedback, EveryPacketRoundTripsThroughTheWire) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    MotorFeedback m;
    CustomFeedback c;
    SensorFeedback s;
    randomize(m, rng);
    randomize(c, rng);
    randomize(s, rng);
    const auto fm = decode_frame(encode_frame(encode_feedback(m)));
    const auto fc = decode_frame(encode_frame(encode_feedback(c)));
    const auto fs = decode_frame(encode_frame(encode_feedback(s)));
    ASSERT_TRUE(fm && fc && fs);
    EXPECT_EQ(fm->id, 123);
    EXPECT_EQ(fc->id, 124);
    EXPECT_EQ(fs->id, 125);
    EXPECT_EQ(fm->payload.size(), kMotorFeedbackBytes);
    EXPECT_EQ(fc->payload.size(), kCustomFeedbackBytes);
    EXPECT_EQ(fs->payload.size(), kSensorFeedbackBytes);
    EXPECT_EQ(decode_motor_feedback(fm->payload), m);
    EXPECT_EQ(decode_custom_feedback(fc->payload), c);
    EXPECT_EQ(decode_sensor_feedback(fs->payload), s);
  }
}

TEST(X80Feedback, FieldsSitWhereThePackedLayoutPutsThem) {
  MotorFeedback m;
  m.encoder_pulse = {0x1234, 0x5678};
  m.encoder_speed = {0x0A0B, 0x0C0D};
  m.encoder_direction = 0x02;
  const Bytes pm = encode_feedback(m).payload;
  // 6 potentiometers and 6 currents (24 bytes), then pulse 1, speed 1, pulse 2, speed 2, direction.
  EXPECT_EQ((Bytes(pm.begin() + 24, pm.end())), (Bytes{0x34, 0x12, 0x0B, 0x0A, 0x78, 0x56, 0x0D, 0x0C, 0x02}));

  CustomFeedback c;
  c.ad[2] = 0x0301;  // AD channel 3: infrared sensor 2
  c.io_port = 0x77;
  const Bytes pc = encode_feedback(c).payload;
  EXPECT_EQ(pc[4], 0x01);
  EXPECT_EQ(pc[5], 0x03);
  EXPECT_EQ(pc[16], 0x77);

  SensorFeedback s;
  s.sonar_cm = {1, 2, 3, 4, 5, 6};
  s.infrared_range = 0x0456;
  s.infrared_command = 0x0A0B0C0D;
  s.main_battery = 0x0E0F;
  const Bytes ps = encode_feedback(s).payload;
  EXPECT_EQ((Bytes(ps.begin(), ps.begin() + 6)), (Bytes{1, 2, 3, 4, 5, 6}));
  // Human sensors (8), tilt (4), overheat (4), temperature (2): the first infrared at 24.
  EXPECT_EQ((Bytes(ps.begin() + 24, ps.begin() + 32)), (Bytes{0x56, 0x04, 0x0D, 0x0C, 0x0B, 0x0A, 0x0F, 0x0E}));
}

TEST(X80Feedback, WrongSizesAreRefused) {
  EXPECT_FALSE(decode_motor_feedback(Bytes(kMotorFeedbackBytes - 1)).has_value());
  EXPECT_FALSE(decode_custom_feedback(Bytes(kCustomFeedbackBytes + 1)).has_value());
  EXPECT_FALSE(decode_sensor_feedback(Bytes{}).has_value());
}

// ---------------------------------------------------------------------------

std::vector<Frame> sample_frames(std::mt19937& rng, int n) {
  std::vector<Frame> frames;
  const std::vector<Command> commands = every_command();
  for (int i = 0; i < n; ++i) {
    switch (i % 4) {
      case 0: {
        MotorFeedback m;
        randomize(m, rng);
        frames.push_back(encode_feedback(m));
        break;
      }
      case 1: {
        SensorFeedback s;
        randomize(s, rng);
        frames.push_back(encode_feedback(s));
        break;
      }
      case 2:
        frames.push_back(encode_command(commands[static_cast<std::size_t>(i) % commands.size()]));
        break;
      default:
        frames.push_back(keep_alive_ack());
    }
  }
  return frames;
}

std::vector<Frame> drain(StreamDecoder& d) {
  std::vector<Frame> out;
  while (auto f = d.next()) out.push_back(*f);
  return out;
}

bool is_subsequence(const std::vector<Frame>& want, const std::vector<Frame>& got) {
  std::size_t k = 0;
  for (const Frame& f : got)
    if (k < want.size() && f == want[k]) ++k;
  return k == want.size();
}

TEST(X80StreamDecoder, ReadsFramesSplitAtEveryByte) {
  std::mt19937 rng(1);
  const std::vector<Frame> frames = sample_frames(rng, 12);
  Bytes stream;
  for (const Frame& f : frames) append_frame(f, stream);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{50}, stream.size()}) {
    StreamDecoder d;
    std::vector<Frame> got;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      d.push(std::span<const std::uint8_t>(stream).subspan(at, std::min(chunk, stream.size() - at)));
      for (Frame& f : drain(d)) got.push_back(std::move(f));
    }
    EXPECT_EQ(got, frames) << "chunks of " << chunk;
    EXPECT_EQ(d.stats().frames, frames.size());
    EXPECT_EQ(d.stats().dropped_bytes, 0u);
  }
}

TEST(X80StreamDecoder, ResynchronisesAfterGarbageAndCountsIt) {
  std::mt19937 rng(2);
  const std::vector<Frame> frames = sample_frames(rng, 8);
  Bytes stream;
  std::size_t garbage = 0;
  for (const Frame& f : frames) {
    // Garbage with STX look-alikes in it.
    for (std::uint8_t g : {std::uint8_t{0x00}, kStx0, std::uint8_t{0x11}, kStx0, kStx1, std::uint8_t{0x03}}) {
      stream.push_back(g);
      ++garbage;
    }
    append_frame(f, stream);
  }
  StreamDecoder d;
  d.push(stream);
  EXPECT_EQ(drain(d), frames);
  EXPECT_EQ(d.stats().dropped_bytes, garbage);
}

TEST(X80StreamDecoder, RecoversTheFrameAfterOneCutShort) {
  std::mt19937 rng(3);
  const std::vector<Frame> frames = sample_frames(rng, 6);
  for (std::size_t cut = 1; cut < kFrameOverhead + kSensorFeedbackBytes; ++cut) {
    Bytes stream;
    const Bytes first = encode_frame(frames[1]);  // a sensor packet, cut short
    stream.insert(stream.end(), first.begin(), first.begin() + static_cast<std::ptrdiff_t>(cut));
    for (std::size_t i = 2; i < frames.size(); ++i) append_frame(frames[i], stream);
    StreamDecoder d;
    d.push(stream);
    const std::vector<Frame> want(frames.begin() + 2, frames.end());
    const std::vector<Frame> got = drain(d);
    // The frames after the cut all come through; a long-enough cut one may
    // hold the last of them back until more bytes show it is not a frame.
    std::vector<Frame> all_but_last(want.begin(), want.end() - 1);
    EXPECT_TRUE(is_subsequence(all_but_last, got)) << "cut at " << cut;
  }
}

TEST(X80StreamDecoder, DropsAFrameCutShortByTheEndOfItsDatagramAtOnce) {
  std::mt19937 rng(4);
  const std::vector<Frame> frames = sample_frames(rng, 4);
  const Bytes whole = encode_frame(frames[0]);
  StreamDecoder d;
  d.push(std::span<const std::uint8_t>(whole).first(whole.size() - 4), true);
  EXPECT_TRUE(drain(d).empty());
  const Bytes next = encode_frame(frames[1]);
  d.push(next, true);
  EXPECT_EQ(drain(d), (std::vector<Frame>{frames[1]}));
  EXPECT_GE(d.stats().truncated, 1u);
  EXPECT_EQ(d.buffered(), 0u);
}

TEST(X80StreamDecoder, BitFlipsNeverYieldABadFrameAndSpareTheOthers) {
  std::mt19937 rng(6);
  int spared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::vector<Frame> frames = sample_frames(rng, 6);
    Bytes stream;
    std::vector<std::size_t> starts;
    for (const Frame& f : frames) {
      starts.push_back(stream.size());
      append_frame(f, stream);
    }
    starts.push_back(stream.size());
    const std::size_t flip_at = std::uniform_int_distribution<std::size_t>(0, stream.size() - 1)(rng);
    stream[flip_at] ^= static_cast<std::uint8_t>(1u << std::uniform_int_distribution<int>(0, 7)(rng));
    std::size_t hit = 0;
    while (starts[hit + 1] <= flip_at) ++hit;
    StreamDecoder d;
    d.push(stream, true);
    const std::vector<Frame> got = drain(d);
    for (const Frame& f : got) {
      // Every frame out is a frame in: its bytes are somewhere in the stream.
      const Bytes wire = encode_frame(f);
      ASSERT_NE(std::search(stream.begin(), stream.end(), wire.begin(), wire.end()), stream.end());
    }
    std::vector<Frame> others;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (i != hit) others.push_back(frames[i]);
    // The flipped frame's length byte may swallow the frame after it.
    std::vector<Frame> surely;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (i != hit && i != hit + 1) surely.push_back(frames[i]);
    ASSERT_TRUE(is_subsequence(surely, got)) << "trial " << trial;
    spared += is_subsequence(others, got);
    EXPECT_EQ(std::count(got.begin(), got.end(), frames[hit]), 0) << "a flipped frame came through";
  }
  EXPECT_GT(spared, 300);
}

TEST(X80StreamDecoder, RandomGarbageYieldsOnlyFramesThatAreReallyThere) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uint64_t total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Bytes stream(4096);
    // Skewed toward the framing bytes, so candidates are many.
    for (auto& b : stream) {
      const int r = byte(rng);
      b = static_cast<std::uint8_t>(r < 40 ? kStx0 : r < 60 ? kStx1 : r < 70 ? kEtx1 : byte(rng));
    }
    StreamDecoder d;
    for (std::size_t at = 0; at < stream.size(); at += 100)
      d.push(std::span<const std::uint8_t>(stream).subspan(at, std::min<std::size_t>(100, stream.size() - at)));
    for (const Frame& f : drain(d)) {
      const Bytes wire = encode_frame(f);
      ASSERT_NE(std::search(stream.begin(), stream.end(), wire.begin(), wire.end()), stream.end());
    }
    total += d.stats().dropped_bytes + d.stats().bad_crc;
    // What it holds back is at most one frame's worth, waiting for its end.
    EXPECT_LE(d.buffered(), kMaxFrame);
  }
  EXPECT_GT(total, 0u);
}

}  // namespace
}  // namespace formation::hardware::x80
