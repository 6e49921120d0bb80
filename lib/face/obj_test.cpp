#include "face/obj.h"

#include <gtest/gtest.h>

#include <string>

#include "core/diagnostics.h"

namespace faceanim::face {
namespace {

TEST(Obj, ReportsEachKindOfErrorAtMostTwentyTimesAndCountsTheRest) {
  std::string text = "o skin\nusemtl skin\n";
  for (int k = 0; k < 25; ++k) text += "curv " + std::to_string(k) + "\n";
  for (int k = 0; k < 3; ++k) text += "v 1 2\n";
  core::Diagnostics diags;
  parseObj(text, "face.obj", diags);
  EXPECT_EQ(diags.errorCount(), 28);
  int unknown = 0;
  int coordinates = 0;
  int more = 0;
  for (const core::Diagnostic& d : diags.all()) {
    if (d.kind == "obj-unknown-statement") ++unknown;
    if (d.kind == "obj-vertex-coordinates") ++coordinates;
    more += d.moreLikeThis;
  }
  EXPECT_EQ(unknown, core::kMaxDiagnosticsPerKind);
  EXPECT_EQ(coordinates, 3);
  EXPECT_EQ(more, 25 - core::kMaxDiagnosticsPerKind);
  const core::Diagnostic& first = diags.all().front();
  EXPECT_EQ(core::format(first).substr(0, 48), "face.obj:3:1: error: unknown OBJ statement 'curv");
}

TEST(Obj, LocatesErrorsOnLinesEndingInCarriageReturns) {
  core::Diagnostics diags;
  parseObj("o skin\r\nusemtl skin\r\nv 1 2 x\r\n", "face.obj", diags);
  ASSERT_EQ(diags.errorCount(), 1);
  const std::string out = core::format(diags.all().front());
  EXPECT_EQ(out.substr(0, 51), "face.obj:3:7: error: 'x' is not a number\n  v 1 2 x\n");
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

}  // namespace
}  // namespace faceanim::face
