// fzm-bench-latency: the DDS round-trip floor. With no --role it starts its
// own pong process (same binary) and measures 64 B and 1 KB samples.
#include <cstdio>
#include <iostream>

#include "fzm/app/service.hpp"
#include "fzm/process/child.hpp"
#include "latency.hpp"

int main(int argc, char** argv) {
  CLI::App app{"DDS round-trip latency between two processes through the project's factory",
               "fzm-bench-latency"};
  fzm::app::CommonOptions common;
  fzm::app::add_common_options(app, common);
  std::string role = "both";
  std::size_t count = 10000;
  std::size_t warmup = 1000;
  std::vector<std::size_t> sizes{64, 1024};
  app.add_option("--role", role, "both (spawns the pong side), ping or pong")
      ->check(CLI::IsMember({"both", "ping", "pong"}))
      ->capture_default_str();
  app.add_option("--count", count, "measured round trips per size")->capture_default_str();
  app.add_option("--warmup", warmup, "round trips before measuring")->capture_default_str();
  app.add_option("--sizes", sizes, "payload sizes in bytes")->capture_default_str();
  std::string qos = "bench";
  app.add_option("--qos", qos,
                 "bench: fzm/bench/ping and pong as the catalogue has them; loop: with the navigator loop's "
                 "deadlines endpoint by endpoint (both sides must agree; bench/latency/latency.hpp)")
      ->check(CLI::IsMember({"bench", "loop"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  fzm::app::ShutdownSignal shutdown;
  try {
    fzm::app::apply_logging(common, "fzm-bench-latency");
    fzm::dds::Participant participant(fzm::app::participant_options(common, "fzm-bench-latency-" + role));
    if (role == "pong") {
      fzm::bench::run_pong(
          participant, [&] { return shutdown.requested(); }, fzm::bench::parse_raw_qos(qos));
      return 0;
    }
    std::optional<fzm::process::Child> pong;
    if (role == "both") {
      fzm::process::Spec spec;
      spec.argv = {"/proc/self/exe",
                   "--role",
                   "pong",
                   "--qos",
                   qos,
                   "--domain",
                   std::to_string(participant.domain_id())};
      pong.emplace(fzm::process::Child::spawn(spec));
    }
    std::cout
        << "| payload                | samples | median us |    p90 us |    p99 us |    max us | lost  |\n"
        << "|------------------------|---------|-----------|-----------|-----------|-----------|-------|\n";
    for (auto size : sizes) {
      const auto stats =
          fzm::bench::run_ping(participant, size, warmup, count, fzm::bench::parse_raw_qos(qos));
      std::cout << fzm::bench::format_row(std::to_string(size) + " B payload", stats) << std::endl;
    }
    if (pong) pong->terminate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fzm-bench-latency: %s\n", e.what());
    return 1;
  }
  return 0;
}
