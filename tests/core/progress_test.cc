// format_duration and ProgressDisplay's quiet cases (stderr not a terminal, or --quiet).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/progress.h"

using namespace airgrain;

TEST(FormatDuration, SecondsMinutesHours) {
  EXPECT_EQ(format_duration(0), "0s");
  EXPECT_EQ(format_duration(1.4), "1s");
  EXPECT_EQ(format_duration(59), "59s");
  EXPECT_EQ(format_duration(60), "1m00s");
  EXPECT_EQ(format_duration(61.9), "1m01s");
  EXPECT_EQ(format_duration(3599), "59m59s");
  EXPECT_EQ(format_duration(3600), "1h00m");
  EXPECT_EQ(format_duration(7260), "2h01m");
  EXPECT_EQ(format_duration(100 * 3600 + 59 * 60 + 59), "100h59m");
}

TEST(FormatDuration, UnknownTimesAreDashes) {
  EXPECT_EQ(format_duration(-1), "--");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::quiet_NaN()), "--");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "--");
  EXPECT_EQ(format_duration(-std::numeric_limits<double>::infinity()), "--");
}

TEST(ProgressDisplay, QuietWhenDisabledOrNotATerminal) {
  ProgressDisplay off(false, 1000);
  EXPECT_FALSE(off.enabled());
  ProgressDisplay on(true, 1000, 10);
  EXPECT_EQ(on.enabled(), ProgressDisplay::stderr_is_terminal());
  testing::internal::CaptureStderr();
  for (int k = 10; k <= 1000; ++k) off.update(k, k * 1e-6, 100);
  off.finish();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}
