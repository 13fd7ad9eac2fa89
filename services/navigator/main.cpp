// fzm-navigator: the mobile robots' fuzzy local navigator (chapter §4.1-4.2).
#include "node.hpp"

int main(int argc, char** argv) {
  fzm::navigator::NavigatorService service;
  return fzm::app::run_service(argc, argv, {"fzm-navigator", "Fuzzy local navigator for mobile robots"},
                               service);
}
