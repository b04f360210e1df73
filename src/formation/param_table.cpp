#include "formation/formation/param_table.hpp"

#include <array>

#include "formation/geometry/angle.hpp"

namespace formation::formation {

namespace {
using control::choice_of;
using control::other_of;
using FP = FormationParams;
constexpr double kInf = 1e6;
constexpr double kDeg = geometry::kPi / 180.0;
constexpr std::string_view kShapes[] = {"platoon", "v", "custom"};
constexpr std::string_view kReferences[] = {"leader", "predecessor"};

const std::array<control::ParamField<FP>, 13> kFormation{{
    {"shape", "", "the team's shape: a line behind the leader, a V, or the slots given",
     choice_of<FP, ShapeKind, &FP::shape>(kShapes)},
    {"spacing", "m", "rho_d: distance between neighbours in the shape (9.1.4: 0.75 m)", &FP::spacing_m, 0, kInf, true},
    {"angle_deg", "deg", "alpha_d: the V's half-angle off the leader's back (9.2.4: 30 deg)", &FP::angle_rad, 0, 89,
     false, kDeg},
    {"slots", "", "custom: one [rho_d m, alpha_d deg] a follower, relative to its reference",
     other_of<FP, std::vector<Slot>, &FP::custom>("list of [rho_d, alpha_d_deg]")},
    {"reference", "", "whom a follower keeps its place from: the leader (the thesis) or the robot ahead in its arm",
     choice_of<FP, Reference, &FP::reference>(kReferences)},
    {"reconfigure", "bool", "adapt the shape to the corridor the leader measures (section 9.2)", &FP::reconfigure},
    {"min_angle_deg", "deg", "below this V angle the team falls into single file (appendix I.4.5's min_alpha)",
     &FP::min_angle_rad, 0, 89, false, kDeg},
    {"angle_step_deg", "deg",
     "the V only narrows by at least this much at a time, so a width read a little "
     "differently each step is not an event each step",
     &FP::angle_step_rad, 0, 89, false, kDeg},
    {"view_ahead", "m", "the leader's hits up to this far ahead count toward the corridor", &FP::view_ahead_m, 0, kInf,
     false},
    {"view_behind", "m", "the leader's hits up to this far behind count toward the corridor", &FP::view_behind_m, 0,
     kInf, false},
    {"view_side", "m", "hits farther than this to the side are not part of the corridor", &FP::view_side_m, 0, kInf,
     true},
    {"reopen_distance", "m",
     "the shape widens again after the leader has gone this far in a wider corridor; 0: the "
     "team's depth in single file",
     &FP::reopen_distance_m, 0, kInf, false},
    {"settle_time", "s", "formation errors count from this time", &FP::settle_time_s, 0, 1e7, false},
}};
}  // namespace

std::span<const control::ParamField<FormationParams>> formation_fields() { return kFormation; }

}  // namespace formation::formation
