// fzm-mission-watch: follows a run on the topics and writes its figure.
// Prints the plan and the mission's progress step by step (as `fzm goal`
// does, for a request someone else sent: a scenario, a user), and when the
// simulated run ends (fzm/sim/clock running = false) or on SIGTERM writes a
// PNG like Fig. 10 (common/figures' mobile scene with the map's sectors and
// the plan's routes) and the path driven as CSV.
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>

#include "fzm/app/service.hpp"
#include "fzm/figures/from_msg.hpp"
#include "fzm/planner/goal_command.hpp"

namespace fzm::planner {
namespace {

const char* verb(msg::PlanAction a) {
  static const char* const kVerb[] = {"follow-corridor", "traverse-junction", "traverse-room", "get-close-to",
                                      "cross"};
  const auto i = static_cast<unsigned>(a);
  return i < 5 ? kVerb[i] : "?";
}

MissionState state_of(msg::MissionState s) {
  return static_cast<MissionState>(static_cast<int>(s));  // same order (mission.hpp)
}

class Watch : public app::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--out", png_, "figure to write (PNG)")->required();
    app.add_option("--csv", csv_, "also write the path driven as CSV (robot,step,x,y)");
    app.add_option("--title", title_, "the figure's title");
    app.add_option("--width", width_px_, "the figure's width in pixels")->capture_default_str();
    app.add_option("--height", height_px_, "the figure's height in pixels")->capture_default_str();
    app.add_option("--request-id", request_id_, "the mission request to follow")->capture_default_str();
  }

  void configure(app::ServiceContext& context) override {
    auto& p = context.participant;
    map_ = std::make_unique<dds::Reader<msg::TopologicalMap>>(
        p, dds::topics::kTopologicalMap, [this](const msg::TopologicalMap& m, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          figure_.add(m);
        });
    description_ = std::make_unique<dds::Reader<msg::RobotDescription>>(
        p, dds::topics::kRobotDescription, [this](const msg::RobotDescription& d, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          figure_.add(d);
        });
    world_ = std::make_unique<dds::Reader<msg::WorldObstacles>>(
        p, dds::topics::kWorld, [this](const msg::WorldObstacles& w, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          figure_.add(w);
        });
    state_ = std::make_unique<dds::Reader<msg::MobileState>>(
        p, dds::topics::kMobileState, [this](const msg::MobileState& s, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          auto& path = paths_[s.robot_id().to_string()];
          if (path.empty() || path.back().first < s.step()) {
            path.push_back({s.step(), {s.pose().x_m(), s.pose().y_m()}});
            figure_.add(s);
          }
        });
    plan_ = std::make_unique<dds::Reader<msg::Plan>>(
        p, dds::topics::kPlan, [this](const msg::Plan& m, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          // Only the followed request's plans are drawn.
          if (m.request_id() == request_id_ && !m.steps().empty()) figure_.add(m);
          print_plan(m);
        });
    status_ = std::make_unique<dds::Reader<msg::MissionStatus>>(
        p, dds::topics::kMissionStatus, [this](const msg::MissionStatus& s, const dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          auto& f = follower(s.robot_id().to_string());
          const MissionStatusReport r{s.robot_id().to_string(),
                                      s.request_id(),
                                      state_of(s.state()),
                                      s.current_step(),
                                      s.step_count(),
                                      s.progress(),
                                      s.replans(),
                                      s.current_sector(),
                                      s.reason(),
                                      s.epoch()};
          for (const auto& l : f.on_status(r))
            std::cout << s.robot_id().to_string() << ": " << l << std::endl;
        });
    clock_ = std::make_unique<dds::Reader<msg::Clock>>(
        p, dds::topics::kClock, [this, &context](const msg::Clock& c, const dds::SampleMeta&) {
          if (!c.running()) context.shutdown.request();
        });
  }

  int run(app::ServiceContext& context) override {
    context.shutdown.wait();
    return write() ? 0 : 1;
  }

  void cleanup() override {
    clock_.reset();
    status_.reset();
    plan_.reset();
    state_.reset();
    world_.reset();
    description_.reset();
    map_.reset();
  }

 private:
  MissionFollower& follower(const std::string& robot) {
    auto it = followers_.find(robot);
    if (it == followers_.end()) it = followers_.emplace(robot, MissionFollower(robot, request_id_)).first;
    return it->second;
  }

  void print_plan(const msg::Plan& m) {
    PlanSummary s{m.request_id(), m.revision(), {}, m.total_cost_m(), {}, m.epoch()};
    for (const auto& step : m.steps())
      s.steps.push_back(std::string(verb(step.action())) + " " + step.object_id());
    s.blocked.assign(m.blocked_gateways().begin(), m.blocked_gateways().end());
    for (const auto& l : follower(m.robot_id().to_string()).on_plan(m.robot_id().to_string(), s))
      std::cout << m.robot_id().to_string() << ": " << l << std::endl;
  }

  bool write() {
    std::lock_guard lock(mutex_);
    try {
      figures::MobileOptions o;
      o.width_px = width_px_;
      o.height_px = height_px_;
      figures::write_png(figure_.scene(title_), png_, o);
    } catch (const figures::FigureError& e) {
      spdlog::error("{}", e.what());
      return false;
    }
    std::cout << "figure: " << png_ << std::endl;
    if (!csv_.empty()) {
      std::ofstream csv(csv_);
      csv << "robot,step,x_m,y_m\n";
      for (const auto& [robot, path] : paths_)
        for (const auto& [k, p] : path) csv << robot << "," << k << "," << p.x << "," << p.y << "\n";
      if (!csv) {
        spdlog::error("cannot write '{}'", csv_);
        return false;
      }
      std::cout << "path: " << csv_ << std::endl;
    }
    return true;
  }

  std::string png_, csv_, title_ = "fuzzymotion: mission";
  std::uint32_t request_id_ = 1;
  std::mutex mutex_;  // guards everything the callbacks touch below
  int width_px_ = 1000, height_px_ = 800;
  figures::MobileRunBuilder figure_;  // the world, map, plans, paths and robot radii seen
  std::map<std::string, std::vector<std::pair<std::uint64_t, figures::Point>>> paths_;  // for the CSV
  std::map<std::string, MissionFollower> followers_;
  std::unique_ptr<dds::Reader<msg::TopologicalMap>> map_;
  std::unique_ptr<dds::Reader<msg::RobotDescription>> description_;
  std::unique_ptr<dds::Reader<msg::WorldObstacles>> world_;
  std::unique_ptr<dds::Reader<msg::MobileState>> state_;
  std::unique_ptr<dds::Reader<msg::Plan>> plan_;
  std::unique_ptr<dds::Reader<msg::MissionStatus>> status_;
  std::unique_ptr<dds::Reader<msg::Clock>> clock_;
};

}  // namespace
}  // namespace fzm::planner

int main(int argc, char** argv) {
  fzm::planner::Watch watch;
  return fzm::app::run_service(
      argc, argv, {"fzm-mission-watch", "Follow a mission on the topics and draw its figure"}, watch);
}
