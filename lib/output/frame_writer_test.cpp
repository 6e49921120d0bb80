#include "output/frame_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

core::Image small() {
  core::Image img;
  img.resize(8, 6);
  for (float& v : img.pixels) v = 0.5f;
  return img;
}

TEST(FrameWriter, WritesEveryFrame) {
  const fs::path dir = fs::temp_directory_path() / ("faceanim_fw_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    FrameWriter w(WriteOptions{}, 2);
    for (int i = 1; i <= 5; ++i) w.submit(dir / frameFileName(i, 5, "png"), small());
    w.finish();
    EXPECT_EQ(w.written(), 5u);
  }
  for (int i = 1; i <= 5; ++i) EXPECT_TRUE(fs::exists(dir / frameFileName(i, 5, "png")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5);
  fs::remove_all(dir);
}

TEST(FrameWriter, HandsBackWrittenImagesForReuse) {
  const fs::path dir = fs::temp_directory_path() / ("faceanim_fw_spare_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    FrameWriter w(WriteOptions{}, 1);
    EXPECT_TRUE(w.takeSpare().pixels.empty());  // nothing written yet
    for (int i = 1; i <= 4; ++i) w.submit(dir / frameFileName(i, 4, "png"), small());
    w.finish();
    int spares = 0;
    for (core::Image img = w.takeSpare(); !img.pixels.empty(); img = w.takeSpare()) {
      EXPECT_EQ(img.width, 8);
      EXPECT_EQ(img.height, 6);
      ++spares;
    }
    EXPECT_EQ(spares, 2);  // at most the queue's length plus one are kept
  }
  fs::remove_all(dir);
}

TEST(FrameWriter, PropagatesTheFirstError) {
  FrameWriter w(WriteOptions{}, 1);
  w.submit("/nonexistent/dir/frame_00001.png", small());
  EXPECT_THROW(
      {
        // The error surfaces at the latest by finish(); a submit may see it first.
        w.submit("/nonexistent/dir/frame_00002.png", small());
        w.finish();
      },
      core::IoError);
}

TEST(FrameWriter, AFullDiskStopsAtTheFirstFrameItCannotWriteWhole) {
  const fs::path dir = fs::temp_directory_path() / ("faceanim_fw_full_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeImage(dir / "probe.png", small(), WriteOptions{});
  const auto frameBytes = fs::file_size(dir / "probe.png");
  fs::remove(dir / "probe.png");
  core::simulateFreeSpaceForTesting(frameBytes * 5 / 2);  // room for two frames and a half
  bool failed = false;
  {
    FrameWriter w(WriteOptions{}, 2);
    try {
      for (int i = 1; i <= 6; ++i) w.submit(dir / frameFileName(i, 6, "png"), small());
      w.finish();
    } catch (const core::IoError& e) {
      failed = true;
      EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos)
          << e.what();
    }
  }
  core::simulateFreeSpaceForTesting(std::nullopt);
  EXPECT_TRUE(failed);
  // Frames 1 and 2 whole; 3 failed; nothing after it; no temporary.
  for (int i = 1; i <= 2; ++i)
    EXPECT_TRUE(isCompleteFrame(dir / frameFileName(i, 6, "png"), {8, 6, 3})) << i;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceanim::output
