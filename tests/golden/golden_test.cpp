// Golden images: small frames compared with references in tests/golden/ at the
// thresholds of OpenImageIO's own testsuite (testsuite/runtest.py: fail threshold 0.004,
// 0.02 % of pixels may exceed it, hard fail 0.012). On failure a diff image and the new
// frame are written next to the test binary. Regenerate the references on purpose with
// scripts/update-goldens.

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <ostream>

#include "core/paths.h"
#include "output/image_writer.h"
#include "tests/golden/golden_scenes.h"

namespace faceanim::golden {

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }

namespace {

namespace fs = std::filesystem;

constexpr float kFailThreshold = 0.004f;
constexpr double kFailPercent = 0.02;
constexpr float kHardFail = 0.012f;

class Golden : public testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReference) {
  const GoldenCase& c = GetParam();
  const fs::path reference = core::sourceDir() / "tests" / "golden" / (c.name + ".png");
  ASSERT_TRUE(fs::exists(reference)) << reference << " is missing: run scripts/update-goldens";

  const fs::path outDir = fs::path(FACEANIM_GOLDEN_OUT_DIR);
  fs::create_directories(outDir);
  const fs::path actual = outDir / (c.name + ".png");
  output::WriteOptions options;
  options.alpha = c.transparent;
  output::writeImage(actual, renderCase(c), options);

  OIIO::ImageBuf a(actual.string());
  OIIO::ImageBuf b(reference.string());
  ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << a.geterror();
  ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << b.geterror();
  ASSERT_EQ(a.spec().width, b.spec().width);
  ASSERT_EQ(a.spec().height, b.spec().height);
  ASSERT_EQ(a.spec().nchannels, b.spec().nchannels);

  const OIIO::ImageBufAlgo::CompareResults r =
      OIIO::ImageBufAlgo::compare(a, b, kFailThreshold, kFailThreshold);
  // r.error is not checked: OIIO 2.4 sets it whenever a pixel exceeds failthresh,
  // which the percentage rule below allows for. Real errors (sizes, channels) are
  // caught above.
  const double pixels = static_cast<double>(a.spec().width) * a.spec().height;
  const double failPercent = 100.0 * static_cast<double>(r.nfail) / pixels;
  const bool ok = failPercent <= kFailPercent && r.maxerror <= static_cast<double>(kHardFail);
  if (!ok) {
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
    diff = OIIO::ImageBufAlgo::mul(diff, 8.0f);
    const fs::path diffPath = outDir / (c.name + "_diff.png");
    diff.write(diffPath.string());
    ADD_FAILURE() << c.name << ": " << r.nfail << " pixels (" << failPercent
                  << " %) differ by more than " << kFailThreshold << ", max error " << r.maxerror
                  << " at (" << r.maxx << ", " << r.maxy << ")\n  new frame: " << actual
                  << "\n  diff ×8:   " << diffPath
                  << "\n  if the change is intended, run scripts/update-goldens";
  }
}

INSTANTIATE_TEST_SUITE_P(Frames, Golden, testing::ValuesIn(goldenCases()),
                         [](const testing::TestParamInfo<GoldenCase>& i) { return i.param.name; });

}  // namespace
}  // namespace faceanim::golden
