#include "emulator/x80_board.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "formation/robot/kinematics.hpp"

namespace formation::emulator {

using geometry::Circle;
using geometry::Pose2;

namespace {

// The encoders' sense as mounted: the right one counts down as its wheel
// rolls forward (thesis appendix F), before any polarity set.
constexpr int kMountSense[2] = {1, -1};
// PWM is 0 to 32767 with 16384 neutral on the PMS5005; the emulator maps
// it linearly onto the top wheel speed.
constexpr double kPwmNeutral = 16384.0;

std::size_t index_of(x80::Wheel w) { return w == x80::Wheel::left ? 0 : 1; }

}  // namespace

X80Board::X80Board(std::shared_ptr<const world::World> world, const Pose2& start, BoardOptions options)
    : world_(std::move(world)),
      model_(robot::x80()),
      options_(options),
      pose_(start),
      noise_(1, 0, static_cast<std::uint64_t>(random::Purpose::range_noise)),
      rig_(model_, model_.radius_m),
      readings_(model_.sensors.size()) {
  assert(world_ && options_.feedback_period_s > 0.0 && options_.step_s > 0.0 && options_.watchdog_s > 0.0);
}

void X80Board::set_wheel(x80::Wheel w, double forward_mps) {
  wheel_[index_of(w)] = std::clamp(forward_mps, -options_.top_wheel_speed_mps, options_.top_wheel_speed_mps);
}

void X80Board::apply(const x80::Command& command) {
  struct Apply {
    X80Board& b;
    void operator()(const x80::MotorVelocityCommand& c) const {
      // The set point is in the encoder's ticks, so in its sense.
      const std::size_t i = index_of(c.wheel);
      b.set_wheel(c.wheel, c.ticks_per_s * x80::kMetresPerTick * kMountSense[i] * b.polarity_[i]);
    }
    void operator()(const x80::MotorPwmCommand& c) const {
      const std::size_t i = index_of(c.wheel);
      const double duty = std::clamp((c.pwm - kPwmNeutral) / kPwmNeutral, -1.0, 1.0);
      b.set_wheel(c.wheel, duty * b.options_.top_wheel_speed_mps * kMountSense[i] * b.polarity_[i]);
    }
    void operator()(const x80::SuspendResumeCommand& c) const {
      if (!c.resume) b.wheel_[0] = b.wheel_[1] = 0.0;
    }
    void operator()(const x80::PolarityCommand& c) const { b.polarity_[index_of(c.wheel)] = c.polarity; }
    // The emulated wheels follow their set points exactly, whatever the
    // sensor, the method and the gains.
    void operator()(const x80::ControlSensorCommand&) const {}
    void operator()(const x80::ControlMethodCommand&) const {}
    void operator()(const x80::PidGainCommand&) const {}
    void operator()(const x80::FeedbackRequest& c) const {
      const bool all = c.stream == x80::Feedback::all;
      if (all || c.stream == x80::Feedback::motor) b.stream_motor_ = c.on;
      if (all || c.stream == x80::Feedback::custom) b.stream_custom_ = c.on;
      if (all || c.stream == x80::Feedback::sensor) b.stream_sensor_ = c.on;
    }
    void operator()(const x80::KeepAlive&) const {}
  };
  std::visit(Apply{*this}, command);
}

void X80Board::receive(const x80::Frame& frame, double now, std::vector<x80::Frame>& out) {
  ++stats_.frames;
  if (frame.device != static_cast<std::uint8_t>(x80::Device::pms5005)) {
    ++stats_.ignored;
    return;
  }
  // Any frame for the board feeds the watchdog and brings the streams back.
  last_heard_ = std::max(now, now_);
  heard_ = true;
  watchdog_tripped_ = false;
  const auto command = x80::decode_command(frame);
  if (!command) {
    ++stats_.ignored;
    return;
  }
  apply(*command);
  if (std::holds_alternative<x80::KeepAlive>(*command)) out.push_back(x80::keep_alive_ack());
}

void X80Board::step(double dt, std::span<const Circle> others) {
  const robot::Twist twist{0.5 * (wheel_[0] + wheel_[1]), (wheel_[1] - wheel_[0]) / (2.0 * x80::kWheelToCentreM)};
  Pose2 next = robot::integrate_arc(pose_, twist, dt);
  if (next.position.x != pose_.position.x || next.position.y != pose_.position.y) {
    // A move into an obstacle or another robot is not carried out; the
    // wheels still turn (they slip), so the encoders still count.
    const double r = model_.radius_m;
    bool blocked = world_->clearance({next.position, r}, r) < 0.0;
    for (const Circle& o : others) {
      const double reach = r + o.radius;
      if (norm2(next.position - o.center) < reach * reach) blocked = true;
    }
    if (blocked) {
      next.position = pose_.position;
      ++stats_.stalls;
    }
  }
  pose_ = next;
  for (std::size_t i = 0; i < 2; ++i) {
    const int sense = kMountSense[i] * polarity_[i];
    speed_ticks_[i] = sense * wheel_[i] / x80::kMetresPerTick;
    travel_ticks_[i] += speed_ticks_[i] * dt;
    const double whole = std::trunc(travel_ticks_[i]);
    travel_ticks_[i] -= whole;
    count_[i] = x80::encoder_advance(count_[i], static_cast<int>(whole));
  }
}

void X80Board::emit(std::vector<x80::Frame>& out, std::span<const Circle> others) {
  if (stream_motor_) {
    x80::MotorFeedback m;
    for (std::size_t i = 0; i < 2; ++i) {
      m.encoder_pulse[i] = count_[i];
      m.encoder_speed[i] = static_cast<std::uint16_t>(std::min(std::round(std::abs(speed_ticks_[i])), 65535.0));
      if (speed_ticks_[i] < 0.0) m.encoder_direction = static_cast<std::uint8_t>(m.encoder_direction | (1u << i));
    }
    out.push_back(x80::encode_feedback(m));
  }
  if (!stream_custom_ && !stream_sensor_) return;
  sensing::read_sensors(*world_, rig_, others, static_cast<std::size_t>(-1), pose_, noise_, scratch_, readings_);
  auto range = [&](std::size_t k) { return x80::Range{readings_[k].range_m, readings_[k].hit}; };
  const std::size_t ir = robot::kX80FirstInfrared;
  if (stream_custom_) {
    x80::CustomFeedback c;
    // AD channels 3 to 8 carry infrared sensors 2 to 7.
    for (std::size_t k = 1; k < static_cast<std::size_t>(x80::kInfrareds); ++k)
      c.ad[k + 1] = x80::ad_value(x80::infrared_volts(range(ir + k)));
    out.push_back(x80::encode_feedback(c));
  }
  if (stream_sensor_) {
    x80::SensorFeedback s;
    for (std::size_t k = 0; k < static_cast<std::size_t>(x80::kSonars); ++k) s.sonar_cm[k] = x80::sonar_cm(range(k));
    s.infrared_range = x80::ad_value(x80::infrared_volts(range(ir)));
    out.push_back(x80::encode_feedback(s));
  }
}

void X80Board::advance(double now, std::vector<x80::Frame>& out, std::span<const Circle> others) {
  while (now_ < now) {
    if (heard_ && !watchdog_tripped_ && now_ - last_heard_ > options_.watchdog_s) {
      // The host has gone quiet: stop, and stop talking, until it speaks.
      wheel_[0] = wheel_[1] = 0.0;
      watchdog_tripped_ = true;
      ++stats_.watchdog_trips;
    }
    const double dt = std::min(options_.step_s, now - now_);
    step(dt, others);
    now_ += dt;
    if (now_ >= next_feedback_) {
      if (!watchdog_tripped_) emit(out, others);
      next_feedback_ = now_ + options_.feedback_period_s;
    }
  }
}

}  // namespace formation::emulator
