// `fzm conform ROLE -- COMMAND...` (docs/conformance.md) as a user runs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fzm/testing/harness.hpp"

namespace {

using namespace std::chrono_literals;
using fzm::testing::command_for;

struct CliRun {
  int code = -1;
  std::string out;
};

// Runs `fzm conform ARGS...` to its end; its output (stdout and stderr, in
// a file: the table is on stdout, the progress on stderr) and exit status.
CliRun fzm_conform(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"conform"};
  argv.insert(argv.end(), args.begin(), args.end());
  fzm::testing::DomainLease domain;  // the kit leases its own; this one keeps FZM_DOMAIN off 0
  const auto file =
      std::filesystem::temp_directory_path() / ("fzm-conform-cli-test-" + domain.str() + ".out");
  std::filesystem::remove(file);
  fzm::process::Spec spec;
  spec.argv = command_for("fzm", argv);
  spec.env["FZM_DOMAIN"] = domain.str();
  spec.output = fzm::process::Output::kFile;
  spec.output_file = file.string();
  auto child = fzm::process::Child::spawn(spec);
  CliRun run;
  if (const auto status = child.wait_for(90s)) run.code = status->shell_code();
  std::ifstream in(file);
  run.out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  return run;
}

std::vector<std::string> navigator(std::vector<std::string> extra = {}) {
  auto argv = command_for("fzm-navigator");
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(FzmConform, TheProjectsNavigatorPasses) {
  std::vector<std::string> args{"navigator", "--only", "exit.", "--only", "heartbeat", "--"};
  for (auto& a : navigator()) args.push_back(a);
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("pass  exit.clock-end"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("pass  exit.sigterm"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("navigator: 3 of 3 clauses pass"), std::string::npos) << run.out;
}

// A navigator that waits 100 s for a step's missing half (the contract: 0.5 s)
// fails the clause that says so, and only that one is named.
TEST(FzmConform, ABrokenNavigatorFailsNamingTheClause) {
  std::vector<std::string> args{"navigator", "--only", "silence.half-step-stop", "--"};
  for (auto& a : navigator({"--input-deadline", "100"})) args.push_back(a);
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 1) << run.out;
  EXPECT_NE(run.out.find("FAIL  silence.half-step-stop"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("a state without its scan was not answered within 10 s"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("navigator: 0 of 1 clauses pass"), std::string::npos) << run.out;
}

// Every role a user may replace has clauses: `--list` prints them, exit 0
// (a role with none would be refused with exit 2).
TEST(FzmConform, EveryRoleHasItsClauses) {
  for (const char* role :
       {"navigator", "arm", "planner", "planner-topological", "planner-geometric", "simulator", "logger"}) {
    const CliRun run = fzm_conform({role, "--list"});
    EXPECT_EQ(run.code, 0) << role << ": " << run.out;
    EXPECT_NE(run.out.find("heartbeat"), std::string::npos)
        << role << " has no heartbeat clause: " << run.out;
  }
}

std::vector<std::string> arm_controller(std::vector<std::string> extra = {}) {
  auto argv = command_for("fzm-arm");
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(FzmConform, TheProjectsArmControllerPasses) {
  std::vector<std::string> args{"arm", "--only", "steps.answered-once", "--only", "exit.sigterm", "--"};
  for (auto& a : arm_controller()) args.push_back(a);
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("pass  steps.answered-once"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("pass  exit.sigterm"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("arm: 2 of 2 clauses pass"), std::string::npos) << run.out;
}

// An arm controller that waits 100 s before it reports a silent simulator
// (the contract: 1.5 s) fails the clause that says so, by name.
TEST(FzmConform, ABrokenArmControllerFailsNamingTheClause) {
  std::vector<std::string> args{"arm", "--only", "silence.peer-loss", "--"};
  for (auto& a : arm_controller({"--peer-timeout", "100"})) args.push_back(a);
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 1) << run.out;
  EXPECT_NE(run.out.find("FAIL  silence.peer-loss"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("no SAFETY_PEER_SILENT for subject arm/solo"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("arm: 0 of 1 clauses pass"), std::string::npos) << run.out;
}

TEST(FzmConform, UsageErrorsExit2) {
  EXPECT_EQ(fzm_conform({"navigator"}).code, 2);                                     // no program
  EXPECT_EQ(fzm_conform({"navigator", "--only", "nothing", "--", "true"}).code, 2);  // no clause
  EXPECT_NE(fzm_conform({"pilot", "--", "true"}).code, 0);                           // not a role
  const CliRun list = fzm_conform({"navigator", "--list"});
  EXPECT_EQ(list.code, 0);
  EXPECT_NE(list.out.find("lockstep.resend"), std::string::npos) << list.out;
}

// The planner's geometric level passes its role's clauses (one of them, to
// keep it short); the same program told not to read door states
// (`--door-states off`, a real option) fails the clause about closed doors,
// by name, and only that one.
TEST(FzmConform, TheGeometricPlannerPassesAndABrokenOneFailsNamingTheClause) {
  std::vector<std::string> args{"planner-geometric", "--only", "plan.followed", "--"};
  for (auto& a : command_for("fzm-planner", {"--level", "geometric"})) args.push_back(a);
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("pass  plan.followed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("planner-geometric: 1 of 1 clauses pass"), std::string::npos) << run.out;

  std::vector<std::string> broken{"planner-geometric", "--only", "door.closed-blocks", "--"};
  for (auto& a : command_for("fzm-planner", {"--level", "geometric", "--door-states", "off"}))
    broken.push_back(a);
  const CliRun bad = fzm_conform(broken);
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_NE(bad.out.find("FAIL  door.closed-blocks"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("no STEP_BLOCKED within 5 s"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("planner-geometric: 0 of 1 clauses pass"), std::string::npos) << bad.out;
}

}  // namespace

// The simulator's kit as a user runs it: fzm-sim passes a short clause; with
// --participants none (a real option: await no participant's StepAck) it
// fails `barrier.ack`, named, and only that clause.
TEST(FzmConform, TheSimulatorPassesAndABrokenOneFailsNamingTheClause) {
  const auto sim = command_for("fzm-sim");
  std::vector<std::string> args{"simulator", "--only", "barrier.ack", "--"};
  args.insert(args.end(), sim.begin(), sim.end());
  const CliRun run = fzm_conform(args);
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("pass  barrier.ack"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("simulator: 1 of 1 clauses pass"), std::string::npos) << run.out;

  args.insert(args.end(), {"--participants", "none"});
  const CliRun broken = fzm_conform(args);
  EXPECT_EQ(broken.code, 1) << broken.out;
  EXPECT_NE(broken.out.find("FAIL  barrier.ack"), std::string::npos) << broken.out;
  EXPECT_NE(broken.out.find("its StepAck from the awaited participant 'navigator' was not"),
            std::string::npos)
      << broken.out;
  EXPECT_NE(broken.out.find("simulator: 0 of 1 clauses pass"), std::string::npos) << broken.out;
}
