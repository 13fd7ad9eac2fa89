// The lockstep replay's logic without DDS (fzm/logger/lockstep_replay.hpp):
// a recording written with the store (samples serialized by the generated
// types, two writers: fzm-sim and a navigator) split into steps, and fresh
// answers checked against it.
#include <unistd.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "fzm/logger/contracts.hpp"
#include "fzm/logger/idl.hpp"
#include "fzm/logger/lockstep_replay.hpp"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"

namespace {

using namespace fzm::logger;
namespace fs = std::filesystem;
namespace msg = fzm::msg;

template <class T>
std::vector<std::uint8_t> cdr(const T& value) {
  std::vector<char> buffer(1 << 16);
  eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr c(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  c.serialize_encapsulation();
  value.serialize(c);
  return {buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(c.getSerializedDataLength())};
}

msg::LockstepOrigin origin(const std::string& writer, std::uint64_t step, std::uint64_t seq) {
  msg::LockstepOrigin o;
  o.writer(writer);
  o.step(step);
  o.seq(seq);
  return o;
}

msg::OutputMark mark(const std::string& writer, const std::string& topic, const std::string& key,
                     std::uint64_t seq) {
  msg::OutputMark m;
  m.writer(writer);
  m.topic(topic);
  m.key(key);
  m.seq(seq);
  return m;
}

constexpr Guid kSim{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 1, 2};
constexpr Guid kNav{2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 0, 0, 1, 2};

// What fzm-sim and a navigator wrote in a 3-step run (steps 0, 1 answered;
// step 2 the final state), with the sim re-sending step 1's state once.
struct RecordedRun {
  msg::Clock clock(std::uint64_t k, bool running = true) const {
    msg::Clock c;
    c.step(k);
    c.dt_s(0.05);
    c.mode(msg::CLOCK_MODE_LOCKSTEP);
    c.running(running);
    if (with_manifest) {
      c.participants().push_back("navigator");
      c.manifest().push_back(mark("sim", "fzm/mobile/state", "r1", k + 1));
      if (k > 0) c.manifest().push_back(mark("navigator", "fzm/nav/status", "r1", k));
    }
    return c;
  }
  static msg::MobileState state(std::uint64_t k) {
    msg::MobileState s;
    s.robot_id("r1");
    s.step(k);
    s.origin(origin("sim", k, k + 1));
    s.pose().x_m(1.0 + 0.1 * static_cast<double>(k));
    return s;
  }
  static msg::RangeScan scan(std::uint64_t k) {
    msg::RangeScan s;
    s.robot_id("r1");
    s.step(k);
    s.ranges_m({1.0f, 2.0f, static_cast<float>(k)});
    return s;
  }
  static msg::DriveCommand command(std::uint64_t k, double dh = 0.1) {
    msg::DriveCommand c;
    c.robot_id("r1");
    c.step(k);
    c.delta_heading_rad(dh);
    c.delta_speed_mps(0.05);
    return c;
  }
  static msg::NavigationStatus status(std::uint64_t k) {
    msg::NavigationStatus s;
    s.robot_id("r1");
    s.step(k);
    s.origin(origin("navigator", k, k + 1));
    s.distance_to_goal_m(5.0 - static_cast<double>(k));
    return s;
  }
  static msg::StepAck ack(std::uint64_t k) {
    msg::StepAck a;
    a.participant("navigator");
    a.step(k);
    a.outputs().push_back(mark("navigator", "fzm/nav/status", "r1", k + 1));
    return a;
  }
  static msg::LocalGoal goal() {
    msg::LocalGoal g;
    g.robot_id("r1");
    g.goal_id(1);
    g.active(true);
    g.origin(origin("sim", 0, 1));
    return g;
  }

  explicit RecordedRun(const std::string& name) {
    dir = fs::temp_directory_path() / ("fzm-lockstep-unit-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    path = (dir / "run.db").string();
  }
  ~RecordedRun() { fs::remove_all(dir); }

  std::uint32_t topic(const std::string& name, const std::string& type, const std::string& file) {
    TopicInfo t;
    t.name = name;
    t.type_name = type;
    t.idl_file = file;
    topics.push_back(t);
    bool have = false;
    for (const auto& ty : types) have = have || ty.name == type;
    if (!have) types.push_back({type, file, self_contained_idl(contract_files(), file)});
    return static_cast<std::uint32_t>(topics.size() - 1);
  }
  template <class T>
  void add(std::uint32_t t, const T& value, const Guid& writer) {
    Sample s;
    s.topic = t;
    s.log_time_ns = ++tick;
    s.writer_guid = writer;
    s.sequence_number = static_cast<std::uint64_t>(tick);
    s.data = cdr(value);
    samples.push_back(std::move(s));
  }

  void write(std::uint64_t skip_clock = ~0ULL) {
    const auto c = topic("fzm/sim/clock", "fzm::msg::Clock", "sim");
    const auto st = topic("fzm/mobile/state", "fzm::msg::MobileState", "mobile");
    const auto sc = topic("fzm/mobile/scan", "fzm::msg::RangeScan", "mobile");
    const auto g = topic("fzm/nav/local_goal", "fzm::msg::LocalGoal", "mobile");
    const auto cmd = topic("fzm/mobile/drive_cmd", "fzm::msg::DriveCommand", "mobile");
    const auto ns = topic("fzm/nav/status", "fzm::msg::NavigationStatus", "mobile");
    const auto ack_t = topic("fzm/sim/step_ack", "fzm::msg::StepAck", "sim");
    add(g, goal(), kSim);
    for (std::uint64_t k = 0; k < 3; ++k) {
      if (k != skip_clock) add(c, clock(k, k < 2), kSim);
      add(st, state(k), kSim);
      add(sc, scan(k), kSim);
      if (k == 1) add(st, state(k), kSim);  // a re-send
      if (k == 2) break;
      add(cmd, command(k), kNav);
      add(ns, status(k), kNav);
      add(ack_t, ack(k), kNav);
      if (k == 1) add(cmd, command(k), kNav);  // the navigator answering the re-send
    }
    StoreOptions o;
    o.path = path;
    StoreWriter w(o, topics, types);
    for (auto& s : samples) w.push(std::move(s));
    w.close();
  }

  bool with_manifest = true;
  fs::path dir;
  std::string path;
  std::vector<TopicInfo> topics;
  std::vector<TypeInfo> types;
  std::vector<Sample> samples;
  std::int64_t tick = 0;
};

template <class T>
void observe(ReplayCheck& check, const std::string& topic, const T& value) {
  const auto bytes = cdr(value);
  check.observe(topic, bytes.data(), bytes.size());
}

TEST(LockstepReplayCore, SplitsARecordingIntoTheStepsTheSimulatorWrote) {
  RecordedRun run("split");
  run.write();
  LogFile log(run.path);
  const LockstepRecording rec(log);
  ASSERT_EQ(rec.steps().size(), 3U);
  const auto& s0 = rec.steps()[0];
  EXPECT_EQ(s0.step, 0U);
  EXPECT_TRUE(s0.running);
  EXPECT_EQ(s0.participants, std::vector<std::string>{"navigator"});
  EXPECT_EQ(s0.robots, std::vector<std::string>{"r1"});
  ASSERT_EQ(s0.before_clock.size(), 1U);  // the goal, stamped step 0
  EXPECT_EQ(s0.before_clock[0].topic, "fzm/nav/local_goal");
  ASSERT_EQ(s0.data.size(), 2U);  // state and scan, re-sent while waiting
  EXPECT_EQ(rec.steps()[1].data.size(), 2U) << "the recorded re-send is written once";
  EXPECT_EQ(rec.sim_resends(), 1U);
  EXPECT_FALSE(rec.steps()[2].running);
  EXPECT_TRUE(rec.steps()[2].robots.empty());
  // The navigator's outputs: 2 commands, 2 statuses, 2 acks; the command
  // written again for the re-send is one output.
  EXPECT_EQ(rec.outputs().size(), 6U);
  EXPECT_EQ(rec.output_repeats(), 1U);
  EXPECT_EQ(rec.sim_topics(), (std::set<std::string>{"fzm/sim/clock", "fzm/mobile/state", "fzm/mobile/scan",
                                                     "fzm/nav/local_goal"}));
  EXPECT_EQ(rec.output_topics(),
            (std::set<std::string>{"fzm/mobile/drive_cmd", "fzm/nav/status", "fzm/sim/step_ack"}));
}

TEST(LockstepReplayCore, AStepIsAnsweredByTheAckItsCommandAndEveryOutputTheAckLists) {
  RecordedRun run("answered");
  run.write();
  LogFile log(run.path);
  const LockstepRecording rec(log);
  ReplayCheck check(rec);
  const auto& s0 = rec.steps()[0];
  EXPECT_FALSE(check.answered(s0));
  observe(check, "fzm/sim/step_ack", RecordedRun::ack(0));
  EXPECT_FALSE(check.answered(s0));
  EXPECT_EQ(check.waiting_for(s0),
            (std::vector<std::string>{"the drive command of r1", "fzm/nav/status r1 seq 1 from navigator"}));
  observe(check, "fzm/mobile/drive_cmd", RecordedRun::command(0));
  observe(check, "fzm/nav/status", RecordedRun::status(0));
  EXPECT_TRUE(check.answered(s0));
  observe(check, "fzm/mobile/drive_cmd", RecordedRun::command(1));
  observe(check, "fzm/mobile/drive_cmd", RecordedRun::command(1));  // a repeat
  observe(check, "fzm/nav/status", RecordedRun::status(1));
  observe(check, "fzm/sim/step_ack", RecordedRun::ack(1));
  EXPECT_TRUE(check.answered(rec.steps()[1]));
  check.finish(1);
  EXPECT_EQ(check.mismatch_count(), 0U);
  EXPECT_EQ(check.compared(), 6U);
  EXPECT_EQ(check.equal(), 6U);
  EXPECT_EQ(check.fresh_repeats(), 1U);
  EXPECT_EQ(check.recorded_digest(), check.fresh_digest());
}

TEST(LockstepReplayCore, NamesTheFirstDifferenceAndWhatIsMissingOrUnexpected) {
  RecordedRun run("differs");
  run.write();
  LogFile log(run.path);
  const LockstepRecording rec(log);
  ReplayCheck check(rec);
  observe(check, "fzm/mobile/drive_cmd", RecordedRun::command(0, 0.25));  // recorded 0.1
  observe(check, "fzm/sim/step_ack", RecordedRun::ack(0));
  observe(check, "fzm/nav/status", RecordedRun::status(0));
  auto extra = RecordedRun::status(1);
  extra.origin().seq(9);  // an output the recording does not hold
  observe(check, "fzm/nav/status", extra);
  check.finish(1);  // step 1's recorded command, status and ack never came
  EXPECT_EQ(check.mismatch_count(), 5U);
  ASSERT_FALSE(check.mismatches().empty());
  const Mismatch& first = check.mismatches().front();
  EXPECT_EQ(first.kind, Mismatch::Kind::kDiffers);
  EXPECT_EQ(first.step, 0U);
  EXPECT_EQ(first.topic, "fzm/mobile/drive_cmd");
  EXPECT_EQ(first.key, "r1");
  EXPECT_EQ(first.field, "delta_heading_rad");
  EXPECT_EQ(first.recorded, "0.1");
  EXPECT_EQ(first.fresh, "0.25");
  EXPECT_EQ(describe(first),
            "step 0, fzm/mobile/drive_cmd, key r1: differs in delta_heading_rad: recorded 0.1, fresh 0.25");
  int unexpected = 0, missing = 0;
  for (const auto& m : check.mismatches()) {
    unexpected += m.kind == Mismatch::Kind::kUnexpected;
    missing += m.kind == Mismatch::Kind::kMissing;
  }
  EXPECT_EQ(unexpected, 1);
  EXPECT_EQ(missing, 3);
  EXPECT_NE(check.recorded_digest(), check.fresh_digest());
}

TEST(LockstepReplayCore, RefusesARecordingWithoutManifestOrWithAGap) {
  {
    RecordedRun run("legacy");
    run.with_manifest = false;
    run.write();
    LogFile log(run.path);
    try {
      LockstepRecording rec(log);
      ADD_FAILURE() << "a clock without a manifest accepted";
    } catch (const LockstepReplayError& e) {
      EXPECT_NE(std::string(e.what()).find("no manifest"), std::string::npos) << e.what();
    }
  }
  {
    RecordedRun run("gap");
    run.write(1);
    LogFile log(run.path);
    try {
      LockstepRecording rec(log);
      ADD_FAILURE() << "a recording without step 1's clock accepted";
    } catch (const LockstepReplayError& e) {
      EXPECT_NE(std::string(e.what()).find("no clock for step 1"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
