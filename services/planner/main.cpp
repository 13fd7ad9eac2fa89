// fzm-planner: the topological and geometric levels (chapter §4.3).
#include "service.hpp"

int main(int argc, char** argv) {
  fzm::planner::PlannerService service;
  return fzm::app::run_service(
      argc, argv, {"fzm-planner", "Topological planner and geometric level for mobile robots"}, service);
}
