// fzm-security-probe: the intruder (or the control) of the intrusion tests.
// One participant from the project's factory, with whatever profile and
// identity the test gives it (--profile, $FZM_SECURITY_DIR, $FZM_IDENTITY):
//   listen: reads fzm/mobile/state for --ms and prints what it received (in
//           all, and in the last --late-ms) and how many of the domain's
//           participants and endpoints it discovered;
//   drive:  writes fzm/mobile/drive_cmd at 20 Hz for --ms and prints whether
//           its writer could be created, how many readers it matched and how
//           many commands it wrote.
// Exit 0 when it ran, 3 when the writer was refused, 1 when the participant
// could not be created (the error printed).
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>
#include <thread>

#include "fzm/dds/endpoint_graph.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"

namespace {

namespace topics = fzm::dds::topics;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the intruder (or the control) of the DDS Security intrusion tests", "fzm-security-probe"};
  std::string mode;
  std::string profile;
  std::string robot = "r1";
  int ms = 3000;
  int late_ms = 2000;
  app.add_option("mode", mode, "listen | drive")->required()->check(CLI::IsMember({"listen", "drive"}));
  app.add_option("--profile", profile,
                 "Fast DDS XML profile (default: the built-in loopback one, no security)");
  app.add_option("--ms", ms, "how long to listen or drive")->capture_default_str();
  app.add_option("--late-ms", late_ms, "listen: also count the samples of the last this many ms (late=)")
      ->capture_default_str();
  app.add_option("--robot", robot, "robot id of the drive commands")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    fzm::dds::EndpointGraph graph;
    fzm::dds::Participant participant(
        {.name = "fzm-security-probe", .profile_file = profile, .discovery = &graph});
    std::printf("probe: participant created\n");  // the expired-certificate test waits for it
    std::fflush(stdout);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    if (mode == "listen") {
      std::atomic<std::uint64_t> samples{0};
      std::atomic<std::uint64_t> late{0};
      const auto late_from = until - std::chrono::milliseconds(late_ms);
      fzm::dds::Reader<fzm::msg::MobileState> reader(
          participant, topics::kMobileState,
          [&samples, &late, late_from](const fzm::msg::MobileState&, const fzm::dds::SampleMeta&) {
            ++samples;
            if (std::chrono::steady_clock::now() >= late_from) ++late;
          });
      std::size_t matched = 0;
      while (std::chrono::steady_clock::now() < until) {
        matched = std::max(matched, reader.matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::size_t endpoints = 0;
      const auto views = graph.snapshot();
      for (const auto& v : views) endpoints += v.endpoints.size();
      std::printf("listen: samples=%llu matched=%zu participants=%zu endpoints=%zu late=%llu\n",
                  static_cast<unsigned long long>(samples.load()), matched, views.size(), endpoints,
                  static_cast<unsigned long long>(late.load()));
    } else {
      std::unique_ptr<fzm::dds::Writer<fzm::msg::DriveCommand>> writer;
      try {
        writer =
            std::make_unique<fzm::dds::Writer<fzm::msg::DriveCommand>>(participant, topics::kDriveCommand);
      } catch (const fzm::dds::DdsError& e) {
        std::printf("drive: writer refused: %s\n", e.what());
        std::fflush(stdout);
        return 3;
      }
      std::uint64_t written = 0;
      std::size_t matched = 0;
      while (std::chrono::steady_clock::now() < until) {
        fzm::msg::DriveCommand c;
        c.robot_id(robot);
        c.step(written);
        c.delta_speed_mps(0.1);
        c.valid_for_s(0.5);
        if (writer->write(c)) ++written;
        matched = std::max(matched, writer->matched());
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      std::printf("drive: writer created matched=%zu written=%llu\n", matched,
                  static_cast<unsigned long long>(written));
    }
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::printf("probe: %s\n", e.what());
    std::fflush(stdout);
    return 1;
  }
  return 0;
}
