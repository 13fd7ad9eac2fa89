// fzm-foxglove: every fzm topic, live, for Foxglove (WebSocket protocol
// foxglove.websocket.v1), with the world as a 3D scene. docs/foxglove.md.
#include "fzm/logger/foxglove/bridge.hpp"

int main(int argc, char** argv) {
  fzm::logger::foxglove::BridgeService service;
  return fzm::app::run_service(
      argc, argv, {"fzm-foxglove", "Serves every fzm topic and the world's scene to Foxglove over WebSocket"},
      service);
}
