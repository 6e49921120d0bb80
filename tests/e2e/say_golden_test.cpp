// Golden images of `faceanim say`: a few frames of the paper's example (the default face
// in the mouth close-up, 96x72, 4 spp) compared with tests/golden/say_frame_NNNNN.png at the
// thresholds of OpenImageIO's testsuite, like tests/golden. scripts/update-goldens
// regenerates the references on purpose (FACEANIM_UPDATE_GOLDENS=1).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr float kFailThreshold = 0.004f;
constexpr double kFailPercent = 0.02;
constexpr double kHardFail = 0.012;
/// Frames of the paper's example: the closed m of "merhaba" under SMILE 2.25, the open a
/// of "merhaba" under SMILE 3, and the b of "araban" closing under SMILE 2 + EYEBROW 4.
constexpr int kFrames[] = {6, 13, 66};

TEST(SayGolden, FramesMatchTheReferences) {
  const fs::path source = FACEANIM_SOURCE_ROOT;
  const fs::path out = fs::path(FACEANIM_GOLDEN_OUT_DIR) / "say";
  fs::remove_all(out);
  const std::string cmd = std::string(FACEANIM_BIN) + " say " + (source / "examples/paper.txt").string() +
                          " -o " + out.string() + " --scene " + (source / "scenes/mouth.toml").string() +
                          " --size 96x72 --spp 4 --quiet --frames ";
  const bool update = std::getenv("FACEANIM_UPDATE_GOLDENS") != nullptr;
  for (int frame : kFrames) {
    const int status = std::system((cmd + std::to_string(frame) + "-" + std::to_string(frame) + " --resume").c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    char name[40];
    std::snprintf(name, sizeof name, "frame_%05d.png", frame);
    const fs::path actual = out / name;
    const fs::path reference = source / "tests" / "golden" / ("say_" + std::string(name));
    if (update) {
      fs::copy_file(actual, reference, fs::copy_options::overwrite_existing);
      continue;
    }
    ASSERT_TRUE(fs::exists(reference)) << reference << " is missing: run scripts/update-goldens";
    OIIO::ImageBuf a(actual.string());
    OIIO::ImageBuf b(reference.string());
    ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << a.geterror();
    ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << b.geterror();
    ASSERT_EQ(a.spec().width, b.spec().width);
    ASSERT_EQ(a.spec().height, b.spec().height);
    const OIIO::ImageBufAlgo::CompareResults r = OIIO::ImageBufAlgo::compare(a, b, kFailThreshold, kFailThreshold);
    ASSERT_FALSE(r.error) << a.geterror();
    const double failPercent =
        100.0 * static_cast<double>(r.nfail) / (static_cast<double>(a.spec().width) * a.spec().height);
    if (failPercent > kFailPercent || r.maxerror > kHardFail) {
      OIIO::ImageBuf diff = OIIO::ImageBufAlgo::mul(OIIO::ImageBufAlgo::absdiff(a, b), 8.0f);
      const fs::path diffPath = out / ("diff_" + std::string(name));
      diff.write(diffPath.string());
      ADD_FAILURE() << name << ": " << r.nfail << " pixels (" << failPercent << " %) differ by more than "
                    << kFailThreshold << ", max error " << r.maxerror << "\n  new frame: " << actual
                    << "\n  diff x8:   " << diffPath << "\n  if intended, run scripts/update-goldens";
    }
  }
}

}  // namespace
