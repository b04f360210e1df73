#include "formation/hardware/x80_physics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "formation/robot/kinematics.hpp"

namespace formation::hardware::x80 {

namespace {

// The infrared sensor's curve (thesis appendix F, irValue2Distance):
// voltage falling with distance, linear between these points.
struct CurvePoint {
  double volts;
  double metres;
};
constexpr std::array<CurvePoint, 9> kInfraredCurve{{{2.3, 0.10},
                                                    {2.0, 0.12},
                                                    {1.7, 0.15},
                                                    {1.36, 0.20},
                                                    {0.9, 0.30},
                                                    {0.81, 0.35},
                                                    {0.7, 0.40},
                                                    {0.5, 0.60},
                                                    {0.4, kInfraredMaxM}}};
// What the emulated sensor puts out with nothing in range: under the
// curve's last point, as the real one does.
constexpr double kInfraredNothingV = 0.3;

double lerp(double x, double x0, double x1, double y0, double y1) { return y0 + (x - x0) * (y1 - y0) / (x1 - x0); }

}  // namespace

Range sonar_range(std::uint8_t cm) {
  if (cm >= kSonarNothing) return {kSonarMaxM, false};
  return {cm / 100.0, true};
}

std::uint8_t sonar_cm(const Range& r) {
  if (!r.hit) return kSonarNothing;
  // An echo is never reported as "nothing": at most one centimetre short of it.
  return static_cast<std::uint8_t>(std::clamp(std::round(r.range_m * 100.0), 0.0, kSonarNothing - 1.0));
}

double ad_volts(std::uint16_t ad) { return ad * (kAdFullScaleV / kAdMax); }

std::uint16_t ad_value(double volts) {
  if (!(volts > 0.0)) return 0;  // NaN too
  return static_cast<std::uint16_t>(std::min(std::round(volts * (kAdMax / kAdFullScaleV)), double{kAdMax}));
}

Range infrared_range(double volts) {
  if (!(volts >= kInfraredCurve.back().volts)) return {kInfraredCurve.back().metres, false};
  if (volts >= kInfraredCurve.front().volts) return {kInfraredCurve.front().metres, true};
  for (std::size_t i = 1; i < kInfraredCurve.size(); ++i) {
    const CurvePoint& hi = kInfraredCurve[i - 1];
    const CurvePoint& lo = kInfraredCurve[i];
    if (volts >= lo.volts) return {lerp(volts, lo.volts, hi.volts, lo.metres, hi.metres), true};
  }
  return {kInfraredCurve.back().metres, true};  // volts == the last point's
}

double infrared_volts(const Range& r) {
  if (!r.hit || !(r.range_m <= kInfraredCurve.back().metres)) return kInfraredNothingV;
  if (r.range_m <= kInfraredCurve.front().metres) return kInfraredCurve.front().volts;
  for (std::size_t i = 1; i < kInfraredCurve.size(); ++i) {
    const CurvePoint& near = kInfraredCurve[i - 1];
    const CurvePoint& far = kInfraredCurve[i];
    if (r.range_m <= far.metres) return lerp(r.range_m, near.metres, far.metres, near.volts, far.volts);
  }
  return kInfraredCurve.back().volts;
}

int encoder_delta(std::uint16_t previous, std::uint16_t current) {
  int d = (static_cast<int>(current) - static_cast<int>(previous)) % kEncoderModulus;
  // Into (-M/2, M/2]: a wheel never turns half the counter between samples.
  if (d > kEncoderModulus / 2) d -= kEncoderModulus;
  if (d <= -kEncoderModulus / 2 - 1) d += kEncoderModulus;
  return d;
}

std::uint16_t encoder_advance(std::uint16_t count, int ticks) {
  int c = (static_cast<int>(count) + ticks % kEncoderModulus) % kEncoderModulus;
  if (c < 0) c += kEncoderModulus;
  return static_cast<std::uint16_t>(c);
}

std::int16_t ticks_per_s(double speed) {
  if (std::isnan(speed)) return 0;
  return static_cast<std::int16_t>(std::clamp(std::round(speed / kMetresPerTick), -32768.0, 32767.0));
}

double speed_mps(double ticks_per_second) { return ticks_per_second * kMetresPerTick; }

WheelSpeeds wheel_speeds(double v, double omega) { return {v - kWheelToCentreM * omega, v + kWheelToCentreM * omega}; }

std::array<Frame, 2> drive(double v, double omega) {
  const WheelSpeeds w = wheel_speeds(v, omega);
  return {motor_velocity(Wheel::left, ticks_per_s(w.left_mps)),
          motor_velocity(Wheel::right, ticks_per_s(-w.right_mps))};
}

void Odometry::update(std::uint16_t left_count, std::uint16_t right_count) {
  if (started_) {
    // The right counter runs down as its wheel rolls forward.
    advance(encoder_delta(left_, left_count) * kMetresPerTick, -encoder_delta(right_, right_count) * kMetresPerTick);
  }
  started_ = true;
  left_ = left_count;
  right_ = right_count;
}

void Odometry::advance(double left_m, double right_m) {
  // Over one sample the wheels' travel is an arc of length (l + r) / 2
  // turning by (r - l) / track.
  const robot::Twist arc{0.5 * (left_m + right_m), (right_m - left_m) / (2.0 * kWheelToCentreM)};
  pose_ = robot::integrate_arc(pose_, arc, 1.0);
}

LowPass::LowPass(double alpha) : alpha_(alpha) { assert(alpha > 0.0 && alpha <= 1.0); }

double LowPass::operator()(double x) {
  y_ = y_ ? alpha_ * x + (1.0 - alpha_) * *y_ : x;
  return *y_;
}

}  // namespace formation::hardware::x80
