#include "core/diagnostics.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace faceanim::core {
namespace {

TEST(Diagnostics, FormatsCompilerStyleWithCaret) {
  Diagnostic d{Severity::Error, {"input.txt", 3, 4}, "unknown expression \"SMLE\"",
               "\\b{SMLE 2} merhaba", 4};
  EXPECT_EQ(format(d),
            "input.txt:3:4: error: unknown expression \"SMLE\"\n"
            "  \\b{SMLE 2} merhaba\n"
            "     ^~~~\n");
}

TEST(Diagnostics, CaretCountsCodePointsNotBytes) {
  Diagnostic d{Severity::Warning, {"t.txt", 1, 4}, "w", "çöq", 1};
  EXPECT_EQ(format(d), "t.txt:1:4: warning: w\n  çöq\n     ^\n");
}

TEST(Diagnostics, CountsErrorsAndWarnings) {
  Diagnostics ds;
  ds.warning({"a", 1, 1}, "w");
  ds.error({"a", 2, 1}, "e1");
  ds.error({"a", 3, 1}, "e2");
  EXPECT_EQ(ds.errorCount(), 2);
  EXPECT_EQ(ds.warningCount(), 1);
  InputError err(ds);
  EXPECT_STREQ(err.what(), "a:2:1: error: e1 (and 1 more errors)");
  EXPECT_EQ(err.exitCode(), ExitCode::kInvalidInput);
}

TEST(SourceLoc, PrintsWhatIsKnown) {
  EXPECT_EQ((SourceLoc{"f", 0, 0}).str(), "f");
  EXPECT_EQ((SourceLoc{"f", 2, 0}).str(), "f:2");
  EXPECT_EQ((SourceLoc{"f", 2, 7}).str(), "f:2:7");
}

}  // namespace
}  // namespace faceanim::core
