#include "formation/hardware/x80_robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace formation::hardware {

namespace {

enum Stream : std::size_t { motor_stream = 0, sensor_stream = 1, custom_stream = 2 };
constexpr const char* kStreamNames[3] = {"motor (odometry)", "sensor (sonars)", "custom (infrared)"};

// Packets may arrive bunched after a hold-up on the link: then each still
// covers one feedback period of the board's time (50 ms at 20 Hz), though
// they arrive together. An encoder may so have moved for this much longer
// than the gap between two arrivals [s]: two periods.
constexpr double kBunchingS = 0.1;

std::array<x80::LowPass, x80::kSonars + x80::kInfrareds> make_filters(const X80RobotOptions& o) {
  std::array<x80::LowPass, x80::kSonars + x80::kInfrareds> f;
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = x80::LowPass(k < x80::kSonars ? o.sonar_filter : o.infrared_filter);
  return f;
}

}  // namespace

X80Robot::X80Robot(std::unique_ptr<Transport> link, const geometry::Pose2& start, X80RobotOptions options)
    : link_(std::move(link)), options_(options), odometry_(start), filters_(make_filters(options)) {
  for (std::size_t k = 0; k < readings_.size(); ++k)
    readings_[k] = {k < x80::kSonars ? x80::kSonarMaxM : x80::kInfraredMaxM, false};
}

X80Robot::~X80Robot() { shutdown(); }

double X80Robot::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

double X80Robot::silence_s() const { return now() - *std::min_element(last_packet_.begin(), last_packet_.end()); }

const char* X80Robot::stalest_stream() const {
  return kStreamNames[std::min_element(last_packet_.begin(), last_packet_.end()) - last_packet_.begin()];
}

void X80Robot::send(const x80::Frame& f) {
  link_->send(x80::encode_frame(f));
  last_sent_ = now();
}

void X80Robot::start() {
  using x80::Wheel;
  for (Wheel w : {Wheel::left, Wheel::right}) {
    send(x80::control_sensor(w, x80::ControlSensor::quadrature_encoder));
    send(x80::control_method(w, x80::ControlMethod::velocity));
    send(x80::wheel_polarity(w, 1));
    send(x80::pid_gain(x80::SystemParam::velocity_pid, w, x80::PidGain::kp, options_.velocity_kp));
    send(x80::pid_gain(x80::SystemParam::velocity_pid, w, x80::PidGain::kd, options_.velocity_kd));
    send(x80::pid_gain(x80::SystemParam::velocity_pid, w, x80::PidGain::ki, options_.velocity_ki_x100));
  }
  send(x80::suspend());
  send(x80::request_feedback(x80::Feedback::all, true));
  send(x80::keep_alive());
  last_packet_.fill(now());
}

bool X80Robot::plausible(const x80::MotorFeedback& m, std::span<const std::uint8_t> payload, double t) {
  if (!have_motor_) return true;
  const double dt = std::max(0.0, t - last_motor_at_);
  const double top_ticks_per_s = x80::kTopWheelSpeedMps / x80::kMetresPerTick;
  // A quarter more than the top speed, and two ticks, for rounding and jitter.
  const double allowed = 1.25 * top_ticks_per_s * (dt + kBunchingS) + 2.0;
  bool moved = false;
  for (std::size_t i = 0; i < 2; ++i) {
    const int step = x80::encoder_delta(last_pulse_[i], m.encoder_pulse[i]);
    moved = moved || step != 0;
    if (std::abs(step) > allowed) {
      fault_ = fmt::format(
          "encoder {} stepped {} ticks ({:.2f} m) in {:.3f} s, more than the top wheel speed allows ({:.0f} ticks): "
          "the feedback is not this robot's now (replayed, forged or from another robot?)",
          i + 1, step, step * x80::kMetresPerTick, dt, allowed);
      return false;
    }
  }
  // The same packet again while it says the wheels turn fast enough that
  // the counts had to change in between.
  const double fastest = std::max(m.encoder_speed[0], m.encoder_speed[1]);
  const bool same = std::equal(payload.begin(), payload.end(), last_motor_payload_.begin(), last_motor_payload_.end());
  identical_run_ = same && fastest * dt >= 2.0 ? identical_run_ + 1 : 0;
  if (identical_run_ + 1 >= options_.identical_packets) {
    fault_ = fmt::format(
        "the same motor packet came {} times in a row while it reports the wheels turning at {:.0f} ticks/s: "
        "a replay?",
        identical_run_ + 1, fastest);
    return false;
  }
  if (moved) encoders_moved_at_ = t;
  if (told_to_turn_ && t - told_to_turn_since_ > options_.frozen_timeout_s &&
      t - encoders_moved_at_ > options_.frozen_timeout_s) {
    fault_ = fmt::format(
        "the encoders have not moved for {:.2f} s while the wheels were told to turn: "
        "a stalled robot, or a link replaying a standing one",
        t - encoders_moved_at_);
    return false;
  }
  return true;
}

void X80Robot::take(const x80::Frame& f) {
  if (f.device != static_cast<std::uint8_t>(x80::Device::host)) return;
  switch (static_cast<x80::MessageId>(f.id)) {
    case x80::MessageId::motor_feedback:
      if (const auto m = x80::decode_motor_feedback(f.payload)) {
        const double t = now();
        if (fault_ || !plausible(*m, f.payload, t)) break;
        if (stopping_) {
          const bool still = m->encoder_speed[0] == 0 && m->encoder_speed[1] == 0 && have_motor_ &&
                             m->encoder_pulse[0] == last_pulse_[0] && m->encoder_pulse[1] == last_pulse_[1];
          still_samples_ = still ? still_samples_ + 1 : 0;
        }
        odometry_.update(m->encoder_pulse[0], m->encoder_pulse[1]);
        last_motor_payload_.assign(f.payload.begin(), f.payload.end());
        last_pulse_ = m->encoder_pulse;
        last_motor_at_ = t;
        if (!have_motor_) encoders_moved_at_ = t;
        have_motor_ = true;
        ++motor_samples_;
        last_packet_[motor_stream] = t;
      }
      break;
    case x80::MessageId::sensor_feedback:
      if (const auto s = x80::decode_sensor_feedback(f.payload)) {
        for (std::size_t k = 0; k < x80::kSonars; ++k)
          set_reading(k, x80::sonar_range(s->sonar_cm[k]).range_m, x80::kSonarMaxM);
        // Infrared sensor 1 reports in the sensor packet.
        set_reading(x80::kSonars, x80::infrared_range(x80::ad_volts(s->infrared_range)).range_m, x80::kInfraredMaxM);
        seen_sonar_ = true;
        last_packet_[sensor_stream] = now();
      }
      break;
    case x80::MessageId::custom_feedback:
      if (const auto c = x80::decode_custom_feedback(f.payload)) {
        // Infrared sensors 2 to 7 on AD channels 3 to 8.
        for (std::size_t k = 1; k < x80::kInfrareds; ++k)
          set_reading(x80::kSonars + k, x80::infrared_range(x80::ad_volts(c->ad[k + 1])).range_m, x80::kInfraredMaxM);
        seen_custom_ = true;
        last_packet_[custom_stream] = now();
      }
      break;
    default:
      break;  // the keep-alive's acknowledgement, and anything else
  }
}

void X80Robot::set_reading(std::size_t k, double raw_m, double reach_m) {
  const double r = filters_[k](raw_m);
  readings_[k] = {r, r < reach_m};
}

void X80Robot::poll(std::chrono::milliseconds timeout) {
  if (now() - last_sent_ >= options_.keep_alive_period_s) send(x80::keep_alive());
  if (link_->receive(decoder_, timeout)) {
    while (auto f = decoder_.next()) take(*f);
    // Whatever else is already waiting, without waiting more; a few
    // receives at most, so a link that never runs dry cannot hold us.
    for (int more = 0; more < 8 && link_->receive(decoder_, std::chrono::milliseconds(0)); ++more) {
      while (auto f = decoder_.next()) take(*f);
    }
  }
}

void X80Robot::drive(double v, double omega) {
  const x80::WheelSpeeds w = x80::wheel_speeds(v, omega);
  const bool turning = std::max(std::abs(w.left_mps), std::abs(w.right_mps)) >= options_.frozen_min_speed_mps;
  if (turning && !told_to_turn_) told_to_turn_since_ = now();
  told_to_turn_ = turning;
  stopping_ = false;
  for (const x80::Frame& f : x80::drive(v, omega)) send(f);
}

void X80Robot::stop() noexcept {
  told_to_turn_ = false;
  stopping_ = true;
  still_samples_ = 0;
  try {
    for (const x80::Frame& f : x80::drive(0.0, 0.0)) send(f);
    send(x80::suspend());
  } catch (...) {
    // The link is gone; the board's watchdog stops the robot.
  }
}

void X80Robot::shutdown() noexcept {
  stop();
  try {
    send(x80::request_feedback(x80::Feedback::all, false));
  } catch (...) {
  }
}

void send_stop(Transport& link) noexcept {
  try {
    for (const x80::Frame& f : x80::drive(0.0, 0.0)) link.send(x80::encode_frame(f));
    link.send(x80::encode_frame(x80::suspend()));
  } catch (...) {
  }
}

}  // namespace formation::hardware
