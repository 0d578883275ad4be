#include <gtest/gtest.h>

#include "core/run_status.hpp"

namespace magnav {
namespace {

TEST(RunStatus, NamesRoundTripAndUnknownNamesAreRefused) {
  for (RunStatus s : {RunStatus::completed, RunStatus::track_lost, RunStatus::fell}) {
    EXPECT_EQ(run_status_from_name(run_status_name(s)), s);
  }
  EXPECT_STREQ(run_status_name(RunStatus::track_lost), "track_lost");
  EXPECT_FALSE(run_status_from_name("lost").has_value());
  EXPECT_FALSE(run_status_from_name("").has_value());
}

TEST(EndRule, LostIsBeyondTheThresholdOrFlaggedAndFallenIsBeyondTheLimit) {
  const EndRule rule;  // 40 mm, 0.5 s, 45 deg
  EXPECT_FALSE(line_lost_at(rule, false, 40.0)) << "at the threshold the sensor still reaches the line";
  EXPECT_TRUE(line_lost_at(rule, false, -40.01));
  EXPECT_TRUE(line_lost_at(rule, true, 0.0));
  EXPECT_FALSE(line_lost_at(rule, false, std::nullopt)) << "no truth and no flag: nothing says it is lost";
  EXPECT_FALSE(fallen_at(rule, 45.0));
  EXPECT_TRUE(fallen_at(rule, -45.5));
}

TEST(LineLossDetector, ALossEndsTheRunOnlyOnceItHasLastedWithoutABreak) {
  LineLossDetector d(0.5);
  std::size_t sample = 0;
  auto feed = [&](double t, bool lost) { return d.update(sample++, t, lost); };
  // Lost for 0.4 s, then back on the line: no loss.
  for (double t = 0.0; t < 0.45; t += 0.1) EXPECT_FALSE(feed(t, true)) << t;
  EXPECT_FALSE(feed(0.5, false));
  // Lost again from t = 1.2: confirmed 0.5 s later (1.7), not before; the onset is where it began.
  const std::size_t onset = sample + 1;
  EXPECT_FALSE(feed(0.9, false));
  EXPECT_FALSE(feed(1.2, true));
  EXPECT_FALSE(feed(1.45, true));
  EXPECT_FALSE(feed(1.69, true));
  EXPECT_TRUE(feed(1.7, true));
  EXPECT_EQ(d.onset_sample(), onset);
  EXPECT_DOUBLE_EQ(d.onset_at(), 1.2);
}

}  // namespace
}  // namespace magnav
