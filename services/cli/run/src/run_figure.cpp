#include "fzm/cli/run_figure.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fzm/arm/recorder.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"
#include "fzm/figures/from_msg.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::cli {

namespace fs = std::filesystem;
using sim::ArmSpec;
using sim::MissionGoal;
using sim::Place;
using sim::RobotGoal;
using sim::Scenario;
using sim::Summary;
using sim::World;

std::pair<int, int> parse_figure_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 100 ||
      h < 100 || w > 10000 || h > 10000) {
    throw std::invalid_argument("--figure-size: '" + text + "' is not WxH with 100 <= W, H <= 10000");
  }
  return {w, h};
}

figures::Bounds parse_figure_region(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  for (std::string part; std::getline(in, part, ',');) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("--figure-region: '" + part + "' is not a number");
    }
  }
  if (v.size() != 4 || !(v[2] > v[0]) || !(v[3] > v[1])) {
    throw std::invalid_argument("--figure-region: '" + text +
                                "' is not X0,Y0,X1,Y1 with X1 > X0 and Y1 > Y0");
  }
  figures::Bounds b;
  b.add({v[0], v[1]});
  b.add({v[2], v[3]});
  return b;
}

std::vector<fs::path> figure_files(const Scenario& scenario, const fs::path& file) {
  if (!scenario.world.robots.empty() || scenario.world.arms.empty()) return {file};
  std::vector<fs::path> out{file};
  for (std::size_t i = 1; i < scenario.world.arms.size(); ++i) {
    fs::path f = file;
    f.replace_filename(file.stem().string() + "_" + scenario.world.arms[i].id + file.extension().string());
    out.push_back(f);
  }
  return out;
}

struct FigureRecorder::Impl {
  const Scenario scenario;  // a copy: the recorder may outlive the caller's
  dds::Participant participant;
  mutable std::mutex mutex;  // guards builder (written from the middleware's threads)
  figures::MobileRunBuilder builder;
  std::unique_ptr<arm::RunRecorder> arms;
  std::unique_ptr<dds::Reader<msg::MobileState>> state;
  std::unique_ptr<dds::Reader<msg::WorldObstacles>> world;
  std::unique_ptr<dds::Reader<msg::CollisionEvent>> collision;

  Impl(const Scenario& s, int domain)
      : scenario(s), participant(dds::ParticipantOptions{.domain_id = domain}) {}

  template <typename T>
  std::unique_ptr<dds::Reader<T>> subscribe(const dds::Topic<T>& topic, const dds::EndpointOptions& options) {
    return std::make_unique<dds::Reader<T>>(
        participant, topic,
        [this](const T& sample, const dds::SampleMeta&) {
          // Nothing here throws but allocation; keep it out of the middleware anyway.
          try {
            std::lock_guard lock(mutex);
            builder.add(sample);
          } catch (...) {
          }
        },
        options);
  }

  std::size_t samples() const {
    std::lock_guard lock(mutex);
    std::size_t n = builder.states();
    if (arms) {
      for (const auto& a : scenario.world.arms) n += arms->arm(a.id).frames.size();
    }
    return n;
  }
};

FigureRecorder::FigureRecorder(const Scenario& scenario, int domain)
    : impl_(std::make_unique<Impl>(scenario, domain)) {
  Impl& m = *impl_;
  const World& w = scenario.world;
  for (const auto& r : w.robots) m.builder.set_robot(r.id, r.radius_m);
  for (const auto& g : scenario.goals) {
    if (const auto* rg = std::get_if<RobotGoal>(&g)) {
      m.builder.set_goal(rg->robot_id, {rg->position.x, rg->position.y}, rg->tolerance_m);
    } else if (const auto* mg = std::get_if<MissionGoal>(&g)) {
      const auto slash = mg->place.rfind('/');
      const Place* p = w.find_place(mg->place);
      if (!p && slash != std::string::npos) p = w.find_place(mg->place.substr(slash + 1));
      if (p) m.builder.set_goal(mg->robot_id, {p->pose.x, p->pose.y}, mg->tolerance_m);
    }
  }
  const dds::EndpointOptions keep_all{.depth = 0};
  if (!w.robots.empty()) {
    m.state = m.subscribe(dds::topics::kMobileState, keep_all);
    m.world = m.subscribe(dds::topics::kWorld, keep_all);
    m.collision = m.subscribe(dds::topics::kCollision, keep_all);
  }
  if (!w.arms.empty()) m.arms = std::make_unique<arm::RunRecorder>(m.participant);
}

FigureRecorder::~FigureRecorder() {
  // Readers before the builder they write into.
  impl_->collision.reset();
  impl_->world.reset();
  impl_->state.reset();
  impl_->arms.reset();
}

void FigureRecorder::settle(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t last = impl_->samples();
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const std::size_t now = impl_->samples();
    if (now == last) return;
    last = now;
  }
}

std::vector<fs::path> FigureRecorder::write(const FigureOptions& options, const Summary* summary) const {
  const Scenario& sc = impl_->scenario;
  std::string result;
  if (summary) {
    std::ostringstream c;
    c << to_string(summary->end) << ", " << summary->steps << " steps, " << summary->collisions
      << " collisions";
    for (const auto& r : summary->robots) {
      char buf[64];
      std::snprintf(buf, sizeof buf, ", %s path %.2f m", r.id.c_str(), r.path_length_m);
      c << buf;
    }
    result = c.str();
  }
  const auto files = figure_files(sc, options.file);
  if (!sc.world.robots.empty() || sc.world.arms.empty()) {
    figures::MobileScene scene;
    {
      std::lock_guard lock(impl_->mutex);
      scene = impl_->builder.scene(sc.name, result);
    }
    if (impl_->builder.states() == 0 && !sc.world.robots.empty())
      throw figures::FigureError("figure: no mobile state was received");
    figures::MobileOptions o;
    o.width_px = options.width_px;
    o.height_px = options.height_px;
    o.region = options.region;
    figures::write_png(scene, files.front(), o);
    return files;
  }
  for (std::size_t i = 0; i < sc.world.arms.size(); ++i) {
    const ArmSpec& a = sc.world.arms[i];
    arm::figure::Scene scene =
        impl_->arms->scene(a.id, {{a.base.x, a.base.y}, a.base.theta, a.links_m, a.link_radius_m}, sc.name);
    const arm::ArmRun run = impl_->arms->arm(a.id);
    std::ostringstream c;
    c << result;
    if (std::isfinite(run.min_clearance_m)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%smin clearance %.3f m (link %zu)", result.empty() ? "" : ", ",
                    run.min_clearance_m, run.min_clearance_link);
      c << buf;
    }
    scene.caption = c.str();
    arm::figure::Options o;
    o.width_px = options.width_px;
    o.height_px = options.height_px;
    arm::figure::write_png(scene, files[i], o);
  }
  return files;
}

}  // namespace fzm::cli
