// Golden images of `faceanim say`: a few frames of the paper's example (the default face
// in the mouth close-up, 96x72, 4 spp, `--still`: the text's motion only, without blinks,
// gaze or head motion) compared with tests/golden/say_frame_NNNNN.png by the comparison
// tests/golden uses (golden_compare.h). scripts/update-goldens
// regenerates the references on purpose (FACEANIM_UPDATE_GOLDENS=1).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/golden/golden_compare.h"

namespace {

namespace fs = std::filesystem;
using faceanim::golden::matchesReference;

/// Frames of the paper's example: the closed m of "merhaba" under SMILE 2.25, the open a
/// of "merhaba" under SMILE 3, and the b of "araban" closing under SMILE 2 + EYEBROW 4.
constexpr int kFrames[] = {6, 13, 66};

TEST(SayGolden, FramesMatchTheReferences) {
  const fs::path source = FACEANIM_SOURCE_ROOT;
  const fs::path out = fs::path(FACEANIM_GOLDEN_OUT_DIR) / "say";
  fs::remove_all(out);
  const std::string cmd = std::string(FACEANIM_BIN) + " say " + (source / "examples/paper.txt").string() +
                          " -o " + out.string() + " --scene " + (source / "scenes/mouth.toml").string() +
                          " --size 96x72 --spp 4 --still --quiet --frames ";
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
    EXPECT_TRUE(matchesReference(actual, reference, out / ("diff_" + std::string(name))));
  }
}

}  // namespace
