#include "sim/config_table.hpp"

#include <array>

namespace formation::sim {

namespace {
using control::choice_of;
using control::other_of;
using SC = SimConfig;
constexpr std::string_view kStops[] = {"all_arrived", "first_arrived", "leader_arrived", "max_time", "team_arrived"};

const std::array<control::ParamField<SC>, 8> kSim{{
    {"dt", "s", "the control and integration step", &SC::dt_s, 0, 1, true},
    {"max_time", "s", "the run stops at this simulated time whatever else happened", &SC::max_time_s, 0, 1e7, true},
    {"stop", "",
     "when the run ends before max_time: every robot with a goal arrived, the first one did, the leader "
     "did, or only at max_time; team_arrived: a formation's leader did and every follower is within the goal's "
     "tolerance of its slot (default leader_arrived for a formation, else all_arrived)",
     choice_of<SC, StopCondition, &SC::stop>(kStops)},
    {"", "", "the scenario's top-level `seed`", other_of<SC, std::uint64_t, &SC::seed>("integer")},
    {"", "", "the robot named by `formation.leader`", other_of<SC, std::size_t, &SC::leader>("robot id")},
    {"", "", "the `formation` section, with controller.type leader_follower",
     other_of<SC, std::optional<formation::FormationParams>, &SC::formation>("mapping")},
    {"", "m", "`controller.communication_radius` with `controller.neighbours: communicated`",
     other_of<SC, double, &SC::communication_radius_m>("number")},
    {"", "", "the command line's --threads", other_of<SC, int, &SC::threads>("integer")},
}};
}  // namespace

std::span<const control::ParamField<SimConfig>> sim_fields() { return kSim; }

}  // namespace formation::sim
