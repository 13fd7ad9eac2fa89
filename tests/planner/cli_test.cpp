#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <sstream>

#include "fzm/planner/cli.hpp"
#include "fzm/planner/plan_command.hpp"

namespace fzm::planner {
namespace {

using ::testing::HasSubstr;

const std::string kOfficeMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

struct CommandRun {
  int code;
  std::string out;
  std::string err;
};

CommandRun run(PlanCommandOptions options) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = run_plan_command(options, out, err);
  return {code, out.str(), err.str()};
}

TEST(PlannerCli, PrintsOneStepPerLine) {
  const CommandRun r = run({kOfficeMap, "start_c1", "R2/desk", {}, false});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "follow-corridor C1\ntraverse-junction J1\nfollow-corridor C2\nget-close-to D4\ncross D4\n"
            "traverse-room R2\nget-close-to desk\n");
  EXPECT_EQ(r.err, "");
}

TEST(PlannerCli, BlockedGatewayReplansAndDetailsShowCosts) {
  const CommandRun r = run({kOfficeMap, "start_r1", "R4/bookcase", {"D7"}, true});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("get-close-to D5\tin C2 to (8.00, 0.50, -90 deg) cost 0.00 m\n"));
  EXPECT_THAT(r.out, HasSubstr("\ntotal "));
}

TEST(PlannerCli, ErrorsGoToStderrWithExitCodes) {
  const CommandRun bad_map = run({"/nonexistent.yaml", "a", "b", {}, false});
  EXPECT_EQ(bad_map.code, 1);
  EXPECT_THAT(bad_map.err, HasSubstr("fzm plan: /nonexistent.yaml: cannot open"));
  const CommandRun no_route = run({kOfficeMap, "start_r1", "desk", {"D1"}, false});
  EXPECT_EQ(no_route.code, 2);
  EXPECT_EQ(no_route.out, "");
  EXPECT_THAT(no_route.err, HasSubstr("no route from start_r1"));
}

TEST(PlannerCli, SubcommandParsesItsOptions) {
  CLI::App app{"test", "fzm"};
  app::CliContext context;
  planner::add_planner_commands(app, context);
  std::vector<std::string> args{"D7",     "--block",  "R4/bookcase", "--to", "start_r1",
                                "--from", kOfficeMap, "--map",       "plan"};
  testing::internal::CaptureStdout();
  app.parse(args);  // CLI11 takes a reversed vector
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(context.exit_code, 0);
  EXPECT_THAT(out, HasSubstr("cross D6\n"));
  CLI::App missing{"test", "fzm"};
  planner::add_planner_commands(missing, context);
  std::vector<std::string> no_to{"x", "--from", kOfficeMap, "--map", "plan"};
  EXPECT_THROW(missing.parse(no_to), CLI::RequiredError);
}

}  // namespace
}  // namespace fzm::planner
