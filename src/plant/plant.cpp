#include "formation/plant/plant.hpp"

namespace formation::plant {

// Out of line, so that the interface's vtable lives in this layer's library.
Plant::~Plant() = default;

std::string Plant::unconfirmed_stop() const { return {}; }

}  // namespace formation::plant
