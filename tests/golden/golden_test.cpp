// Golden images: small frames compared with references in tests/golden/ by
// matchesReference (golden_compare.h: OpenImageIO's testsuite thresholds). On failure
// a diff image and the new frame are written next to the test binary. Regenerate the
// references on purpose with scripts/update-goldens.

#include <gtest/gtest.h>

#include <filesystem>
#include <ostream>

#include "core/paths.h"
#include "output/image_writer.h"
#include "tests/golden/golden_compare.h"
#include "tests/golden/golden_scenes.h"

namespace faceanim::golden {

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

namespace {

namespace fs = std::filesystem;

class Golden : public testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReference) {
  const GoldenCase& c = GetParam();
  const fs::path reference = core::sourceDir() / "tests" / "golden" / (c.name + ".png");
  const fs::path outDir = fs::path(FACEANIM_GOLDEN_OUT_DIR);
  fs::create_directories(outDir);
  const fs::path actual = outDir / (c.name + ".png");
  output::WriteOptions options;
  options.alpha = c.transparent;
  output::writeImage(actual, renderCase(c), options);
  EXPECT_TRUE(matchesReference(actual, reference, outDir / (c.name + "_diff.png")));
}

INSTANTIATE_TEST_SUITE_P(Frames, Golden, testing::ValuesIn(goldenCases()),
                         [](const testing::TestParamInfo<GoldenCase>& i) { return i.param.name; });

}  // namespace
}  // namespace faceanim::golden
