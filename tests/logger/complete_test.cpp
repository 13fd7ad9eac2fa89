// `fzm run --record` holds every sample of a lockstep run from step 0: the
// simulator's state for every step and the controller's command for every
// step it answered, each writer's samples 1..n without a gap. Real
// processes (fzm run, fzm-logger, fzm-sim, fzm-navigator / fzm-arm) over DDS
// in lockstep; short runs, repeated, because a 60-step run lasts only
// milliseconds and a late match loses its first samples (docs/logger.md,
// "What a recording made by fzm run holds").
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "fzm/logger/decode.hpp"
#include "fzm/logger/store.hpp"
#include "fzm/msg/arm.h"
#include "fzm/msg/mobile.h"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"
#include "record_run.hpp"

namespace {

using namespace std::chrono_literals;
using namespace fzm::logger;
namespace fs = std::filesystem;
namespace msg = fzm::msg;

const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";

fs::path scratch(const std::string& name) {
  return fzm::logger::testing::scratch("complete", name);
}

// On a domain of its own.
fzm::sim::Summary record_run(const fs::path& scenario, const fs::path& db, std::uint64_t steps) {
  fzm::testing::DomainLease domain;
  return fzm::logger::testing::record_run(domain.id(), scenario, db, steps);
}

std::string ranges(const std::set<std::uint64_t>& steps) {
  std::ostringstream out;
  for (auto it = steps.begin(); it != steps.end();) {
    auto end = it;
    while (std::next(end) != steps.end() && *std::next(end) == *end + 1) ++end;
    out << (it == steps.begin() ? "" : ",") << *it;
    if (end != it) out << "-" << *end;
    it = std::next(end);
  }
  return out.str();
}

// What one topic of the recording holds for one robot or arm.
struct Held {
  std::set<std::uint64_t> steps;
  std::map<Guid, std::vector<std::uint64_t>> sequence;  // per writer, in recorded order
  std::uint64_t lost = 0;
  bool present = false;
};

template <class T, class Id>
Held held(LogFile& log, const std::string& topic, const std::string& id, Id id_of) {
  Held h;
  const auto* t = log.find_topic(topic);
  if (t == nullptr) return h;
  h.present = true;
  h.lost = t->lost;
  log.for_each_sample({t->id}, [&](const StoredSample& s) {
    T v;
    if (!decode_generated(s, v)) {
      ADD_FAILURE() << topic << ": a sample that does not decode";
      return true;
    }
    h.sequence[s.writer_guid].push_back(s.sequence_number);
    if (id_of(v) == id) h.steps.insert(v.step());
    return true;
  });
  return h;
}

// Empty when `h` holds every step of `wanted` and each writer's samples
// 1..n; otherwise what is missing.
std::string missing(const std::string& topic, const Held& h, std::uint64_t first, std::uint64_t last) {
  if (!h.present) return topic + ": not in the recording\n";
  std::ostringstream out;
  std::set<std::uint64_t> absent;
  for (std::uint64_t k = first; k <= last; ++k) {
    if (h.steps.count(k) == 0) absent.insert(k);
  }
  if (!absent.empty())
    out << topic << ": " << absent.size() << " of " << (last - first + 1) << " steps missing ("
        << ranges(absent) << "); held " << h.steps.size() << "\n";
  for (const auto& [guid, seq] : h.sequence) {
    for (std::size_t i = 0; i < seq.size(); ++i) {
      if (seq[i] != i + 1) {
        out << topic << ": a writer's sample " << (i + 1) << " has sequence number " << seq[i] << " ("
            << seq.size() << " samples from it)\n";
        break;
      }
    }
  }
  if (h.lost != 0) out << topic << ": " << h.lost << " samples lost (DDS)\n";
  return out.str();
}

// The robot's state for steps 0..steps (the last one is the final state
// fzm-sim sends when the run ends) and its command for steps 0..steps-1:
// with no lockstep timeout, the simulator advanced past step k only on the
// controller's answer stamped k.
std::string incomplete_mobile(const fs::path& db, const fzm::sim::Summary& summary) {
  if (summary.steps == 0) return "the run made no step\n";
  LogFile log(db.string());
  const auto robot = [](const auto& v) { return v.robot_id().to_string(); };
  return missing("fzm/mobile/state", held<msg::MobileState>(log, "fzm/mobile/state", "r1", robot), 0,
                 summary.steps) +
         missing("fzm/mobile/scan", held<msg::RangeScan>(log, "fzm/mobile/scan", "r1", robot), 0,
                 summary.steps) +
         missing("fzm/mobile/drive_cmd", held<msg::DriveCommand>(log, "fzm/mobile/drive_cmd", "r1", robot), 0,
                 summary.steps - 1) +
         missing("fzm/nav/status", held<msg::NavigationStatus>(log, "fzm/nav/status", "r1", robot), 0,
                 summary.steps - 1);
}

std::string incomplete_arm(const fs::path& db, const fzm::sim::Summary& summary) {
  if (summary.steps == 0) return "the run made no step\n";
  LogFile log(db.string());
  const auto arm = [](const auto& v) { return v.arm_id().to_string(); };
  return missing("fzm/arm/state", held<msg::ArmState>(log, "fzm/arm/state", "adept", arm), 0, summary.steps) +
         missing("fzm/arm/proximity", held<msg::LinkProximity>(log, "fzm/arm/proximity", "adept", arm), 0,
                 summary.steps) +
         missing("fzm/arm/joint_cmd", held<msg::JointCommand>(log, "fzm/arm/joint_cmd", "adept", arm), 0,
                 summary.steps - 1) +
         missing("fzm/arm/status", held<msg::ArmStatus>(log, "fzm/arm/status", "adept", arm), 0,
                 summary.steps - 1);
}

TEST(LoggerRunRecord, TenShortNavigatorRunsHoldEveryStepFromZero) {
  const auto dir = scratch("mobile");
  constexpr int kRuns = 10;
  int incomplete = 0;
  for (int run = 0; run < kRuns; ++run) {
    const auto db = dir / ("run" + std::to_string(run) + ".db");
    const auto summary = record_run(kScenarios / "robuter" / "local_a.yaml", db, 60);
    ASSERT_EQ(summary.steps, 60U) << "run " << run;
    ASSERT_EQ(summary.lockstep_timeouts, 0U) << "run " << run;
    const auto what = incomplete_mobile(db, summary);
    if (!what.empty()) ++incomplete;
    EXPECT_EQ(what, "") << "run " << run << " of " << kRuns << " (" << db.string() << ")";
  }
  std::printf("%d of %d recordings incomplete\n", incomplete, kRuns);
  if (incomplete == 0) fs::remove_all(dir);
}

TEST(LoggerRunRecord, AnArmRunHoldsEveryStepFromZero) {
  const auto dir = scratch("arm");
  const auto db = dir / "run.db";
  const auto summary = record_run(kScenarios / "arm" / "adept_a.yaml", db, 200);
  ASSERT_EQ(summary.steps, 200U);
  ASSERT_EQ(summary.lockstep_timeouts, 0U);
  const auto what = incomplete_arm(db, summary);
  EXPECT_EQ(what, "") << db.string();
  if (what.empty()) fs::remove_all(dir);
}

}  // namespace
