#pragma once

// The wire protocol of the Dr Robot X80's PMS5005 motion and sensing board
// (thesis appendices F and M): frames, their CRC, every command the host
// sends and the three feedback packets the board streams back. Pure
// functions over bytes, no I/O: the transports carry what these build.
//
// A frame is
//   STX 0x5E 0x02 | device | reserved (0) | data id | length | payload | CRC | ETX 0x5E 0x0D
// where device is the receiver (the board for commands, the host for
// feedback), length counts the payload bytes (0 to 255), and the CRC is
// an 8-bit shift register with feedback 0x8C over the bytes from the
// device through the payload. Multi-byte fields are little-endian.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <variant>
#include <vector>

namespace formation::hardware::x80 {

inline constexpr std::uint8_t kStx0 = 0x5E;
inline constexpr std::uint8_t kStx1 = 0x02;
inline constexpr std::uint8_t kEtx0 = 0x5E;
inline constexpr std::uint8_t kEtx1 = 0x0D;
/// Bytes of a frame besides its payload: STX (2), device, reserved, data
/// id, length, CRC, ETX (2).
inline constexpr std::size_t kFrameOverhead = 9;
inline constexpr std::size_t kMaxPayload = 255;
inline constexpr std::size_t kMaxFrame = kFrameOverhead + kMaxPayload;

/// Who a frame is for.
enum class Device : std::uint8_t { host = 0, pms5005 = 1, pmb5010 = 8 };

/// The data ids the thesis' driver uses.
enum class MessageId : std::uint8_t {
  move_motor_to_target = 3,
  move_motor_to_target_all = 4,
  motor_pwm = 5,
  motor_pwm_all = 6,
  system_params = 7,
  power_controller = 22,
  lcd = 23,
  motor_velocity = 26,
  motor_velocity_all = 27,
  servo_to_target = 28,
  servo_to_target_all = 29,
  suspend_resume = 30,
  const_sensor_id = 80,
  motor_feedback = 123,
  custom_feedback = 124,
  sensor_feedback = 125,
  all_feedback = 127,
  system_comms = 255,  ///< the keep-alive, and the board's acknowledgement of it
};

enum class Wheel : std::uint8_t { left = 0, right = 1 };

/// The first payload byte of a system_params message: what it sets.
enum class SystemParam : std::uint8_t {
  motor_polarity = 0x06,
  position_pid = 0x07,
  velocity_pid = 0x08,
  sensor_usage = 0x0d,
  control_method = 0x0e,
};
enum class PidGain : std::uint8_t { kp = 0x01, kd = 0x02, ki = 0x03 };
enum class ControlSensor : std::uint8_t {
  single_potentiometer = 0x00,
  double_potentiometer = 0x01,
  quadrature_encoder = 0x02
};
enum class ControlMethod : std::uint8_t { pwm = 0x00, position = 0x01, velocity = 0x02 };
/// The streams the board can be asked for (their data ids).
enum class Feedback : std::uint8_t { motor = 123, custom = 124, sensor = 125, all = 127 };

/// One frame, as it is on the wire less its framing and CRC.
struct Frame {
  std::uint8_t device = static_cast<std::uint8_t>(Device::pms5005);
  std::uint8_t reserved = 0;
  std::uint8_t id = 0;
  std::vector<std::uint8_t> payload;  ///< at most kMaxPayload bytes

  bool operator==(const Frame&) const = default;
};

/// The board's CRC: an 8-bit shift register, least significant bit first,
/// xored with 0x8C whenever the bit shifted out differs from the data bit.
/// `start` continues a CRC over bytes already seen.
std::uint8_t crc8(std::span<const std::uint8_t> bytes, std::uint8_t start = 0);

/// Appends the frame's bytes, framing and CRC included, to out.
/// Precondition: frame.payload.size() <= kMaxPayload.
void append_frame(const Frame& frame, std::vector<std::uint8_t>& out);
std::vector<std::uint8_t> encode_frame(const Frame& frame);

/// Decodes exactly one whole frame (framing, length and CRC all checked).
std::optional<Frame> decode_frame(std::span<const std::uint8_t> bytes);

// ---------------------------------------------------------------------------
// Commands, host to board.

/// A wheel's velocity set point in encoder ticks per second (message 26,
/// one per wheel, as the thesis' driver sends them). Negative turns the
/// wheel backwards: two's complement on the wire.
Frame motor_velocity(Wheel wheel, std::int16_t ticks_per_s);
/// A wheel's PWM output (message 5; 16384 is neutral on the PMS5005).
Frame motor_pwm(Wheel wheel, std::uint16_t pwm);
/// Stops every motor and cuts its output until the next motion command.
Frame suspend();
/// Re-enables the motors.
Frame resume();
Frame wheel_polarity(Wheel wheel, std::int8_t polarity);  ///< +1 or -1
Frame control_sensor(Wheel wheel, ControlSensor sensor);
Frame control_method(Wheel wheel, ControlMethod method);
/// One gain of a wheel's PID loop (SystemParam::velocity_pid or
/// position_pid); the integral gain goes times 100.
Frame pid_gain(SystemParam loop, Wheel wheel, PidGain gain, std::uint16_t value);
/// Starts (on) or stops a feedback stream: an empty payload starts it, a
/// single 0 stops it.
Frame request_feedback(Feedback stream, bool on);
/// The keep-alive the board needs or it stops streaming.
Frame keep_alive();
/// The board's answer to a keep-alive.
Frame keep_alive_ack();

/// A command as the board reads it.
struct MotorVelocityCommand {
  Wheel wheel;
  std::int16_t ticks_per_s;
  bool operator==(const MotorVelocityCommand&) const = default;
};
struct MotorPwmCommand {
  Wheel wheel;
  std::uint16_t pwm;
  bool operator==(const MotorPwmCommand&) const = default;
};
struct SuspendResumeCommand {
  bool resume;
  bool operator==(const SuspendResumeCommand&) const = default;
};
struct PolarityCommand {
  Wheel wheel;
  std::int8_t polarity;
  bool operator==(const PolarityCommand&) const = default;
};
struct ControlSensorCommand {
  Wheel wheel;
  ControlSensor sensor;
  bool operator==(const ControlSensorCommand&) const = default;
};
struct ControlMethodCommand {
  Wheel wheel;
  ControlMethod method;
  bool operator==(const ControlMethodCommand&) const = default;
};
struct PidGainCommand {
  SystemParam loop;
  Wheel wheel;
  PidGain gain;
  std::uint16_t value;
  bool operator==(const PidGainCommand&) const = default;
};
struct FeedbackRequest {
  Feedback stream;
  bool on;
  bool operator==(const FeedbackRequest&) const = default;
};
struct KeepAlive {
  bool operator==(const KeepAlive&) const = default;
};
using Command = std::variant<MotorVelocityCommand, MotorPwmCommand, SuspendResumeCommand, PolarityCommand,
                             ControlSensorCommand, ControlMethodCommand, PidGainCommand, FeedbackRequest, KeepAlive>;

/// Reads a frame sent to the board as one of the commands above; nullopt
/// for a data id it does not know or a payload of the wrong shape.
std::optional<Command> decode_command(const Frame& frame);
/// The frame that carries a command (the inverse of decode_command).
Frame encode_command(const Command& command);

// ---------------------------------------------------------------------------
// Feedback, board to host (packed, little-endian).

/// Message 123: potentiometers, motor currents and the two wheel encoders
/// (1 left, 2 right). 33 bytes.
struct MotorFeedback {
  std::array<std::uint16_t, 6> potentiometer{};
  std::array<std::uint16_t, 6> current{};
  std::array<std::uint16_t, 2> encoder_pulse{};  ///< counts, wrapping at 32767
  std::array<std::uint16_t, 2> encoder_speed{};  ///< ticks per second, magnitude
  std::uint8_t encoder_direction = 0;            ///< bit i set: encoder i+1 counting down
  bool operator==(const MotorFeedback&) const = default;
};
inline constexpr std::size_t kMotorFeedbackBytes = 33;

/// Message 124: the eight AD channels (3 to 8 carry infrared sensors 2 to
/// 7), the IO port and the transponder ranging fields. 37 bytes.
struct CustomFeedback {
  std::array<std::uint16_t, 8> ad{};
  std::uint8_t io_port = 0;
  std::array<std::uint16_t, 4> distance_left{};
  std::array<std::uint16_t, 4> distance_right{};
  std::array<std::uint8_t, 4> transponder_id{};
  bool operator==(const CustomFeedback&) const = default;
};
inline constexpr std::size_t kCustomFeedbackBytes = 37;

/// Message 125: the six sonars in centimetres, the first infrared sensor's
/// AD value, and the board's other sensors. 40 bytes.
struct SensorFeedback {
  std::array<std::uint8_t, 6> sonar_cm{};
  std::array<std::uint16_t, 2> human_alarm{};
  std::array<std::uint16_t, 2> human_detect{};
  std::uint16_t tilt_x = 0;
  std::uint16_t tilt_y = 0;
  std::array<std::uint16_t, 2> overheat{};
  std::uint16_t temperature = 0;
  std::uint16_t infrared_range = 0;  ///< AD value of infrared sensor 1
  std::uint32_t infrared_command = 0;
  std::uint16_t main_battery = 0;
  std::uint16_t dc_battery = 0;
  std::uint16_t servo_battery = 0;
  std::uint16_t reference_voltage = 0;
  std::uint16_t potentiometer_voltage = 0;
  bool operator==(const SensorFeedback&) const = default;
};
inline constexpr std::size_t kSensorFeedbackBytes = 40;

Frame encode_feedback(const MotorFeedback& f);
Frame encode_feedback(const CustomFeedback& f);
Frame encode_feedback(const SensorFeedback& f);
/// Each reads a payload of exactly its packet's size; nullopt otherwise.
std::optional<MotorFeedback> decode_motor_feedback(std::span<const std::uint8_t> payload);
std::optional<CustomFeedback> decode_custom_feedback(std::span<const std::uint8_t> payload);
std::optional<SensorFeedback> decode_sensor_feedback(std::span<const std::uint8_t> payload);

// ---------------------------------------------------------------------------

/// Reads frames out of a byte stream that may carry garbage, frames cut
/// short, frames split across reads and frames with bad CRCs: it hunts for
/// an STX, checks the length, the CRC and the ETX, and on any failure
/// drops one byte and hunts again, so the next good frame is never lost.
/// Only frames whose CRC checks come out.
class StreamDecoder {
 public:
  /// What was read and what was thrown away.
  struct Stats {
    std::uint64_t frames = 0;         ///< good frames returned
    std::uint64_t dropped_bytes = 0;  ///< bytes skipped while hunting
    std::uint64_t bad_crc = 0;        ///< candidate frames whose CRC failed
    std::uint64_t bad_end = 0;        ///< candidate frames without the ETX
    std::uint64_t truncated = 0;      ///< candidate frames cut short by the end of a message
  };

  /// Appends bytes received. ends_message says they end a message (a UDP
  /// datagram): no frame runs past them, so one cut short there is dropped
  /// at once rather than waited for.
  void push(std::span<const std::uint8_t> bytes, bool ends_message = false);
  /// The next good frame in what was pushed, if a whole one is there.
  std::optional<Frame> next();
  /// Forgets what is buffered (counting it as dropped), e.g. after a reconnect.
  void reset();

  const Stats& stats() const { return stats_; }
  std::size_t buffered() const { return buffer_.size() - start_; }

 private:
  void drop(std::size_t n);

  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;     // first unread byte of buffer_
  std::size_t boundary_ = 0;  // the end of the last whole message in buffer_ (0: none)
  Stats stats_;
};

}  // namespace formation::hardware::x80
