// fzm-test-peer: the other side of the DDS integration tests. Each mode does
// one thing a test checks from its own process; it is a real fzm service
// (the same skeleton, factory and heartbeat as every other process).
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "fzm/app/service.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;

void say(const char* line) {
  std::printf("%s\n", line);
  std::fflush(stdout);
}

class PeerService : public fzm::app::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--mode", mode_, "keyed | latched | silent-after | idle | listen | mismatched")
        ->required()
        ->check(CLI::IsMember({"keyed", "latched", "silent-after", "idle", "listen", "mismatched"}));
    app.add_option("--count", count_, "samples per robot (keyed)")->capture_default_str();
    app.add_option("--period-ms", period_ms_, "publishing period (silent-after)")->capture_default_str();
    app.add_option("--duration-ms", duration_ms_, "how long to publish before going silent")
        ->capture_default_str();
    app.add_option("--work-ms", work_ms_, "time spent on each sample heard (listen)")->capture_default_str();
  }

  void configure(fzm::app::ServiceContext& ctx) override {
    if (mode_ == "keyed") {
      // The writer sees the test's reader matched before the reader may have
      // finished matching it; a history of every sample lets the reliable
      // protocol repair what the reader dropped meanwhile (with the topic's
      // keep-last 1 only the last per robot survived: a flaky test).
      state_ = std::make_unique<fzm::dds::Writer<msg::MobileState>>(ctx.participant, topics::kMobileState,
                                                                    fzm::dds::EndpointOptions{.depth = 100});
    } else if (mode_ == "silent-after") {
      state_ = std::make_unique<fzm::dds::Writer<msg::MobileState>>(ctx.participant, topics::kMobileState);
    } else if (mode_ == "listen") {
      // Busy in the transport's receive thread, as a loaded service is: the
      // state a SIGKILL most often catches it in.
      listen_ = std::make_unique<fzm::dds::Reader<msg::MobileState>>(
          ctx.participant, topics::kMobileState,
          [this](const msg::MobileState&, const fzm::dds::SampleMeta&) {
            if (!heard_.exchange(true)) say("heard");
            std::this_thread::sleep_for(std::chrono::milliseconds(work_ms_));
          });
    } else if (mode_ == "latched") {
      goal_ = std::make_unique<fzm::dds::Writer<msg::LocalGoal>>(ctx.participant, topics::kLocalGoal);
    } else if (mode_ == "mismatched") {
      // A replacement gone wrong in three ways a navigator's peers see:
      // state offered best effort (the navigator asks for reliable), drive
      // commands asked for within 10 ms (the navigator offers 2 s), and a
      // topic name with a typo.
      static const fzm::dds::Topic<msg::MobileState> best_effort_state{[] {
        auto spec = topics::kMobileState.spec;
        spec.qos.reliable = false;
        return spec;
      }()};
      static const fzm::dds::Topic<msg::DriveCommand> misspelt{[] {
        auto spec = topics::kDriveCommand.spec;
        spec.name = "fzm/mobile/drive_comand";
        return spec;
      }()};
      state_ = std::make_unique<fzm::dds::Writer<msg::MobileState>>(ctx.participant, best_effort_state);
      strict_cmd_ = std::make_unique<fzm::dds::Reader<msg::DriveCommand>>(
          ctx.participant, topics::kDriveCommand,
          [](const msg::DriveCommand&, const fzm::dds::SampleMeta&) {},
          fzm::dds::EndpointOptions{.deadline = std::chrono::milliseconds(10)});
      misspelt_ = std::make_unique<fzm::dds::Writer<msg::DriveCommand>>(ctx.participant, misspelt);
    }
  }

  int run(fzm::app::ServiceContext& ctx) override {
    if (mode_ == "keyed") {
      if (!state_->wait_for_matched(1, 20s)) return 3;
      for (int i = 0; i < count_; ++i) {
        for (const char* id : {"r1", "r2"}) {
          msg::MobileState s;
          s.robot_id(id);
          s.step(static_cast<std::uint64_t>(i));
          s.pose().x_m(id[1] == '1' ? 1.0 + i : -1.0 - i);
          state_->write(s);
        }
      }
      say("published");
    } else if (mode_ == "latched") {
      msg::LocalGoal g;
      g.robot_id("r9");
      g.goal_id(42);
      g.position().x_m(3.5);
      g.position().y_m(-2.25);
      g.active(true);
      goal_->write(g);
      say("published");
    } else if (mode_ == "silent-after") {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(duration_ms_);
      std::uint64_t step = 0;
      while (std::chrono::steady_clock::now() < until && !ctx.shutdown.requested()) {
        msg::MobileState s;
        s.robot_id("r1");
        s.step(step++);
        state_->write(s);
        std::this_thread::sleep_for(std::chrono::milliseconds(period_ms_));
      }
      say("silent");
    } else if (mode_ != "listen") {
      say("alive");
    }
    ctx.shutdown.wait_for(120s);  // bounded even if nobody stops us
    return 0;
  }

  void cleanup() override {
    state_.reset();
    goal_.reset();
    listen_.reset();
    strict_cmd_.reset();
    misspelt_.reset();
  }

 private:
  std::string mode_;
  int count_ = 10;
  int period_ms_ = 20;
  int duration_ms_ = 500;
  int work_ms_ = 0;
  std::atomic<bool> heard_{false};
  std::unique_ptr<fzm::dds::Writer<msg::MobileState>> state_;
  std::unique_ptr<fzm::dds::Writer<msg::LocalGoal>> goal_;
  std::unique_ptr<fzm::dds::Reader<msg::MobileState>> listen_;
  std::unique_ptr<fzm::dds::Reader<msg::DriveCommand>> strict_cmd_;
  std::unique_ptr<fzm::dds::Writer<msg::DriveCommand>> misspelt_;
};

}  // namespace

int main(int argc, char** argv) {
  PeerService service;
  return fzm::app::run_service(argc, argv, {"fzm-test-peer", "Peer process for the DDS integration tests"},
                               service);
}
