#include <cstdio>

#include "fzm/dds/catalogue.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/msg/mobile.h"

int main() {
  fzm::msg::DriveCommand cmd;
  cmd.robot_id("r1");
  cmd.delta_heading_rad(0.25);
  fzm::dds::Participant participant({.domain_id = 0, .name = "consumer"});
  fzm::dds::Writer<fzm::msg::DriveCommand> writer(participant, fzm::dds::topics::kDriveCommand);
  std::printf("%zu topics; %s %.2f\n", fzm::dds::all_topic_specs().size(), cmd.robot_id().c_str(),
              cmd.delta_heading_rad());
  return writer.write(cmd) ? 0 : 1;
}
