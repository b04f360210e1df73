#include "formation/hardware/x80_robot.hpp"

#include <algorithm>

namespace formation::hardware {

namespace {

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

double X80Robot::silence_s() const { return now() - last_feedback_; }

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
  last_feedback_ = now();
}

void X80Robot::take(const x80::Frame& f) {
  if (f.device != static_cast<std::uint8_t>(x80::Device::host)) return;
  switch (static_cast<x80::MessageId>(f.id)) {
    case x80::MessageId::motor_feedback:
      if (const auto m = x80::decode_motor_feedback(f.payload)) {
        odometry_.update(m->encoder_pulse[0], m->encoder_pulse[1]);
        ++motor_samples_;
        last_feedback_ = now();
      }
      break;
    case x80::MessageId::sensor_feedback:
      if (const auto s = x80::decode_sensor_feedback(f.payload)) {
        for (std::size_t k = 0; k < x80::kSonars; ++k)
          set_reading(k, x80::sonar_range(s->sonar_cm[k]).range_m, x80::kSonarMaxM);
        // Infrared sensor 1 reports in the sensor packet.
        set_reading(x80::kSonars, x80::infrared_range(x80::ad_volts(s->infrared_range)).range_m, x80::kInfraredMaxM);
        seen_sonar_ = true;
        last_feedback_ = now();
      }
      break;
    case x80::MessageId::custom_feedback:
      if (const auto c = x80::decode_custom_feedback(f.payload)) {
        // Infrared sensors 2 to 7 on AD channels 3 to 8.
        for (std::size_t k = 1; k < x80::kInfrareds; ++k)
          set_reading(x80::kSonars + k, x80::infrared_range(x80::ad_volts(c->ad[k + 1])).range_m, x80::kInfraredMaxM);
        seen_custom_ = true;
        last_feedback_ = now();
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
    // Whatever else is already waiting, without waiting more.
    while (link_->receive(decoder_, std::chrono::milliseconds(0))) {
      while (auto f = decoder_.next()) take(*f);
    }
  }
}

void X80Robot::drive(double v, double omega) {
  for (const x80::Frame& f : x80::drive(v, omega)) send(f);
}

void X80Robot::stop() noexcept {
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

}  // namespace formation::hardware
