#pragma once

#include "formation/control/controller.hpp"

namespace formation::control {

/// Parameters of the artificial potential field baseline (thesis eq. 4.1-4.6).
struct ApfParams {
  double v_max = 0.4;      ///< speed limit [m/s]; > 0
  double omega_max = 0.5;  ///< turn-rate limit [rad/s]; > 0
  double zeta = 0.5;       ///< zeta, attractive gain of eq. 4.3 [1/s^2]; >= 0
  double eta = 0.5;        ///< eta, repulsive gain of eq. 4.5 [m^3/s^2]; >= 0
  double influence = 1.0;  ///< Q*, obstacles farther than this are ignored [m], eq. 4.5; > 0
  double k_v = 1.0;        ///< speed per unit force [s]: v = min(v_max, k_v |F|); > 0
  double k_omega = 1.0;    ///< turn gain on the heading error [1/s]; > 0
};

/// Textbook gradient descent on U = U_att + U_rep (eq. 4.1-4.6), U_rep
/// from the nearest sensed obstacle. The force F = -grad U is mapped onto
/// the unicycle as: desired heading atan2(F); with s = min(1, k_v |F| / v_max),
/// speed v_max s max(0, cos(heading error)) and turn rate s times k_omega
/// times the wrapped heading error (clamped). Nothing escapes a local
/// minimum: where the forces cancel, the robot comes to rest; that is the
/// point of the baseline.
class Apf final : public Controller {
 public:
  explicit Apf(const ApfParams& p = {}) : p_(p) {}
  Command decide(const Observation& obs) override;
  std::string_view type() const override { return "apf"; }
  std::optional<CommandLimits> limits() const override { return CommandLimits{p_.v_max, p_.omega_max}; }
  const ApfParams& params() const { return p_; }

  /// The force F(q) = -grad U(q) of eq. 4.1 for the observation [m/s^2].
  geometry::Vec2 force(const Observation& obs) const;

 private:
  ApfParams p_;
};

}  // namespace formation::control
