#pragma once

// The host's side of one X80: sets its board up as the thesis' driver did,
// keeps it alive, reads its feedback into a pose (odometry from the
// scenario's start) and thirteen range readings, and drives it by wheel
// velocities. Stopping is the default: the destructor stops the robot, and
// a link that stays silent longer than link_timeout_s reports lost() so
// the caller stops everything.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "formation/geometry/pose2.hpp"
#include "formation/hardware/transport.hpp"
#include "formation/hardware/x80_physics.hpp"
#include "formation/hardware/x80_protocol.hpp"

namespace formation::hardware {

struct X80RobotOptions {
  double keep_alive_period_s = 0.1;  ///< the keep-alive, this often [s]; well inside the board's watchdog
  double link_timeout_s = 0.5;       ///< no feedback this long: the link is lost [s]
  double sonar_filter = 1.0;         ///< low-pass smoothing factor alpha, (0, 1]; 1 is none (thesis default)
  double infrared_filter = 1.0;
  // The velocity loop's gains as the thesis' driver set them (appendix F).
  std::uint16_t velocity_kp = 30;
  std::uint16_t velocity_kd = 10;
  std::uint16_t velocity_ki_x100 = 0;
};

class X80Robot {
 public:
  X80Robot(std::unique_ptr<Transport> link, const geometry::Pose2& start, X80RobotOptions options = {});
  ~X80Robot();
  X80Robot(const X80Robot&) = delete;
  X80Robot& operator=(const X80Robot&) = delete;

  /// Quadrature encoders, velocity control, positive polarity, the PID
  /// gains, the motors stopped, every feedback stream requested.
  void start();
  /// Reads what has arrived, waiting up to `timeout` for it, and sends the
  /// keep-alive when it is due.
  void poll(std::chrono::milliseconds timeout);
  /// Drives at (v, omega): one velocity message per wheel.
  void drive(double v_mps, double omega_radps);
  /// Zero velocities and a suspend; never throws (called on every way out).
  void stop() noexcept;
  /// Stops the streams too, then the robot: a polite goodbye.
  void shutdown() noexcept;

  const geometry::Pose2& pose() const { return odometry_.pose(); }
  /// The sonars then the infrared sensors, in the order of robot::x80().
  std::span<const x80::Range> readings() const { return readings_; }
  /// Odometry has its reference and every sensor has reported.
  bool ready() const { return odometry_.started() && seen_sonar_ && seen_custom_; }
  /// Seconds since the last feedback packet (or since start()).
  double silence_s() const;
  bool lost() const { return silence_s() > options_.link_timeout_s; }
  /// Motor packets (odometry samples) taken so far.
  std::uint64_t motor_samples() const { return motor_samples_; }
  const x80::StreamDecoder::Stats& link_stats() const { return decoder_.stats(); }
  const std::string& describe() const { return link_->describe(); }

 private:
  void send(const x80::Frame& f);
  void take(const x80::Frame& f);
  /// Reading k from a raw range, through its filter: a hit when the
  /// filtered range is short of the sensor's reach.
  void set_reading(std::size_t k, double raw_m, double reach_m);
  double now() const;

  std::unique_ptr<Transport> link_;
  X80RobotOptions options_;
  x80::StreamDecoder decoder_;
  x80::Odometry odometry_;
  std::array<x80::Range, x80::kSonars + x80::kInfrareds> readings_{};
  std::array<x80::LowPass, x80::kSonars + x80::kInfrareds> filters_;
  std::uint64_t motor_samples_ = 0;
  bool seen_sonar_ = false;
  bool seen_custom_ = false;
  double last_feedback_ = 0.0;
  double last_sent_ = -1e9;
  std::chrono::steady_clock::time_point epoch_ = std::chrono::steady_clock::now();
};

}  // namespace formation::hardware
