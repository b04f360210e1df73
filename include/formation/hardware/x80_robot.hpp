#pragma once

// The host's side of one X80: sets its board up as the thesis' driver did,
// keeps it alive, reads its feedback into a pose (odometry from the
// scenario's start) and thirteen range readings, and drives it by wheel
// velocities. Stopping is the default: the destructor stops the robot, and
// a link that stays silent longer than link_timeout_s reports lost() so
// the caller stops everything.
//
// Feedback is checked, not believed (docs/hardware.md): an encoder that
// steps further than the top wheel speed allows, the same motor packet
// again and again while it reports the wheels turning, encoders that stand
// still while the wheels are told to turn, and a stream that has fallen
// silent while the others talk each make fault() say what was seen; the
// sample is not taken into the odometry, and the caller stops the robots.

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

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
  /// Encoders unchanged this long while a wheel is told to turn at least
  /// frozen_min_speed_mps: a fault [s]. Longer than the board's velocity
  /// loop needs to start a wheel.
  double frozen_timeout_s = 1.0;
  double frozen_min_speed_mps = 0.05;
  /// The same motor packet this many times in a row, while it reports the
  /// wheels turning: a fault (a link that duplicates sends one copy more).
  int identical_packets = 4;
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
  /// Since the last stop() (and no drive() after it), a motor packet has
  /// reported both wheels at zero speed with the encoders where the one
  /// before left them.
  bool stop_confirmed() const { return stopping_ && still_samples_ > 0; }
  /// Stops the streams too, then the robot: a polite goodbye.
  void shutdown() noexcept;

  const geometry::Pose2& pose() const { return odometry_.pose(); }
  /// The sonars then the infrared sensors, in the order of robot::x80().
  std::span<const x80::Range> readings() const { return readings_; }
  /// Odometry has its reference and every sensor has reported.
  bool ready() const { return odometry_.started() && seen_sonar_ && seen_custom_; }
  /// Seconds since the stalest of the three feedback streams last brought
  /// a packet (or since start()): odometry without sensors, or sensors
  /// without odometry, is a link half lost.
  double silence_s() const;
  bool lost() const { return silence_s() > options_.link_timeout_s; }
  /// The stream silence_s() is of, for messages.
  const char* stalest_stream() const;
  /// What was implausible in the feedback, once something was; the robot
  /// should be stopped and the run ended.
  const std::optional<std::string>& fault() const { return fault_; }
  /// Motor packets (odometry samples) taken so far.
  std::uint64_t motor_samples() const { return motor_samples_; }
  /// When the last of them arrived, on the steady clock (before the first:
  /// when the robot was made).
  std::chrono::steady_clock::time_point last_motor_sample_at() const {
    return epoch_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(last_motor_at_));
  }
  const x80::StreamDecoder::Stats& link_stats() const { return decoder_.stats(); }
  const std::string& describe() const { return link_->describe(); }
  /// The link, for a stop sent from another thread (a second Ctrl-C):
  /// see send_stop.
  std::shared_ptr<Transport> shared_link() const { return link_; }

 private:
  void send(const x80::Frame& f);
  void take(const x80::Frame& f);
  /// Reading k from a raw range, through its filter: a hit when the
  /// filtered range is short of the sensor's reach.
  void set_reading(std::size_t k, double raw_m, double reach_m);
  /// Checks a motor packet against the last one; false (and fault_ set)
  /// when it cannot be true.
  bool plausible(const x80::MotorFeedback& m, std::span<const std::uint8_t> payload, double t);
  double now() const;

  std::shared_ptr<Transport> link_;
  X80RobotOptions options_;
  x80::StreamDecoder decoder_;
  x80::Odometry odometry_;
  std::array<x80::Range, x80::kSonars + x80::kInfrareds> readings_{};
  std::array<x80::LowPass, x80::kSonars + x80::kInfrareds> filters_;
  std::uint64_t motor_samples_ = 0;
  bool seen_sonar_ = false;
  bool seen_custom_ = false;
  // When each stream (motor, sensor, custom) last brought a packet [s].
  std::array<double, 3> last_packet_{};
  double last_sent_ = -1e9;
  std::optional<std::string> fault_;
  // The last motor packet taken, and when.
  std::vector<std::uint8_t> last_motor_payload_;
  std::array<std::uint16_t, 2> last_pulse_{};
  double last_motor_at_ = 0.0;
  bool have_motor_ = false;
  int identical_run_ = 0;
  double encoders_moved_at_ = 0.0;
  double told_to_turn_since_ = 0.0;  // while told_to_turn_
  bool told_to_turn_ = false;
  bool stopping_ = false;
  int still_samples_ = 0;
  std::chrono::steady_clock::time_point epoch_ = std::chrono::steady_clock::now();
};

/// Zero velocities and a suspend on a link, from any thread: the second
/// Ctrl-C's way to stop a robot while the main thread is busy. Never throws.
void send_stop(Transport& link) noexcept;

}  // namespace formation::hardware
