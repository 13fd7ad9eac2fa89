// fzm::app::PeerWatch without DDS: the silence timer fzm-navigator and
// fzm-arm use for fzm-sim (docs/navigator.md, "Peer loss").
#include "fzm/app/peer_watch.hpp"

#include <gtest/gtest.h>

namespace fzm::app {
namespace {

using namespace std::chrono_literals;
using Change = PeerWatch::Change;

TEST(PeerWatch, ReportsLossOnceThenGivesUpOnceThenResumes) {
  PeerWatch w(1500ms, 5s);
  const auto t0 = PeerWatch::Clock::time_point{} + 100s;
  EXPECT_EQ(w.poll(t0 + 10s), Change::kNone);  // never heard: nothing to lose yet
  EXPECT_EQ(w.heard(t0), Change::kNone);
  EXPECT_EQ(w.poll(t0 + 1499ms), Change::kNone);
  EXPECT_EQ(w.poll(t0 + 1500ms), Change::kLost);
  EXPECT_TRUE(w.lost());
  EXPECT_DOUBLE_EQ(w.silent_s(t0 + 1500ms), 1.5);
  EXPECT_EQ(w.poll(t0 + 2s), Change::kNone);  // once
  EXPECT_EQ(w.poll(t0 + 5s), Change::kGiveUp);
  EXPECT_EQ(w.poll(t0 + 6s), Change::kNone);  // once
  EXPECT_EQ(w.heard(t0 + 7s), Change::kBack);
  EXPECT_FALSE(w.lost());
  EXPECT_EQ(w.heard(t0 + 7100ms), Change::kNone);
  EXPECT_EQ(w.poll(t0 + 8s), Change::kNone);
  EXPECT_EQ(w.poll(t0 + 8600ms), Change::kLost);  // a second loss is reported again
}

TEST(PeerWatch, HeardInTimeIsNeverLost) {
  PeerWatch w(1s, 2s);
  auto t = PeerWatch::Clock::time_point{} + 10s;
  for (int i = 0; i < 100; ++i, t += 900ms) {
    EXPECT_EQ(w.heard(t), Change::kNone);
    EXPECT_EQ(w.poll(t + 899ms), Change::kNone);
  }
}

TEST(PeerWatch, GiveUpIsNeverBeforeTheReport) {
  PeerWatch w(3s, 1s);  // a give-up bound below the report bound is raised to it
  const auto t0 = PeerWatch::Clock::time_point{} + 10s;
  w.heard(t0);
  EXPECT_EQ(w.poll(t0 + 2s), Change::kNone);
  EXPECT_EQ(w.poll(t0 + 3s), Change::kLost);
  EXPECT_EQ(w.poll(t0 + 3s), Change::kGiveUp);
  EXPECT_DOUBLE_EQ(w.give_up_after_s(), 3.0);
}

}  // namespace
}  // namespace fzm::app
