// The golden comparison on made-up images, against the thresholds it promises.

#include "tests/golden/golden_compare.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace faceanim::golden {
namespace {

namespace fs = std::filesystem;

class GoldenCompare : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / (std::string("faceanim_golden_compare_") +
                                        testing::UnitTest::GetInstance()->current_test_info()->name() +
                                        "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A 100×100 grey float image with `changed` pixels raised by `delta`.
  fs::path write(const std::string& name, int changed = 0, float delta = 0.0f, int width = 100) {
    OIIO::ImageBuf img(OIIO::ImageSpec(width, 100, 3, OIIO::TypeDesc::FLOAT));
    const float grey[3] = {0.5f, 0.5f, 0.5f};
    EXPECT_TRUE(OIIO::ImageBufAlgo::fill(img, grey));
    const float moved[3] = {0.5f + delta, 0.5f, 0.5f};
    for (int i = 0; i < changed; ++i) img.setpixel(7 * i, 3, moved);
    const fs::path p = dir_ / (name + ".exr");
    EXPECT_TRUE(img.write(p.string())) << img.geterror();
    return p;
  }
  fs::path diff() const { return dir_ / "diff.exr"; }

  fs::path dir_;
};

TEST_F(GoldenCompare, IdenticalImagesMatch) {
  EXPECT_TRUE(matchesReference(write("a"), write("b"), diff()));
  EXPECT_FALSE(fs::exists(diff()));
}

TEST_F(GoldenCompare, OnePixelOverTheFailThresholdIsAllowedThoughOiioFlagsIt) {
  // 1 pixel of 10,000 (0.01 % ≤ 0.02 %) off by 0.008 (> 0.004, ≤ 0.012): OIIO's
  // CompareResults::error is set, the golden rule lets it pass.
  OIIO::ImageBuf a(write("a").string()), b(write("b", 1, 0.008f).string());
  ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  EXPECT_TRUE(OIIO::ImageBufAlgo::compare(a, b, kFailThreshold, kFailThreshold).error);
  EXPECT_TRUE(matchesReference(write("a"), write("b", 1, 0.008f), diff()));
}

TEST_F(GoldenCompare, TooManyFailingPixelsFailWithADiffImage) {
  const testing::AssertionResult r = matchesReference(write("a"), write("b", 3, 0.008f), diff());
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("3 pixels (0.03 %) differ by more than 0.004"), std::string::npos)
      << r.message();
  EXPECT_NE(std::string(r.message()).find("scripts/update-goldens"), std::string::npos);
  EXPECT_TRUE(fs::exists(diff()));
}

TEST_F(GoldenCompare, OnePixelOverTheHardLimitFails) {
  const testing::AssertionResult r = matchesReference(write("a"), write("b", 1, 0.05f), diff());
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("max error 0.05"), std::string::npos) << r.message();
}

TEST_F(GoldenCompare, SizeMismatchMissingReferenceAndUnreadableFilesFailWithTheReason) {
  testing::AssertionResult r = matchesReference(write("a"), write("b", 0, 0.0f, 90), diff());
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("100x100 with 3 channels"), std::string::npos) << r.message();

  r = matchesReference(write("a"), dir_ / "none.png", diff());
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("is missing: run scripts/update-goldens"), std::string::npos);

  const fs::path junk = dir_ / "junk.png";
  std::ofstream(junk) << "not a png";
  r = matchesReference(junk, write("b"), diff());
  ASSERT_FALSE(r);
  const std::string m = r.message();
  EXPECT_NE(m.find("cannot read"), std::string::npos) << m;
  EXPECT_GT(m.size(), m.find(": ") + 2) << "no geterror() text: " << m;
}

}  // namespace
}  // namespace faceanim::golden
