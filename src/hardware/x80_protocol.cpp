#include "formation/hardware/x80_protocol.hpp"

#include <algorithm>
#include <cassert>

namespace formation::hardware::x80 {

namespace {

constexpr std::uint8_t byte_of(auto v) { return static_cast<std::uint8_t>(v); }

// Little-endian writing and reading of packed fields.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) {
    out_.push_back(byte_of(v & 0xffu));
    out_.push_back(byte_of(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v & 0xffffu));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  template <std::size_t N>
  void u8s(const std::array<std::uint8_t, N>& a) {
    for (std::uint8_t v : a) u8(v);
  }
  template <std::size_t N>
  void u16s(const std::array<std::uint16_t, N>& a) {
    for (std::uint16_t v : a) u16(v);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return in_[pos_++]; }
  std::uint16_t u16() {
    const auto lo = static_cast<std::uint16_t>(in_[pos_]);
    const auto hi = static_cast<std::uint16_t>(in_[pos_ + 1]);
    pos_ += 2;
    return static_cast<std::uint16_t>(lo | (hi << 8));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    const std::uint32_t hi = u16();
    return lo | (hi << 16);
  }
  template <std::size_t N>
  void u8s(std::array<std::uint8_t, N>& a) {
    for (std::uint8_t& v : a) v = u8();
  }
  template <std::size_t N>
  void u16s(std::array<std::uint16_t, N>& a) {
    for (std::uint16_t& v : a) v = u16();
  }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

Frame to_board(MessageId id, std::vector<std::uint8_t> payload) {
  return {byte_of(Device::pms5005), 0, byte_of(id), std::move(payload)};
}

Frame to_host(MessageId id, std::vector<std::uint8_t> payload) {
  return {byte_of(Device::host), 0, byte_of(id), std::move(payload)};
}

std::vector<std::uint8_t> wheel_and_u16(Wheel wheel, std::uint16_t value) {
  std::vector<std::uint8_t> p{byte_of(wheel)};
  Writer(p).u16(value);
  return p;
}

std::optional<Wheel> wheel_of(std::uint8_t b) {
  if (b == byte_of(Wheel::left)) return Wheel::left;
  if (b == byte_of(Wheel::right)) return Wheel::right;
  return std::nullopt;
}

std::uint16_t u16_at(std::span<const std::uint8_t> p, std::size_t at) {
  return static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}

std::optional<Command> decode_system_param(std::span<const std::uint8_t> p) {
  if (p.size() < 3) return std::nullopt;
  const auto wheel = wheel_of(p[1]);
  if (!wheel) return std::nullopt;
  switch (static_cast<SystemParam>(p[0])) {
    case SystemParam::motor_polarity:
      if (p.size() != 3 || (p[2] != 0x01 && p[2] != 0xff)) return std::nullopt;
      return PolarityCommand{*wheel, static_cast<std::int8_t>(p[2] == 0x01 ? 1 : -1)};
    case SystemParam::sensor_usage:
      if (p.size() != 3 || p[2] > byte_of(ControlSensor::quadrature_encoder)) return std::nullopt;
      return ControlSensorCommand{*wheel, static_cast<ControlSensor>(p[2])};
    case SystemParam::control_method:
      if (p.size() != 3 || p[2] > byte_of(ControlMethod::velocity)) return std::nullopt;
      return ControlMethodCommand{*wheel, static_cast<ControlMethod>(p[2])};
    case SystemParam::position_pid:
    case SystemParam::velocity_pid:
      if (p.size() != 5 || p[2] < byte_of(PidGain::kp) || p[2] > byte_of(PidGain::ki)) return std::nullopt;
      return PidGainCommand{static_cast<SystemParam>(p[0]), *wheel, static_cast<PidGain>(p[2]), u16_at(p, 3)};
  }
  return std::nullopt;
}

}  // namespace

std::uint8_t crc8(std::span<const std::uint8_t> bytes, std::uint8_t start) {
  std::uint8_t reg = start;
  for (std::uint8_t b : bytes) {
    for (int bit = 0; bit < 8; ++bit) {
      const bool feedback = ((b ^ reg) & 0x01u) != 0;
      reg = byte_of(reg >> 1);
      if (feedback) reg = byte_of(reg ^ 0x8Cu);
      b = byte_of(b >> 1);
    }
  }
  return reg;
}

void append_frame(const Frame& frame, std::vector<std::uint8_t>& out) {
  assert(frame.payload.size() <= kMaxPayload);
  const std::size_t first = out.size();
  out.insert(out.end(), {kStx0, kStx1, frame.device, frame.reserved, frame.id, byte_of(frame.payload.size())});
  out.insert(out.end(), frame.payload.begin(), frame.payload.end());
  // From the device byte through the payload.
  const auto covered = std::span<const std::uint8_t>(out).subspan(first + 2);
  out.push_back(crc8(covered));
  out.push_back(kEtx0);
  out.push_back(kEtx1);
}

std::vector<std::uint8_t> encode_frame(const Frame& frame) {
  std::vector<std::uint8_t> out;
  out.reserve(kFrameOverhead + frame.payload.size());
  append_frame(frame, out);
  return out;
}

std::optional<Frame> decode_frame(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kFrameOverhead || bytes[0] != kStx0 || bytes[1] != kStx1) return std::nullopt;
  const std::size_t length = bytes[5];
  if (bytes.size() != kFrameOverhead + length) return std::nullopt;
  if (bytes[7 + length] != kEtx0 || bytes[8 + length] != kEtx1) return std::nullopt;
  if (crc8(bytes.subspan(2, 4 + length)) != bytes[6 + length]) return std::nullopt;
  Frame f{bytes[2], bytes[3], bytes[4], {}};
  f.payload.assign(bytes.begin() + 6, bytes.begin() + 6 + static_cast<std::ptrdiff_t>(length));
  return f;
}

Frame motor_velocity(Wheel wheel, std::int16_t ticks_per_s) {
  return to_board(MessageId::motor_velocity, wheel_and_u16(wheel, static_cast<std::uint16_t>(ticks_per_s)));
}

Frame motor_pwm(Wheel wheel, std::uint16_t pwm) { return to_board(MessageId::motor_pwm, wheel_and_u16(wheel, pwm)); }

Frame suspend() { return to_board(MessageId::suspend_resume, {0}); }
Frame resume() { return to_board(MessageId::suspend_resume, {1}); }

Frame wheel_polarity(Wheel wheel, std::int8_t polarity) {
  assert(polarity == 1 || polarity == -1);
  return to_board(MessageId::system_params,
                  {byte_of(SystemParam::motor_polarity), byte_of(wheel), static_cast<std::uint8_t>(polarity)});
}

Frame control_sensor(Wheel wheel, ControlSensor sensor) {
  return to_board(MessageId::system_params, {byte_of(SystemParam::sensor_usage), byte_of(wheel), byte_of(sensor)});
}

Frame control_method(Wheel wheel, ControlMethod method) {
  return to_board(MessageId::system_params, {byte_of(SystemParam::control_method), byte_of(wheel), byte_of(method)});
}

Frame pid_gain(SystemParam loop, Wheel wheel, PidGain gain, std::uint16_t value) {
  assert(loop == SystemParam::velocity_pid || loop == SystemParam::position_pid);
  std::vector<std::uint8_t> p{byte_of(loop), byte_of(wheel), byte_of(gain)};
  Writer(p).u16(value);
  return to_board(MessageId::system_params, std::move(p));
}

Frame request_feedback(Feedback stream, bool on) {
  return to_board(static_cast<MessageId>(stream), on ? std::vector<std::uint8_t>{} : std::vector<std::uint8_t>{0});
}

Frame keep_alive() { return to_board(MessageId::system_comms, {1}); }
Frame keep_alive_ack() { return to_host(MessageId::system_comms, {1}); }

std::optional<Command> decode_command(const Frame& frame) {
  const std::span<const std::uint8_t> p = frame.payload;
  switch (static_cast<MessageId>(frame.id)) {
    case MessageId::motor_velocity:
    case MessageId::motor_pwm: {
      if (p.size() != 3) return std::nullopt;
      const auto wheel = wheel_of(p[0]);
      if (!wheel) return std::nullopt;
      if (frame.id == byte_of(MessageId::motor_pwm)) return MotorPwmCommand{*wheel, u16_at(p, 1)};
      return MotorVelocityCommand{*wheel, static_cast<std::int16_t>(u16_at(p, 1))};
    }
    case MessageId::suspend_resume:
      if (p.size() != 1 || p[0] > 1) return std::nullopt;
      return SuspendResumeCommand{p[0] == 1};
    case MessageId::system_params:
      return decode_system_param(p);
    case MessageId::motor_feedback:
    case MessageId::custom_feedback:
    case MessageId::sensor_feedback:
    case MessageId::all_feedback:
      if (p.empty()) return FeedbackRequest{static_cast<Feedback>(frame.id), true};
      if (p.size() == 1 && p[0] == 0) return FeedbackRequest{static_cast<Feedback>(frame.id), false};
      return std::nullopt;
    case MessageId::system_comms:
      if (p.size() != 1) return std::nullopt;
      return KeepAlive{};
    default:
      return std::nullopt;
  }
}

Frame encode_command(const Command& command) {
  struct Encode {
    Frame operator()(const MotorVelocityCommand& c) const { return motor_velocity(c.wheel, c.ticks_per_s); }
    Frame operator()(const MotorPwmCommand& c) const { return motor_pwm(c.wheel, c.pwm); }
    Frame operator()(const SuspendResumeCommand& c) const { return c.resume ? resume() : suspend(); }
    Frame operator()(const PolarityCommand& c) const { return wheel_polarity(c.wheel, c.polarity); }
    Frame operator()(const ControlSensorCommand& c) const { return control_sensor(c.wheel, c.sensor); }
    Frame operator()(const ControlMethodCommand& c) const { return control_method(c.wheel, c.method); }
    Frame operator()(const PidGainCommand& c) const { return pid_gain(c.loop, c.wheel, c.gain, c.value); }
    Frame operator()(const FeedbackRequest& c) const { return request_feedback(c.stream, c.on); }
    Frame operator()(const KeepAlive&) const { return keep_alive(); }
  };
  return std::visit(Encode{}, command);
}

Frame encode_feedback(const MotorFeedback& f) {
  std::vector<std::uint8_t> p;
  p.reserve(kMotorFeedbackBytes);
  Writer w(p);
  w.u16s(f.potentiometer);
  w.u16s(f.current);
  // Encoder 1 pulse and speed, then encoder 2's.
  for (std::size_t i = 0; i < 2; ++i) {
    w.u16(f.encoder_pulse[i]);
    w.u16(f.encoder_speed[i]);
  }
  w.u8(f.encoder_direction);
  assert(p.size() == kMotorFeedbackBytes);
  return to_host(MessageId::motor_feedback, std::move(p));
}

Frame encode_feedback(const CustomFeedback& f) {
  std::vector<std::uint8_t> p;
  p.reserve(kCustomFeedbackBytes);
  Writer w(p);
  w.u16s(f.ad);
  w.u8(f.io_port);
  w.u16s(f.distance_left);
  w.u16s(f.distance_right);
  w.u8s(f.transponder_id);
  assert(p.size() == kCustomFeedbackBytes);
  return to_host(MessageId::custom_feedback, std::move(p));
}

Frame encode_feedback(const SensorFeedback& f) {
  std::vector<std::uint8_t> p;
  p.reserve(kSensorFeedbackBytes);
  Writer w(p);
  w.u8s(f.sonar_cm);
  // Alarm and detect of human sensor 1, then of sensor 2.
  for (std::size_t i = 0; i < 2; ++i) {
    w.u16(f.human_alarm[i]);
    w.u16(f.human_detect[i]);
  }
  w.u16(f.tilt_x);
  w.u16(f.tilt_y);
  w.u16s(f.overheat);
  w.u16(f.temperature);
  w.u16(f.infrared_range);
  w.u32(f.infrared_command);
  w.u16(f.main_battery);
  w.u16(f.dc_battery);
  w.u16(f.servo_battery);
  w.u16(f.reference_voltage);
  w.u16(f.potentiometer_voltage);
  assert(p.size() == kSensorFeedbackBytes);
  return to_host(MessageId::sensor_feedback, std::move(p));
}

std::optional<MotorFeedback> decode_motor_feedback(std::span<const std::uint8_t> payload) {
  if (payload.size() != kMotorFeedbackBytes) return std::nullopt;
  Reader r(payload);
  MotorFeedback f;
  r.u16s(f.potentiometer);
  r.u16s(f.current);
  for (std::size_t i = 0; i < 2; ++i) {
    f.encoder_pulse[i] = r.u16();
    f.encoder_speed[i] = r.u16();
  }
  f.encoder_direction = r.u8();
  return f;
}

std::optional<CustomFeedback> decode_custom_feedback(std::span<const std::uint8_t> payload) {
  if (payload.size() != kCustomFeedbackBytes) return std::nullopt;
  Reader r(payload);
  CustomFeedback f;
  r.u16s(f.ad);
  f.io_port = r.u8();
  r.u16s(f.distance_left);
  r.u16s(f.distance_right);
  r.u8s(f.transponder_id);
  return f;
}

std::optional<SensorFeedback> decode_sensor_feedback(std::span<const std::uint8_t> payload) {
  if (payload.size() != kSensorFeedbackBytes) return std::nullopt;
  Reader r(payload);
  SensorFeedback f;
  r.u8s(f.sonar_cm);
  for (std::size_t i = 0; i < 2; ++i) {
    f.human_alarm[i] = r.u16();
    f.human_detect[i] = r.u16();
  }
  f.tilt_x = r.u16();
  f.tilt_y = r.u16();
  r.u16s(f.overheat);
  f.temperature = r.u16();
  f.infrared_range = r.u16();
  f.infrared_command = r.u32();
  f.main_battery = r.u16();
  f.dc_battery = r.u16();
  f.servo_battery = r.u16();
  f.reference_voltage = r.u16();
  f.potentiometer_voltage = r.u16();
  return f;
}

void StreamDecoder::push(std::span<const std::uint8_t> bytes, bool ends_message) {
  // Compact before growing: what was read is never needed again.
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    boundary_ = boundary_ > start_ ? boundary_ - start_ : 0;
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  if (ends_message) boundary_ = buffer_.size();
}

void StreamDecoder::drop(std::size_t n) {
  start_ += n;
  stats_.dropped_bytes += n;
}

std::optional<Frame> StreamDecoder::next() {
  while (true) {
    const std::span<const std::uint8_t> in = std::span<const std::uint8_t>(buffer_).subspan(start_);
    // Hunt for the STX; a lone 0x5E at the very end may be its first half.
    std::size_t at = 0;
    while (at + 1 < in.size() && !(in[at] == kStx0 && in[at + 1] == kStx1)) ++at;
    if (at + 1 >= in.size()) {
      const std::size_t keep = (!in.empty() && in.back() == kStx0) ? 1 : 0;
      drop(in.size() - keep);
      return std::nullopt;
    }
    if (at > 0) {
      drop(at);
      continue;
    }
    if (start_ < boundary_ && boundary_ - start_ < 6) {
      ++stats_.truncated;  // the message ended inside the header
      drop(1);
      continue;
    }
    if (in.size() < 6) return std::nullopt;  // the header is not all here yet
    const std::size_t total = kFrameOverhead + in[5];
    if (start_ < boundary_ && start_ + total > boundary_) {
      // It would run past the end of its message: cut short.
      ++stats_.truncated;
      drop(1);
      continue;
    }
    if (in.size() < total) return std::nullopt;  // nor the rest of the frame
    const std::span<const std::uint8_t> candidate = in.first(total);
    if (candidate[total - 2] != kEtx0 || candidate[total - 1] != kEtx1) {
      ++stats_.bad_end;
      drop(1);
      continue;
    }
    if (crc8(candidate.subspan(2, total - 5)) != candidate[total - 3]) {
      ++stats_.bad_crc;
      drop(1);
      continue;
    }
    Frame f{candidate[2], candidate[3], candidate[4], {}};
    f.payload.assign(candidate.begin() + 6, candidate.end() - 3);
    start_ += total;
    ++stats_.frames;
    return f;
  }
}

void StreamDecoder::reset() {
  stats_.dropped_bytes += buffer_.size() - start_;
  buffer_.clear();
  start_ = 0;
  boundary_ = 0;
}

}  // namespace formation::hardware::x80
