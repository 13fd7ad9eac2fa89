#pragma once
// fzm/sim/robot_description: each robot's and arm's geometry and limits as
// the simulator models them (RobotSpec, ArmSpec), put on the contract so no
// component has to read the scenario file or include the simulator to know
// a robot's radius or an arm's links (docs/sim.md, "Robot description").

#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/sim/world.hpp"

namespace fzm::sim {

msg::RobotDescription to_description(const RobotSpec& robot);
msg::RobotDescription to_description(const ArmSpec& arm);
// One sample per robot, then one per arm, in the world's order.
std::vector<msg::RobotDescription> descriptions(const World& world);

// Writes every description of `world` on `writer` (latched: late joiners
// and recordings get them all).
void publish_descriptions(dds::Writer<msg::RobotDescription>& writer, const World& world);

}  // namespace fzm::sim
