// fzm-sim: the world and sensor simulator. Exit status: docs/sim.md.
#include "fzm/sim/node.hpp"

int main(int argc, char** argv) {
  fzm::sim::SimNode node;
  return fzm::app::run_service(argc, argv, {"fzm-sim", "World and sensor simulator with lockstep time"},
                               node);
}
