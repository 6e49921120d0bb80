#include "cli/interrupt.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

namespace faceanim::cli {
namespace {

TEST(InterruptGuard, FirstSignalSetsTheFlagAndTheRunGoesOn) {
  InterruptGuard guard;
  EXPECT_FALSE(InterruptGuard::requested());
  std::raise(SIGINT);  // delivered before raise returns: the handler has run
  EXPECT_TRUE(InterruptGuard::requested());
  EXPECT_EQ(InterruptGuard::signalNumber(), SIGINT);
}

TEST(InterruptGuard, SecondSignalExitsAtOnceWithTheInterruptedCode) {
  EXPECT_EXIT(
      {
        InterruptGuard guard;
        std::raise(SIGINT);
        if (!InterruptGuard::requested()) std::_Exit(1);
        std::raise(SIGINT);
        std::_Exit(0);  // not reached when the second signal ends the process
      },
      ::testing::ExitedWithCode(InterruptGuard::kExitCode), "interrupted again");
  EXPECT_EXIT(
      {
        InterruptGuard guard;
        std::raise(SIGTERM);
        std::raise(SIGINT);  // any mix of the two
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(InterruptGuard::kExitCode), "interrupted again");
}

TEST(InterruptGuard, TheOldHandlersComeBack) {
  EXPECT_EXIT(
      {
        std::signal(SIGINT, SIG_IGN);
        { InterruptGuard guard; }
        std::raise(SIGINT);  // ignored again
        std::raise(SIGINT);
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(InterruptGuard, RequestSetsTheFlagWithoutExiting) {
  InterruptGuard guard;
  InterruptGuard::request(SIGTERM);
  InterruptGuard::request(SIGTERM);
  EXPECT_TRUE(InterruptGuard::requested());
  EXPECT_EQ(InterruptGuard::signalNumber(), SIGTERM);
}

}  // namespace
}  // namespace faceanim::cli
