// `fzm run --repeat / --check-expected / --write-expected` without DDS: the
// tally of hashes, the verdict (exit status), the output lines, and the
// expected files (services/cli/run: repeat.hpp, expected.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fzm/cli/expected.hpp"
#include "fzm/cli/repeat.hpp"

namespace fzm::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

RunLine run(int index, const std::string& hash, std::uint64_t steps, int status = 0,
            const std::string& end = "goals_met") {
  RunLine r;
  r.index = index;
  r.status = status;
  r.summary = true;
  r.end_reason = end;
  r.steps = steps;
  r.state_hash = hash;
  r.wall_time_s = 1.25;
  return r;
}

const std::string kA = "0123456789abcdef";
const std::string kB = "fedcba9876543210";

Expected expected(const std::string& hash = kA, std::uint64_t steps = 1236,
                  const std::string& end = "goals_met") {
  Expected e;
  e.scenario = "office_exp3";
  e.end_reason = end;
  e.steps = steps;
  e.state_hash = hash;
  e.runs = 5;
  e.refresh = refresh_command("scenarios/office/exp3.yaml", 5);
  return e;
}

TEST(Repeat, TallyCountsHashesInOrderOfFirstAppearance) {
  const auto t = tally({run(1, kB, 1300), run(2, kA, 1236), run(3, kB, 1290), run(4, kB, 1300)});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].state_hash, kB);
  EXPECT_EQ(t[0].runs, 3);
  EXPECT_EQ(t[0].steps, (std::vector<std::uint64_t>{1290, 1300}));
  EXPECT_EQ(t[1].state_hash, kA);
  EXPECT_EQ(t[1].runs, 1);
}

TEST(Repeat, ARunWithoutASummaryIsNotCounted) {
  RunLine failed;
  failed.index = 2;
  failed.status = 1;
  EXPECT_EQ(tally({run(1, kA, 10), failed}).size(), 1u);
  const auto v = verdict({run(1, kA, 10), failed}, 5, std::nullopt);
  EXPECT_EQ(v.status, 1);
  EXPECT_THAT(v.message, HasSubstr("run 2 of 5 gave no summary"));
}

TEST(Repeat, AllEqualIsSuccess) {
  EXPECT_EQ(verdict({run(1, kA, 10), run(2, kA, 10), run(3, kA, 10)}, 3, std::nullopt).status, 0);
}

TEST(Repeat, DifferentHashesHaveTheirOwnStatus) {
  const auto v = verdict({run(1, kA, 10), run(2, kB, 10)}, 2, std::nullopt);
  EXPECT_EQ(v.status, kExitHashesDiffer);
  EXPECT_THAT(v.message, HasSubstr("2 distinct state hashes in 2 runs"));
  // Even when every run also failed on its own: the difference is the news.
  EXPECT_EQ(
      verdict({run(1, kA, 10, 3, "step_limit"), run(2, kB, 10, 3, "step_limit")}, 2, std::nullopt).status,
      kExitHashesDiffer);
  // The distinct statuses are distinct from fzm-sim's 0-7, 1 and 2.
  EXPECT_GT(kExitHashesDiffer, 7);
  EXPECT_NE(kExitHashesDiffer, kExitExpectedMismatch);
  EXPECT_NE(kExitExpectedMismatch, kExitExpectedUnreadable);
}

TEST(Repeat, EqualRunsThatFailGiveTheSingleRunsStatus) {
  const auto v =
      verdict({run(1, kA, 16000, 3, "step_limit"), run(2, kA, 16000, 3, "step_limit")}, 2, std::nullopt);
  EXPECT_EQ(v.status, 3);
  EXPECT_THAT(v.message, HasSubstr("step_limit"));
}

TEST(Repeat, ACutShortRepetitionFails) {
  // Two runs of five, the second interrupted: its hash, that of its 4
  // steps, is not counted; the repetition is not done.
  const auto v = verdict({run(1, kA, 10), run(2, kB, 4, 5, "interrupted")}, 5, std::nullopt);
  EXPECT_EQ(v.status, 5);
  EXPECT_THAT(v.message, HasSubstr("stopped after run 2 of 5 (interrupted)"));
  EXPECT_EQ(tally({run(1, kA, 10), run(2, kB, 4, 5, "interrupted")}).size(), 1u);
  // Runs that disagreed before the interruption still say so.
  EXPECT_EQ(
      verdict({run(1, kA, 10), run(2, kB, 10), run(3, kB, 4, 5, "interrupted")}, 5, std::nullopt).status,
      kExitHashesDiffer);
  const auto w = verdict({run(1, kA, 4, 5, "interrupted")}, 5, std::nullopt);
  EXPECT_EQ(w.status, 5);
  EXPECT_THAT(w.message, HasSubstr("stopped after run 1 of 5"));
}

TEST(Repeat, OnlyRunsThatAgreeAreRecorded) {
  EXPECT_TRUE(runs_agree({run(1, kA, 10), run(2, kA, 10)}, 2));
  EXPECT_TRUE(runs_agree({run(1, kA, 16000, 3, "step_limit")}, 1));  // what they agree on, whatever it is
  EXPECT_FALSE(runs_agree({run(1, kA, 10), run(2, kB, 10)}, 2));
  EXPECT_FALSE(runs_agree({run(1, kA, 10)}, 2));  // cut short
  RunLine failed;
  failed.index = 2;
  failed.status = 1;
  EXPECT_FALSE(runs_agree({run(1, kA, 10), failed}, 2));
  EXPECT_FALSE(runs_agree({}, 1));
}

TEST(Repeat, TheExpectedResultDecides) {
  EXPECT_EQ(verdict({run(1, kA, 1236), run(2, kA, 1236)}, 2, expected()).status, 0);
  EXPECT_EQ(verdict({run(1, kB, 1236), run(2, kB, 1236)}, 2, expected()).status, kExitExpectedMismatch);
  EXPECT_EQ(verdict({run(1, kA, 1237)}, 1, expected()).status, kExitExpectedMismatch);
  // A scenario meant to reach its step limit passes when it does, as recorded.
  EXPECT_EQ(verdict({run(1, kA, 16000, 3, "step_limit")}, 1, expected(kA, 16000, "step_limit")).status, 0);
  // Hashes that differ among themselves are that, not a mismatch.
  EXPECT_EQ(verdict({run(1, kA, 1236), run(2, kB, 1236)}, 2, expected()).status, kExitHashesDiffer);
}

TEST(Repeat, RunLinesAndTally) {
  EXPECT_EQ(format_run_line(run(2, kA, 1236), 5),
            "run   2/5  goals_met            1236 steps  hash 0123456789abcdef  1.25 s");
  RunLine failed;
  failed.index = 3;
  failed.status = 1;
  failed.wall_time_s = 0.5;
  EXPECT_EQ(format_run_line(failed, 5), "run   3/5  no summary (status 1)  0.50 s");
  EXPECT_EQ(format_tally(tally({run(1, kA, 1236), run(2, kA, 1236)}), 2),
            "1 distinct hash: 0123456789abcdef (2 of 2 runs, 1236 steps)\n");
  EXPECT_EQ(format_tally(tally({run(1, kA, 1236), run(2, kB, 1290), run(3, kB, 1300)}), 3),
            "2 distinct hashes in 3 runs:\n"
            "  0123456789abcdef  1 run,  1236 steps\n"
            "  fedcba9876543210  2 runs, 1290, 1300 steps\n");
}

TEST(Repeat, JsonHoldsEveryRunAndTheTally) {
  const auto j = repeat_json("office_exp3", 2, {run(1, kA, 1236), run(2, kB, 1290)},
                             {kExitHashesDiffer, "2 distinct"}, std::string("x.expected.json"));
  EXPECT_THAT(j, HasSubstr("\"repeat\":2"));
  EXPECT_THAT(j, HasSubstr("{\"run\":1,\"exit_status\":0,\"summary\":true,\"end_reason\":\"goals_met\","
                           "\"steps\":1236,\"state_hash\":\"0123456789abcdef\",\"wall_time_s\":1.25"));
  EXPECT_THAT(
      j, HasSubstr("\"distinct_hashes\":[{\"state_hash\":\"0123456789abcdef\",\"runs\":1,"
                   "\"steps\":[1236]},{\"state_hash\":\"fedcba9876543210\",\"runs\":1,\"steps\":[1290]}]"));
  EXPECT_THAT(j, HasSubstr("\"expected_file\":\"x.expected.json\",\"exit_status\":9"));
}

// ------------------------------------------------------------ expected files

TEST(Expected, IsTheScenariosSibling) {
  EXPECT_EQ(expected_file_for("scenarios/office/exp3.yaml"), fs::path("scenarios/office/exp3.expected.json"));
  EXPECT_EQ(expected_file_for("/a/b/two_robots.yaml"), fs::path("/a/b/two_robots.expected.json"));
}

TEST(Expected, IsNamedFromTheScenariosFolder) {
  EXPECT_EQ(scenario_display_path("/work/x/scenarios/office/exp3.yaml"), "scenarios/office/exp3.yaml");
  EXPECT_EQ(scenario_display_path("scenarios/arm/../arm/adept_a.yaml"), "scenarios/arm/adept_a.yaml");
  EXPECT_EQ(scenario_display_path("/tmp/t/hall.yaml"), "/tmp/t/hall.yaml");
  EXPECT_EQ(refresh_command("scenarios/office/exp3.yaml", 5),
            "fzm run scenarios/office/exp3.yaml --repeat 5 --write-expected");
  EXPECT_EQ(refresh_command("s.yaml", 1), "fzm run s.yaml --write-expected");
}

TEST(Expected, RoundTripsThroughItsJson) {
  const auto text = expected_to_json(expected());
  EXPECT_EQ(text,
            "{\n"
            "  \"format\": \"fzm-run-expected/1\",\n"
            "  \"scenario\": \"office_exp3\",\n"
            "  \"end_reason\": \"goals_met\",\n"
            "  \"steps\": 1236,\n"
            "  \"state_hash\": \"0123456789abcdef\",\n"
            "  \"runs\": 5,\n"
            "  \"refresh\": \"fzm run scenarios/office/exp3.yaml --repeat 5 --write-expected\"\n"
            "}\n");
  const auto back = expected_from_json(text, "f.json");
  EXPECT_EQ(back.scenario, "office_exp3");
  EXPECT_EQ(back.end_reason, "goals_met");
  EXPECT_EQ(back.steps, 1236u);
  EXPECT_EQ(back.state_hash, kA);
  EXPECT_EQ(back.runs, 5);
  EXPECT_EQ(back.refresh, expected().refresh);
}

void expect_refused(const std::string& text, const std::string& why) {
  try {
    expected_from_json(text, "dir/x.expected.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ExpectedError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dir/x.expected.json: "));
    EXPECT_THAT(e.what(), HasSubstr(why));
  }
}

TEST(Expected, RefusesWhatItDoesNotKnow) {
  const std::string ok = "\"end_reason\": \"goals_met\", \"steps\": 3, \"state_hash\": \"0123456789abcdef\"";
  expect_refused("{" + ok + "}", "missing field 'format'");
  expect_refused("{\"format\": \"fzm-run-expected/2\", " + ok + "}", "format 'fzm-run-expected/2'");
  expect_refused("{\"format\": \"fzm-run-expected/1\", " + ok + ", \"hash\": 1}", "unknown field 'hash'");
  expect_refused("{\"format\": \"fzm-run-expected/1\", \"end_reason\": \"goals_met\", \"steps\": 3}",
                 "missing field 'state_hash'");
  expect_refused(
      "{\"format\": \"fzm-run-expected/1\", \"end_reason\": \"goals_met\", \"steps\": \"many\", "
      "\"state_hash\": \"0123456789abcdef\"}",
      "ill-typed");
  expect_refused(
      "{\"format\": \"fzm-run-expected/1\", \"end_reason\": \"goals_met\", \"steps\": 3, "
      "\"state_hash\": \"0123\"}",
      "not 16 lower-case hex digits");
  expect_refused("[1, 2]", "not a JSON object");
  expect_refused("{\"format\": ", "not JSON");
  EXPECT_NO_THROW(expected_from_json("{\"format\": \"fzm-run-expected/1\", " + ok + "}", "f"));
}

TEST(Expected, AMissingFileIsAnErrorNamingIt) {
  try {
    read_expected_file("/nonexistent/exp9.expected.json");
    FAIL();
  } catch (const ExpectedError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/exp9.expected.json: cannot open"));
    const auto m = unreadable_message(e.what(), refresh_command("scenarios/office/exp9.yaml", 5));
    EXPECT_THAT(m, HasSubstr("/nonexistent/exp9.expected.json"));
    EXPECT_THAT(m, HasSubstr("fzm run scenarios/office/exp9.yaml --repeat 5 --write-expected"));
  }
}

TEST(Expected, WritesAndReadsAFile) {
  const fs::path file = fs::temp_directory_path() / ("fzm-expected-" + std::to_string(::getpid()) + ".json");
  write_expected_file(file, expected(kB, 7));
  const auto back = read_expected_file(file);
  EXPECT_EQ(back.state_hash, kB);
  EXPECT_EQ(back.steps, 7u);
  fs::remove(file);
}

TEST(Expected, ComparesEndStepsAndHash) {
  EXPECT_TRUE(compare(expected(), "goals_met", 1236, kA).empty());
  const auto d = compare(expected(), "step_limit", 16000, kB);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].field, "end_reason");
  EXPECT_EQ(d[0].recorded, "goals_met");
  EXPECT_EQ(d[0].observed, "step_limit");
  EXPECT_EQ(d[1].field, "steps");
  EXPECT_EQ(d[1].recorded, "1236");
  EXPECT_EQ(d[1].observed, "16000");
  EXPECT_EQ(d[2].field, "state_hash");
  EXPECT_EQ(compare(expected(), "goals_met", 1236, kB).size(), 1u);
}

TEST(Expected, AMismatchSaysWhereWhatAndHowToRefresh) {
  const auto m = mismatch_message("scenarios/office/exp3.expected.json", 2, 5,
                                  compare(expected(), "goals_met", 1240, kB), expected().refresh);
  EXPECT_EQ(m,
            "scenarios/office/exp3.expected.json: run 2 of 5 differs from the recorded result:\n"
            "  steps       recorded 1236              observed 1240\n"
            "  state_hash  recorded 0123456789abcdef  observed fedcba9876543210\n"
            "If this change is intended, refresh it with:\n"
            "  fzm run scenarios/office/exp3.yaml --repeat 5 --write-expected\n");
}

}  // namespace
}  // namespace fzm::cli
