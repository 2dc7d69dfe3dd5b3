// SIGINT/SIGTERM only record the signal; the time loop polls it and exits 130/143.
#include <gtest/gtest.h>

#include <csignal>

#include "core/exit_codes.h"
#include "core/signals.h"

using namespace airgrain;

TEST(Signals, HandlersRecordTheSignalUntilCleared) {
  clear_interrupt();
  install_interrupt_handlers();
  EXPECT_EQ(pending_interrupt(), 0);
  ASSERT_EQ(std::raise(SIGTERM), 0); // with the handler installed the process keeps running
  EXPECT_EQ(pending_interrupt(), SIGTERM);
  clear_interrupt();
  EXPECT_EQ(pending_interrupt(), 0);
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(pending_interrupt(), SIGINT);
  clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

TEST(Signals, ExitCodes) {
  EXPECT_EQ(exit_code_for_signal(SIGINT), 130);
  EXPECT_EQ(exit_code_for_signal(SIGTERM), 143);
  EXPECT_EQ(exit_interrupted_sigint, 128 + SIGINT) << "the shell convention 128 + signal";
  EXPECT_EQ(exit_interrupted_sigterm, 128 + SIGTERM);
  EXPECT_EQ(exit_bad_input, 2);
  EXPECT_EQ(exit_numerical_instability, 3);
}
