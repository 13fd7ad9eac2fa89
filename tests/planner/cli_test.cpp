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

// `fzm plan` on the shipped map gives the chapter's four plans (§5.3), one
// step a line in its verbs, and with --prose in its words.
TEST(PlannerCli, PrintsTheChaptersFourPlans) {
  const CommandRun e2 = run({kOfficeMap, "R1/start_r1", "C1/c1_goal", {}, false});
  EXPECT_EQ(e2.code, 0) << e2.err;
  EXPECT_EQ(e2.out,
            "traverse-room R1\nget-close-to D1\ncross D1\nreverse-junction J1\nfollow-corridor C1\n"
            "get-close-to c1_goal\n");
  const CommandRun e3 = run({kOfficeMap, "start_r1", "R4/bookcase", {}, false});
  EXPECT_EQ(e3.code, 0) << e3.err;
  EXPECT_EQ(e3.out,
            "traverse-room R1\nget-close-to D1\ncross D1\ntraverse-corridor C2\nget-close-to D7\ncross D7\n"
            "traverse-room R4\nget-close-to bookcase\n");
  PlanCommandOptions prose{kOfficeMap, "start_r1", "R4/bookcase", {}, false};
  prose.prose = true;
  const CommandRun e3p = run(prose);
  EXPECT_EQ(e3p.code, 0) << e3p.err;
  EXPECT_EQ(e3p.out,
            "first traverse room R1 up to door D1, get-close-to door D1, then cross it, then traverse corridor C2 up "
            "to door D7, then get-close-to door D7, then cross it, then traverse room R4, and finally get-close-to "
            "the bookcase.\n");
}

TEST(PlannerCli, ProseFlagThroughTheSubcommand) {
  CLI::App app{"test", "fzm"};
  app::CliContext context;
  planner::add_planner_commands(app, context);
  std::vector<std::string> args{"--prose", "R2/desk", "--to", "start_c1", "--from", kOfficeMap, "--map", "plan"};
  testing::internal::CaptureStdout();
  app.parse(args);  // CLI11 takes a reversed vector
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(context.exit_code, 0);
  EXPECT_EQ(out,
            "first follow corridor C1 up to junction J1, then traverse junction J1, then follow corridor C2 up to "
            "door D4, get-close-to door D4, then cross it, then traverse room R2, and finally get-close-to the "
            "desk.\n");
  CLI::App both{"test", "fzm"};
  planner::add_planner_commands(both, context);
  std::vector<std::string> with_details{"--details", "--prose", "desk", "--to", "start_c1",
                                        "--from",    kOfficeMap, "--map", "plan"};
  EXPECT_THROW(both.parse(with_details), CLI::ExcludesError);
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
