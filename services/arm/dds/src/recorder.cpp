#include "fzm/arm/recorder.hpp"

#include <algorithm>
#include <cmath>

namespace fzm::arm {
namespace {

// "arm/adept/link2" -> "adept"; empty if the body is not an arm's.
std::string arm_of(const std::string& body) {
  if (body.rfind("arm/", 0) != 0) return {};
  const auto end = body.find('/', 4);
  return body.substr(4, end == std::string::npos ? std::string::npos : end - 4);
}

}  // namespace

RunRecorder::RunRecorder(dds::Participant& participant) {
  const dds::EndpointOptions all{.depth = 0};
  state_ = std::make_unique<dds::Reader<msg::ArmState>>(
      participant, dds::topics::kArmState,
      [this](const msg::ArmState& s, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        arms_[s.arm_id().to_string()].frames.push_back({s.step(), s.joint_position_rad()});
      },
      all);
  proximity_ = std::make_unique<dds::Reader<msg::LinkProximity>>(
      participant, dds::topics::kLinkProximity,
      [this](const msg::LinkProximity& p, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        ArmRun& run = arms_[p.arm_id().to_string()];
        ++run.proximity_samples;
        for (std::size_t j = 0; j < p.links().size(); ++j) {
          const auto& d = p.links()[j];
          const auto note = [&](double m) {
            if (m < run.min_clearance_m) {
              run.min_clearance_m = m;
              run.min_clearance_step = p.step();
              run.min_clearance_link = j + 1;
            }
          };
          if (d.left_detected()) note(-d.left_m());
          if (d.right_detected()) note(d.right_m());
        }
      },
      all);
  target_ = std::make_unique<dds::Reader<msg::ArmTarget>>(
      participant, dds::topics::kArmTarget, [this](const msg::ArmTarget& t, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        arms_[t.arm_id().to_string()].target_rad = t.joint_target_rad();
      });
  status_ = std::make_unique<dds::Reader<msg::ArmStatus>>(
      participant, dds::topics::kArmStatus,
      [this](const msg::ArmStatus& s, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        ArmRun& run = arms_[s.arm_id().to_string()];
        run.last_status = s;
        if (s.state() != msg::ARM_STOPPED) run.last_answer = s;
        if (run.states_seen.empty() || run.states_seen.back() != s.state())
          run.states_seen.push_back(s.state());
      },
      all);
  world_ = std::make_unique<dds::Reader<msg::WorldObstacles>>(
      participant, dds::topics::kWorld, [this](const msg::WorldObstacles& w, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        for (const auto& o : w.obstacles()) {
          if (!o.moving()) {
            if (static_seen_[o.id()]) continue;
            static_seen_[o.id()] = true;
          }
          obstacles_.push_back(figures::arm_obstacle(o, o.moving() ? w.step() : 0));
        }
      });
  collision_ = std::make_unique<dds::Reader<msg::CollisionEvent>>(
      participant, dds::topics::kCollision, [this](const msg::CollisionEvent& e, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        for (const std::string& body : {e.body_a(), e.body_b()}) {
          const std::string id = arm_of(body);
          if (id.empty()) continue;
          ArmRun& run = arms_[id];
          ++run.collisions;
          run.collision_points.push_back({e.position().x_m(), e.position().y_m()});
        }
      });
}

RunRecorder::~RunRecorder() {
  // Readers first: no callback may run while the maps go.
  collision_.reset();
  world_.reset();
  status_.reset();
  target_.reset();
  proximity_.reset();
  state_.reset();
}

bool RunRecorder::wait_for_matched(std::chrono::milliseconds timeout) const {
  return state_->wait_for_matched(1, timeout) && proximity_->wait_for_matched(1, timeout) &&
         world_->wait_for_matched(1, timeout) && collision_->wait_for_matched(1, timeout);
}

bool RunRecorder::wait_for_arm_status(std::chrono::milliseconds timeout) const {
  return status_->wait_for_matched(1, timeout);
}

ArmRun RunRecorder::arm(const std::string& arm_id) const {
  std::lock_guard lock(mutex_);
  const auto it = arms_.find(arm_id);
  return it == arms_.end() ? ArmRun{} : it->second;
}

std::vector<figures::ArmObstacle> RunRecorder::obstacles() const {
  std::lock_guard lock(mutex_);
  return obstacles_;
}

figures::ArmScene RunRecorder::scene(const std::string& arm_id, const figures::ArmGeometry& geometry,
                                     const std::string& title) const {
  const ArmRun run = arm(arm_id);
  figures::ArmScene scene;
  scene.title = title;
  scene.arm = geometry;
  scene.trajectory = run.frames;
  std::stable_sort(scene.trajectory.begin(), scene.trajectory.end(),
                   [](const figures::ArmFrame& a, const figures::ArmFrame& b) { return a.step < b.step; });
  // A step the simulator sent again appears twice: keep one.
  scene.trajectory.erase(
      std::unique(scene.trajectory.begin(), scene.trajectory.end(),
                  [](const figures::ArmFrame& a, const figures::ArmFrame& b) { return a.step == b.step; }),
      scene.trajectory.end());
  scene.obstacles = obstacles();
  scene.target_rad = run.target_rad;
  scene.collisions = run.collision_points;
  return scene;
}

}  // namespace fzm::arm
