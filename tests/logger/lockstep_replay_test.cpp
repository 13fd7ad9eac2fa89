// `fzm replay FILE --lockstep` with real services: a lockstep run recorded
// by `fzm run --record`, replayed step by step into fresh controllers
// (fzm-planner + fzm-navigator for an office mission, fzm-navigator alone
// for a Robuter scenario), which must answer every step exactly as the
// recorded ones did; and a fresh navigator with another parameter, whose
// first different answer the replay must name. docs/logger.md, "Lockstep
// replay".
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "fzm/logger/store.hpp"
#include "fzm/sim/summary.hpp"
#include "fzm/testing/harness.hpp"
#include "record_run.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using fzm::testing::command_for;

const fs::path kScenarios = fs::path(FZM_SOURCE_DIR) / "scenarios";

// `fzm run SCENARIO --record DB --json` to its end (goals met, or the step
// limit when given); fzm-sim's summary.
fzm::sim::Summary record(int domain, const fs::path& scenario, const fs::path& db,
                         std::optional<std::uint64_t> step_limit = std::nullopt) {
  fzm::testing::ProcessGroup procs(domain);
  std::vector<std::string> args{"run",      scenario.string(),      "--record",  db.string(), "--json",
                                "--domain", std::to_string(domain), "--timeout", "120"};
  if (step_limit) args.insert(args.end(), {"--step-limit", std::to_string(*step_limit)});
  auto& run = procs.start("run", command_for("fzm", args), {}, fzm::process::Output::kPipe);
  std::vector<std::string> lines;
  fzm::testing::wait_for_line(run, "never printed", 150s, &lines);
  const auto status = run.wait_for(30s);
  EXPECT_TRUE(status.has_value());
  for (const auto& l : lines) {
    if (!l.empty() && l.front() == '{') return fzm::sim::summary_from_json(l);
  }
  ADD_FAILURE() << "fzm run printed no summary";
  return {};
}

// Samples DDS counted lost in a recording (the heartbeats aside): a logger
// that fell behind a keep-last 1 writer on a loaded machine (docs/logger.md,
// "What it does not cover"). Such a recording has holes and cannot be
// replayed exactly.
std::uint64_t lost(const fs::path& db) {
  fzm::logger::LogFile log(db.string());
  std::uint64_t n = 0;
  for (const auto& t : log.topics())
    if (t.info.name != "fzm/system/heartbeat") n += t.lost;
  return n;
}

// record(), again (at most 3 times) while the recording lost samples.
fzm::sim::Summary record_complete(int domain, const fs::path& scenario, const fs::path& db) {
  fzm::sim::Summary summary;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    fs::remove(db);
    summary = record(domain, scenario, db);
    const auto n = lost(db);
    if (n == 0) return summary;
    std::printf("recording %d of %s lost %llu samples: recording again\n", attempt, scenario.c_str(),
                static_cast<unsigned long long>(n));
  }
  ADD_FAILURE() << "three recordings of " << scenario << " lost samples";
  return summary;
}

struct Replayed {
  int status = -1;
  std::vector<std::string> lines;
  std::uint64_t steps = 0, recorded_steps = 0, mismatches = ~0ULL;
  std::string first_mismatch;
  std::string digests;
  std::string text() const {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
  }
};

// Starts `controllers` (name, argv) on `domain`, then `fzm replay DB
// --lockstep`; its report. The controllers end with the replay's final
// clock (--exit-on-clock-end) or are stopped with the group.
Replayed replay(int domain, const fs::path& db,
                const std::vector<std::pair<std::string, std::vector<std::string>>>& controllers) {
  fzm::testing::ProcessGroup procs(domain);
  for (const auto& [name, argv] : controllers) procs.start(name, argv);
  auto& r = procs.start("replay",
                        command_for("fzm", {"replay", db.string(), "--lockstep", "--domain",
                                            std::to_string(domain), "--log-level", "warn"}),
                        {}, fzm::process::Output::kPipe);
  Replayed out;
  fzm::testing::wait_for_line(r, "never printed", 120s, &out.lines);
  const auto status = r.wait_for(20s);
  out.status = status ? status->code : -1;
  const std::regex steps(R"(lockstep replay: (\d+) of (\d+) steps)");
  const std::regex mismatches(R"(^mismatches: (\d+))");
  for (const auto& l : out.lines) {
    std::smatch m;
    if (std::regex_search(l, m, steps)) {
      out.steps = std::stoull(m[1]);
      out.recorded_steps = std::stoull(m[2]);
    }
    if (std::regex_search(l, m, mismatches)) out.mismatches = std::stoull(m[1]);
    if (l.rfind("first mismatch: ", 0) == 0) out.first_mismatch = l.substr(16);
    if (l.rfind("outputs digest: ", 0) == 0) out.digests = l;
  }
  return out;
}

std::vector<std::string> navigator(std::vector<std::string> extra) {
  std::vector<std::string> args{"--lockstep-name", "navigator", "--exit-on-clock-end", "--log-level", "warn"};
  args.insert(args.end(), extra.begin(), extra.end());
  return command_for("fzm-navigator", args);
}

bool same_digests(const std::string& line) {
  const std::regex d(R"(recorded ([0-9a-f]+), fresh ([0-9a-f]+))");
  std::smatch m;
  return std::regex_search(line, m, d) && m[1] == m[2];
}

// An office mission: fzm-planner (both levels) and fzm-navigator, as the
// scenario starts them, must answer every step as recorded.
void office_mission_replays_exactly(const std::string& name) {
  fzm::testing::DomainLease domain;
  const auto dir = fzm::logger::testing::scratch("lockstep", name);
  const auto db = dir / (name + ".db");
  const auto scenario = kScenarios / "office" / (name + ".yaml");
  const auto summary = record_complete(domain.id(), scenario, db);
  ASSERT_TRUE(summary.goals_met);
  ASSERT_EQ(summary.lockstep_timeouts, 0U);
  // The scenario's processes, as fzm run starts them (docs/sim.md).
  const auto r =
      replay(domain.id(), db,
             {{"planner", command_for("fzm-planner", {"--map", (kScenarios / "office" / "map.yaml").string(),
                                                      "--lockstep-name", "planner", "--log-level", "warn"})},
              {"navigator", navigator({"--escape", "off"})}});
  EXPECT_EQ(r.status, 0) << r.text();
  EXPECT_EQ(r.mismatches, 0U) << r.text();
  // Steps 0..K: the final state is step K = the summary's steps.
  EXPECT_EQ(r.steps, summary.steps + 1) << r.text();
  EXPECT_EQ(r.recorded_steps, summary.steps + 1) << r.text();
  EXPECT_TRUE(same_digests(r.digests)) << r.text();
  std::printf("%s", r.text().c_str());
  if (r.status == 0) fs::remove_all(dir);
}

TEST(LockstepReplay, AnOfficeMissionReplayedIntoAFreshPlannerAndNavigatorAnswersEveryStepAsRecorded) {
  office_mission_replays_exactly("exp3");
}

// D7 closes at 40 s (step 800): the world sample of that step is replayed at
// that step, and the fresh planner replans exactly as the recorded one.
TEST(LockstepReplay, AReplanAfterADoorClosesIsReplayedExactly) {
  office_mission_replays_exactly("d7_closed");
}

TEST(LockstepReplay, ARobuterRunReplayedIntoAFreshNavigatorAnswersEveryStepAsRecorded) {
  fzm::testing::DomainLease domain;
  const auto dir = fzm::logger::testing::scratch("lockstep", "robuter");
  const auto db = dir / "local_a.db";
  const auto scenario = kScenarios / "robuter" / "local_a.yaml";
  const auto summary = record_complete(domain.id(), scenario, db);
  ASSERT_TRUE(summary.goals_met);
  ASSERT_EQ(summary.lockstep_timeouts, 0U);
  const auto r = replay(domain.id(), db, {{"navigator", navigator({})}});
  EXPECT_EQ(r.status, 0) << r.text();
  EXPECT_EQ(r.mismatches, 0U) << r.text();
  EXPECT_EQ(r.steps, summary.steps + 1) << r.text();
  EXPECT_TRUE(same_digests(r.digests)) << r.text();
  std::printf("%s", r.text().c_str());

  // The same recording into a navigator that keeps a constant speed: its
  // first answer differs, and the replay says where.
  const auto other = replay(domain.id(), db, {{"navigator", navigator({"--speed-mode", "steering_only"})}});
  EXPECT_EQ(other.status, 1) << other.text();
  EXPECT_GT(other.mismatches, 0U) << other.text();
  EXPECT_NE(other.mismatches, ~0ULL) << other.text();
  EXPECT_FALSE(same_digests(other.digests)) << other.text();
  // Named: a step, a topic and a key, recorded against fresh.
  const std::regex first(R"(^step \d+, fzm/[a-z_/]+, key [^:]+: .+recorded .+)");
  EXPECT_TRUE(std::regex_search(other.first_mismatch, first)) << other.text();
  std::printf("%s", other.text().c_str());
  if (r.status == 0) fs::remove_all(dir);
}

}  // namespace
