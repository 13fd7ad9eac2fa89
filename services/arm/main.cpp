// fzm-arm: the arm fuzzy controller service (chapter §3). All logic lives in
// fzm_arm_core; the DDS edge in fzm_arm_node.
#include "fzm/arm/service.hpp"

int main(int argc, char** argv) {
  fzm::arm::ArmService service;
  return fzm::app::run_service(argc, argv, {"fzm-arm", "Arm fuzzy controller: one unit per link (chapter 3)"},
                               service);
}
