#include "formation/control/param_table.hpp"

#include <array>

namespace formation::control {

namespace {
// Upper bound of gains and distances: far beyond any sensible value, and
// low enough that products of them stay finite.
constexpr double kInf = 1e6;
using VP = VelocityPotentialParams;
using AP = ApfParams;
using LF = LeaderFollowerParams;
using SO = SelfOrganizingParams;

constexpr std::string_view kNeighbourSources[] = {"sensed", "communicated"};
constexpr std::string_view kNavigatorVariants[] = {"memory", "thesis"};

const std::array<ParamField<VP>, 24> kVelocityPotential{{
    {"variant", "",
     "memory: the field steered by a local map of what was sensed and a path over it; thesis: the "
     "thesis' navigator, each step from that step's readings alone (the default for self_organizing)",
     choice_of<VP, NavigatorVariant, &VP::variant>(kNavigatorVariants)},
    {"v_max", "m/s", "v_max: speed of the attractive flow and the speed limit (eq. 4.57)", &VP::v_max, 0, kInf, true},
    {"omega_max", "rad/s", "omega_max: turn-rate limit (eq. 4.52)", &VP::omega_max, 0, kInf, true},
    {"k_a", "", "k_a: attractive gain (eq. 4.59-4.60)", &VP::k_a, 0, kInf, false},
    {"k_n", "m^2/s", "k_n: normal (source) gain of the vortex (eq. 4.69)", &VP::k_n, 0, kInf, false},
    {"k_t", "m^2/s", "k_t: tangential gain of the vortex (eq. 4.69)", &VP::k_t, 0, kInf, false},
    {"k_o", "", "k_o: turn gain near an obstacle (eq. 4.71)", &VP::k_o, 0, kInf, false},
    {"goal_radius", "m", "rho_GR: the robot slows down within this of the goal (eq. 4.56)", &VP::goal_radius, 0, kInf,
     true},
    {"obstacle_radius", "m", "rho_OR: readings nearer than this are obstacles (eq. 4.62)", &VP::obstacle_radius, 0,
     kInf, true},
    {"turn_time", "s", "Delta t of eq. 4.60 and 4.71: the heading error is closed over this time", &VP::turn_time, 0,
     kInf, true},
    {"align_speed", "bool", "scale speed by (1 + cos(heading error))/2; false keeps the thesis' constant speed",
     &VP::align_speed},
    {"brake_distance", "m", "cap speed at (nearest reading ahead - this) / turn_time; 0: no cap (thesis)",
     &VP::brake_distance, 0, kInf, false},
    {"hold_side", "bool", "keep the vortex's turning side while the nearest obstacle is dead ahead", &VP::hold_side},
    {"front_half_angle_deg", "deg", "half-width of the dead-ahead cone for hold_side", &VP::front_half_angle_deg, 0, 90,
     false},
    {"sum_readings", "bool", "a vortex for every reading in range (true) or the nearest only (the thesis)",
     &VP::sum_readings},
    {"ignore_goal_near_obstacle", "bool", "drop the attraction while an obstacle is in view (appendix G)",
     &VP::ignore_goal_near_obstacle},
    {"view_half_angle_deg", "deg", "ignore sensors mounted farther than this off the nose (thesis: the rear ones)",
     &VP::view_half_angle_deg, 0, 180, false},
    {"map_cell", "m", "memory: cell side of the local map", &VP::map_cell, 0.01, 1, false},
    {"map_margin", "m", "memory: paths keep this far beyond the footprint from what was sensed", &VP::map_margin, 0, 2,
     false},
    {"map_hit_range", "m", "memory: readings farther than this clear the map but mark nothing", &VP::map_hit_range, 0,
     kInf, false},
    {"lookahead", "m", "memory: the attraction heads for the farthest point in sight this far along the path",
     &VP::lookahead, 0, kInf, true},
    {"path_obstacle_radius", "m", "memory: rho_OR of eq. 4.62 (the path keeps the robot clear of what is farther)",
     &VP::path_obstacle_radius, 0, kInf, true},
    {"replan_period", "s", "memory: the path is planned again at least this often", &VP::replan_period, 0, kInf, true},
    {"plan_after_s", "s",
     "memory: a path is followed only after this long without nearing the goal, until the goal "
     "is in sight (0: whenever it is out of sight)",
     &VP::plan_after_s, 0, kInf, false},
}};

const std::array<ParamField<AP>, 7> kApf{{
    {"v_max", "m/s", "speed limit", &AP::v_max, 0, kInf, true},
    {"omega_max", "rad/s", "turn-rate limit", &AP::omega_max, 0, kInf, true},
    {"zeta", "1/s^2", "zeta: attractive gain (eq. 4.3)", &AP::zeta, 0, kInf, false},
    {"eta", "m^3/s^2", "eta: repulsive gain (eq. 4.5)", &AP::eta, 0, kInf, false},
    {"influence", "m", "Q*: obstacles farther than this are ignored (eq. 4.5)", &AP::influence, 0, kInf, true},
    {"k_v", "s", "speed per unit force: v = min(v_max, k_v |F|)", &AP::k_v, 0, kInf, true},
    {"k_omega", "1/s", "turn rate per radian of heading error", &AP::k_omega, 0, kInf, true},
}};

const std::array<ParamField<LF>, 15> kFollower{{
    {"k", "1/s", "k: rho and alpha errors decay as exp(-k t) (eq. 4.105-4.106)", &LF::k, 0, kInf, true},
    {"v_max", "m/s", "follower speed limit (above the leader's, so it can catch up)", &LF::v_max, 0, kInf, true},
    {"omega_max", "rad/s", "follower turn-rate limit", &LF::omega_max, 0, kInf, true},
    {"min_cos_alpha", "", "|cos(alpha)| floor in eq. 4.112 (singular with the leader abeam)", &LF::min_cos_alpha, 0, 1,
     true},
    {"min_rho", "m", "rho floor where eq. 4.112 divides by it", &LF::min_rho, 0, kInf, true},
    {"leader_frame", "bool",
     "hold the slot in the leader's frame: track alpha_d + (theta_L - theta_F), so behind a turning leader the "
     "follower keeps the slot's place (false: alpha_d as it is, the thesis)",
     &LF::leader_frame},
    {"pd", "bool", "use the experimental PD law of appendix J (k_p, k_d) instead of eq. 4.112", &LF::pd},
    {"k_p", "1/s", "K_p of the PD law (appendix J)", &LF::k_p, 0, kInf, true},
    {"k_d", "", "K_d of the PD law (appendix J); below 1", &LF::k_d, 0, 0.99, false},
    {"avoid_radius", "m", "readings nearer than this blend in velocity-potential avoidance", &LF::avoid_radius, 0, kInf,
     true},
    {"avoid_full", "m", "at or below this range the command is the avoidance alone", &LF::avoid_full, 0, kInf, false},
    {"stop_distance", "m", "never drive nearer than this to a reading in the way", &LF::stop_distance, 0, kInf, false},
    {"brake_time", "s", "speed toward a reading in the way is at most (range - stop_distance) / this", &LF::brake_time,
     0, kInf, true},
    {"hit_memory", "s", "hits are remembered (world frame) and braked for this long; 0: live hits only",
     &LF::hit_memory, 0, 60, false},
    {"follow_trail", "bool",
     "a follower whose slot is out of sight behind what it sensed heads along the leader's trail, through the "
     "opening the leader took (false: toward the slot whatever lies between, the thesis)",
     &LF::follow_trail},
}};

const std::array<ParamField<SO>, 2> kSelfOrganizing{{
    {"neighbours", "",
     "sensed: range sensors only (the thesis); communicated: also the footprints of robots within "
     "communication_radius",
     choice_of<SO, NeighbourSource, &SO::neighbours>(kNeighbourSources)},
    {"communication_radius", "m",
     "with communicated: robots whose centres are this near are told each other's "
     "footprints",
     &SO::communication_radius, 0, kInf, true},
}};
}  // namespace

std::span<const ParamField<SelfOrganizingParams>> self_organizing_fields() { return kSelfOrganizing; }
std::span<const ParamField<LeaderFollowerParams>> leader_follower_fields() { return kFollower; }
std::span<const ParamField<VelocityPotentialParams>> velocity_potential_fields() { return kVelocityPotential; }
std::span<const ParamField<ApfParams>> apf_fields() { return kApf; }

}  // namespace formation::control
