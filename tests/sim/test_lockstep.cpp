// Unit tests of the lockstep barrier (fzm/sim/lockstep.hpp), without DDS and
// without a real clock: the tests pass the time in. fzm-sim's node drives the
// same class (tests/sim/test_sim_node.cpp checks it end to end over DDS).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "fzm/sim/lockstep.hpp"

namespace fzm::sim {
namespace {

using namespace std::chrono_literals;
using Next = Lockstep::Next;
using Answer = Lockstep::Answer;

const Lockstep::TimePoint kT0 = Lockstep::TimePoint{} + 1000s;

Lockstep::Config two_robots_one_arm() {
  Lockstep::Config c;
  c.robots = {"r1", "r2"};
  c.arms = {"a1"};
  c.step_timeout_s = 2.0;
  c.resend_interval_s = 0.25;
  c.max_consecutive_timeouts = 3;
  return c;
}

void answer_all(Lockstep& b, std::uint64_t step) {
  b.answer(Lockstep::robot("r1"), step);
  b.answer(Lockstep::robot("r2"), step);
  b.answer(Lockstep::arm("a1"), step);
}

// Captures what the barrier logs (it logs through spdlog's default logger).
class LogCapture {
 public:
  LogCapture() : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text_);
    sink->set_pattern("%l %v");
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("capture", sink));
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::ostringstream text_;
};

TEST(Lockstep, AdvancesWhenEveryParticipantHasAnsweredTheStep) {
  Lockstep b(two_robots_one_arm());
  b.begin(0, kT0);
  EXPECT_EQ(b.poll(kT0), Next::kWait);
  EXPECT_EQ(b.answer(Lockstep::robot("r1"), 0), Answer::kCurrent);
  EXPECT_EQ(b.answer(Lockstep::arm("a1"), 0), Answer::kCurrent);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.missing(), std::vector<std::string>{"robot/r2"});
  EXPECT_EQ(b.poll(kT0 + 10ms), Next::kWait);
  EXPECT_EQ(b.answer(Lockstep::robot("r2"), 0), Answer::kCurrent);
  EXPECT_TRUE(b.complete());
  EXPECT_TRUE(b.missing().empty());
  EXPECT_EQ(b.poll(kT0 + 20ms), Next::kAdvance);
  EXPECT_EQ(b.timeouts(), 0u);
}

TEST(Lockstep, NoParticipantsAdvancesAtOnce) {
  Lockstep b(Lockstep::Config{});
  b.begin(7, kT0);
  EXPECT_EQ(b.poll(kT0), Next::kAdvance);
}

TEST(Lockstep, AnswersThatArriveBeforeTheWaitBeginsCount) {
  // The node publishes step k, then begins waiting: a fast controller's
  // answer may already be in.
  Lockstep b(two_robots_one_arm());
  answer_all(b, 0);
  b.begin(0, kT0);
  EXPECT_EQ(b.poll(kT0), Next::kAdvance);
}

TEST(Lockstep, AnEarlierStepsAnswerDoesNotCount) {
  Lockstep b(two_robots_one_arm());
  b.begin(0, kT0);
  answer_all(b, 0);
  EXPECT_EQ(b.poll(kT0), Next::kAdvance);
  b.begin(1, kT0 + 50ms);
  // The answers to step 0 are still the latest: step 1 waits for all three.
  EXPECT_EQ(b.poll(kT0 + 50ms), Next::kWait);
  EXPECT_EQ(b.missing().size(), 3u);
  // A late duplicate of step 0 (a controller answering a resend) is noted as such.
  EXPECT_EQ(b.answer(Lockstep::robot("r1"), 0), Answer::kEarlier);
  EXPECT_EQ(b.poll(kT0 + 60ms), Next::kWait);
  answer_all(b, 1);
  EXPECT_EQ(b.poll(kT0 + 70ms), Next::kAdvance);
}

TEST(Lockstep, ADuplicateAnswerToTheCurrentStepIsHarmless) {
  Lockstep b(two_robots_one_arm());
  b.begin(4, kT0);
  EXPECT_EQ(b.answer(Lockstep::robot("r1"), 4), Answer::kCurrent);
  EXPECT_EQ(b.answer(Lockstep::robot("r1"), 4), Answer::kCurrent);
  EXPECT_EQ(b.poll(kT0), Next::kWait);
  EXPECT_EQ(b.missing(), (std::vector<std::string>{"robot/r2", "arm/a1"}));
  b.answer(Lockstep::robot("r2"), 4);
  b.answer(Lockstep::arm("a1"), 4);
  EXPECT_EQ(b.poll(kT0), Next::kAdvance);
}

TEST(Lockstep, TheLatestAnswerCounts) {
  // The node keeps each controller's latest command only; an answer to an
  // earlier step arriving after the current one replaces it, and the
  // barrier agrees with what would be applied.
  Lockstep b(two_robots_one_arm());
  b.begin(5, kT0);
  answer_all(b, 5);
  EXPECT_EQ(b.answer(Lockstep::robot("r2"), 4), Answer::kEarlier);
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.missing(), std::vector<std::string>{"robot/r2"});
  EXPECT_FALSE(b.applies(Lockstep::robot("r2"), 4));
}

TEST(Lockstep, AnAnswerToAStepNotPublishedYetDoesNotCount) {
  Lockstep b(two_robots_one_arm());
  b.begin(2, kT0);
  EXPECT_EQ(b.answer(Lockstep::robot("r1"), 3), Answer::kLater);
  b.answer(Lockstep::robot("r2"), 2);
  b.answer(Lockstep::arm("a1"), 2);
  EXPECT_EQ(b.missing(), std::vector<std::string>{"robot/r1"});
  EXPECT_EQ(b.poll(kT0), Next::kWait);
}

TEST(Lockstep, AStrangerIsIgnoredAndItsCommandsApply) {
  Lockstep b(two_robots_one_arm());
  b.begin(0, kT0);
  EXPECT_FALSE(b.awaited(Lockstep::robot("r9")));
  EXPECT_EQ(b.answer(Lockstep::robot("r9"), 0), Answer::kNotAwaited);
  // The arm's id is not a robot's.
  EXPECT_EQ(b.answer(Lockstep::robot("a1"), 0), Answer::kNotAwaited);
  EXPECT_EQ(b.missing().size(), 3u);
  // Not awaited: any step applies; awaited: only the current one.
  EXPECT_TRUE(b.applies(Lockstep::robot("r9"), 17));
  EXPECT_TRUE(b.applies(Lockstep::robot("r1"), 0));
  EXPECT_FALSE(b.applies(Lockstep::robot("r1"), 1));
}

TEST(Lockstep, ResendsEveryIntervalWhileWaiting) {
  Lockstep b(two_robots_one_arm());
  b.begin(3, kT0);
  EXPECT_EQ(b.wake_at(), kT0 + 250ms);
  EXPECT_EQ(b.poll(kT0 + 249ms), Next::kWait);
  EXPECT_EQ(b.poll(kT0 + 250ms), Next::kResend);
  // The next resend counts from when this one was due to be sent (now).
  EXPECT_EQ(b.wake_at(), kT0 + 500ms);
  EXPECT_EQ(b.poll(kT0 + 250ms), Next::kWait);
  EXPECT_EQ(b.poll(kT0 + 600ms), Next::kResend);
  EXPECT_EQ(b.wake_at(), kT0 + 850ms);
  answer_all(b, 3);
  EXPECT_EQ(b.poll(kT0 + 850ms), Next::kAdvance);
}

TEST(Lockstep, AMissingParticipantTimesOutAfterTheConfiguredTimeAndIsLogged) {
  LogCapture log;
  Lockstep b(two_robots_one_arm());
  b.begin(12, kT0);
  b.answer(Lockstep::robot("r1"), 12);
  // Resends come due before the timeout; the wake time never passes it.
  auto now = kT0;
  while (b.poll(now) != Next::kTimeout) {
    ASSERT_LE(b.wake_at(), kT0 + 2s);
    ASSERT_LT(now, kT0 + 2s) << "no timeout at the step timeout";
    now = b.wake_at();
  }
  EXPECT_EQ(now, kT0 + 2s);
  EXPECT_EQ(b.timeouts(), 1u);
  EXPECT_EQ(b.consecutive_timeouts(), 1);
  EXPECT_FALSE(b.give_up());
  EXPECT_EQ(log.text(),
            "warning step 12: lockstep timeout after 2 s waiting for robot/r2, arm/a1 (1 in a row)\n");
  // Polling again repeats the verdict without counting it twice.
  EXPECT_EQ(b.poll(now + 1s), Next::kTimeout);
  EXPECT_EQ(b.timeouts(), 1u);
}

TEST(Lockstep, NoTimeoutJustBeforeTheConfiguredTime) {
  Lockstep b(two_robots_one_arm());
  b.begin(0, kT0);
  EXPECT_NE(b.poll(kT0 + 1999ms), Next::kTimeout);
  EXPECT_EQ(b.poll(kT0 + 2000ms), Next::kTimeout);
}

TEST(Lockstep, AnAnswerAfterTheTimeoutDoesNotChangeTheVerdict) {
  Lockstep b(two_robots_one_arm());
  b.begin(0, kT0);
  ASSERT_EQ(b.poll(kT0 + 2s), Next::kTimeout);
  answer_all(b, 0);  // late: the step has gone on without them
  EXPECT_EQ(b.poll(kT0 + 2s), Next::kTimeout);
  // Their answers to step 0 do not count for step 1.
  b.begin(1, kT0 + 2s);
  EXPECT_EQ(b.poll(kT0 + 2s), Next::kWait);
}

TEST(Lockstep, GivesUpAfterTheMaximumOfConsecutiveTimeoutsAndACompleteStepResetsTheCount) {
  LogCapture log;
  Lockstep b(two_robots_one_arm());  // at most 3 in a row
  auto now = kT0;
  std::uint64_t step = 0;
  auto time_out = [&] {
    b.begin(step++, now);
    now += 2s;
    return b.poll(now);
  };
  ASSERT_EQ(time_out(), Next::kTimeout);
  ASSERT_EQ(time_out(), Next::kTimeout);
  EXPECT_EQ(b.consecutive_timeouts(), 2);
  EXPECT_FALSE(b.give_up());
  // A complete step in between: the count starts again.
  b.begin(step, now);
  answer_all(b, step++);
  ASSERT_EQ(b.poll(now), Next::kAdvance);
  EXPECT_EQ(b.consecutive_timeouts(), 0);
  ASSERT_EQ(time_out(), Next::kTimeout);
  ASSERT_EQ(time_out(), Next::kTimeout);
  EXPECT_FALSE(b.give_up());
  ASSERT_EQ(time_out(), Next::kTimeout);
  EXPECT_TRUE(b.give_up());
  EXPECT_EQ(b.timeouts(), 5u);
  EXPECT_NE(log.text().find(
                "step 5: lockstep timeout after 2 s waiting for robot/r1, robot/r2, arm/a1 (3 in a row)"),
            std::string::npos)
      << log.text();
}

TEST(Lockstep, FractionalTimeoutsAndIntervals) {
  Lockstep::Config c = two_robots_one_arm();
  c.step_timeout_s = 0.1;
  c.resend_interval_s = 0.04;
  Lockstep b(c);
  b.begin(0, kT0);
  EXPECT_EQ(b.wake_at(), kT0 + 40ms);
  EXPECT_EQ(b.poll(kT0 + 40ms), Next::kResend);
  EXPECT_EQ(b.poll(kT0 + 80ms), Next::kResend);
  EXPECT_EQ(b.wake_at(), kT0 + 100ms);  // the timeout comes before the third resend
  EXPECT_EQ(b.poll(kT0 + 100ms), Next::kTimeout);
}

// Real time: fzm-sim asks, as step k ends, whether every awaited controller
// answered k (or later) in time; acknowledgements of participants do not count.
TEST(Lockstep, ControllersAnsweredCountsOnlyRobotsAndArmsAndTheirLatestStep) {
  auto config = two_robots_one_arm();
  config.participants = {"planner"};
  Lockstep b(config);
  EXPECT_FALSE(b.controllers_answered(0));  // nobody has answered yet
  b.answer(Lockstep::robot("r1"), 0);
  b.answer(Lockstep::robot("r2"), 0);
  EXPECT_FALSE(b.controllers_answered(0));  // the arm has not
  b.answer(Lockstep::arm("a1"), 0);
  EXPECT_TRUE(b.controllers_answered(0));   // the planner has not acknowledged: not a controller
  EXPECT_FALSE(b.controllers_answered(1));  // late: step 1 not answered by its end
  answer_all(b, 2);                         // a later answer covers the earlier step
  EXPECT_TRUE(b.controllers_answered(1));
  EXPECT_TRUE(b.controllers_answered(2));
  b.answer(Lockstep::robot("r2"), 1);  // a late answer to an earlier step undoes it
  EXPECT_FALSE(b.controllers_answered(2));
  b.answer("someone-else", 5);  // not awaited: ignored
  EXPECT_FALSE(b.controllers_answered(2));
  // No controller awaited: every step is answered.
  EXPECT_TRUE(Lockstep(Lockstep::Config{}).controllers_answered(7));
}

}  // namespace
}  // namespace fzm::sim
