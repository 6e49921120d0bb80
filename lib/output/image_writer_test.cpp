#include "output/image_writer.h"

#include <OpenImageIO/imagebuf.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("faceanim_output_test_" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

core::Image gradient(int w, int h) {
  core::Image img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = img.at(x, y);
      p[0] = static_cast<float>(x) / static_cast<float>(w - 1);
      p[1] = 0.5f;
      p[2] = 0.0f;
      p[3] = 1.0f;
    }
  }
  return img;
}

TEST(FrameFileName, PaddingGrows) {
  EXPECT_EQ(frameFileName(1, 10, "png"), "frame_00001.png");
  EXPECT_EQ(frameFileName(99999, 99999, "png"), "frame_99999.png");
  EXPECT_EQ(frameFileName(7, 100000, "exr"), "frame_000007.exr");
  EXPECT_EQ(frameFileName(100000, 100000, "png"), "frame_100000.png");
  EXPECT_EQ(framePattern(250, "png"), "frame_%05d.png");
  EXPECT_EQ(framePattern(1234567, "png"), "frame_%07d.png");
}

TEST(LinearToSrgb, KnownValues) {
  EXPECT_FLOAT_EQ(linearToSrgb(0.0f), 0.0f);
  EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.2140411f), 0.5f, 1e-4f);
}

TEST(WriteImage, PngRoundTripIsSrgbEncoded) {
  const fs::path dir = tempDir("png");
  const fs::path file = dir / "frame_00001.png";
  core::Image img = gradient(16, 4);
  img.at(0, 0)[1] = 0.2f;  // sRGB 0.48453 → 123.55 → 124
  writeImage(file, img, WriteOptions{});
  ASSERT_TRUE(fs::exists(file));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  OIIO::ImageBuf buf(file.string());
  ASSERT_TRUE(buf.read(0, 0, true, OIIO::TypeDesc::UINT8));
  EXPECT_EQ(buf.spec().nchannels, 3);
  float f[3];
  buf.getpixel(0, 0, f, 3);
  EXPECT_NEAR(f[1] * 255.0f, 124.0f, 0.01f);
  buf.getpixel(15, 0, f, 3);
  EXPECT_NEAR(f[0], 1.0f, 1e-6f);
}

TEST(WriteImage, PngAlphaIsStraight) {
  const fs::path dir = tempDir("alpha");
  const fs::path file = dir / "a.png";
  core::Image img;
  img.resize(2, 1);
  // Premultiplied: half-covered pure white.
  img.at(0, 0)[0] = img.at(0, 0)[1] = img.at(0, 0)[2] = 0.5f;
  img.at(0, 0)[3] = 0.5f;
  WriteOptions o;
  o.alpha = true;
  writeImage(file, img, o);
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 4);
  std::vector<unsigned char> px(8);
  in->close();
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto raw = OIIO::ImageInput::open(file.string(), &config);
  ASSERT_TRUE(raw->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, px.data()));
  EXPECT_EQ(px[0], 255);
  EXPECT_EQ(px[3], 128);
  EXPECT_EQ(px[7], 0);
}

TEST(WriteImage, ExrIsHalfFloatLinear) {
  const fs::path dir = tempDir("exr");
  const fs::path file = dir / "frame_00002.exr";
  core::Image img = gradient(8, 2);
  img.at(3, 1)[0] = 4.0f;  // above 1 survives
  WriteOptions o;
  o.alpha = true;
  writeImage(file, img, o);
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
  EXPECT_EQ(in->spec().nchannels, 4);
  std::vector<float> px(8 * 2 * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_FLOAT_EQ(px[(1 * 8 + 3) * 4], 4.0f);
  EXPECT_FLOAT_EQ(px[1], 0.5f);
}

TEST(WriteImage, ExrAlphaIsPremultiplied) {
  const fs::path dir = tempDir("exralpha");
  const fs::path file = dir / "a.exr";
  core::Image img;
  img.resize(2, 1);
  // Premultiplied: half-covered pure white, then nothing.
  img.at(0, 0)[0] = img.at(0, 0)[1] = img.at(0, 0)[2] = 0.5f;
  img.at(0, 0)[3] = 0.5f;
  WriteOptions o;
  o.alpha = true;
  writeImage(file, img, o);
  // Read as stored: OIIO would keep unassociated data unassociated here, so equal
  // values mean the file holds premultiplied colour and says nothing else.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(file.string(), &config);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().nchannels, 4);
  EXPECT_EQ(in->spec().alpha_channel, 3);
  EXPECT_EQ(in->spec().channelnames[3], "A");
  EXPECT_EQ(in->spec().get_int_attribute("oiio:UnassociatedAlpha", 0), 0);
  std::vector<float> px(8);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  EXPECT_FLOAT_EQ(px[0], 0.5f);
  EXPECT_FLOAT_EQ(px[3], 0.5f);
  for (int c = 4; c < 8; ++c) EXPECT_EQ(px[static_cast<std::size_t>(c)], 0.0f);
}

TEST(WriteImage, UnwritableFolderIsIoErrorAndLeavesNothing) {
  const fs::path dir = tempDir("ro");
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  const core::Image img = gradient(4, 4);
  if (access(dir.c_str(), W_OK) == 0) GTEST_SKIP() << "running as root: permissions not enforced";
  try {
    writeImage(dir / "x.png", img, WriteOptions{});
    FAIL() << "no error";
  } catch (const core::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos) << e.what();
  }
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(WriteImage, FolderThatIsAFileIsIoError) {
  // Works as root too, where permissions are not enforced.
  const fs::path dir = tempDir("file");
  const fs::path notADir = dir / "plain";
  { std::ofstream(notADir) << "x"; }
  const core::Image img = gradient(4, 4);
  try {
    writeImage(notADir / "frame_00001.png", img, WriteOptions{});
    FAIL() << "no error";
  } catch (const core::IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frame_00001.png"), std::string::npos) << what;
    EXPECT_EQ(what, "cannot write " + (notADir / "frame_00001.png").string() + ": Not a directory");
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(WriteImage, ReplacesAnExistingFileWhole) {
  const fs::path dir = tempDir("replace");
  const fs::path file = dir / "frame_00001.png";
  writeImage(file, gradient(4, 4), WriteOptions{});
  writeImage(file, gradient(8, 2), WriteOptions{});
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 8);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(WriteImage, MissingFolderIsIoError) {
  const core::Image img = gradient(4, 4);
  EXPECT_THROW(writeImage("/nonexistent/dir/x.png", img, WriteOptions{}), core::IoError);
}

TEST(WriteImage, UnknownExtensionIsInputError) {
  const core::Image img = gradient(4, 4);
  EXPECT_THROW(writeImage("/tmp/x.jpg", img, WriteOptions{}), core::InputError);
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

/// Ends the simulated full disk however a test ends.
struct FreeSpace {
  explicit FreeSpace(std::size_t bytes) { core::simulateFreeSpaceForTesting(bytes); }
  ~FreeSpace() { core::simulateFreeSpaceForTesting(std::nullopt); }
};

TEST(WriteImage, AFullDiskIsAnIoErrorAndLeavesNoFrame) {
  for (const char* name : {"frame_00001.png", "frame_00001.exr"}) {
    const fs::path dir = tempDir(std::string("full_") + name);
    const fs::path file = dir / name;
    writeImage(file, gradient(64, 48), WriteOptions{});
    const auto size = fs::file_size(file);
    fs::remove(file);
    FreeSpace space(size / 2);  // the disk fills halfway through the frame
    try {
      writeImage(file, gradient(64, 48), WriteOptions{});
      ADD_FAILURE() << name << " written on a full disk";
    } catch (const core::IoError& e) {
      EXPECT_EQ(std::string(e.what()),
                "cannot write " + file.string() + ": No space left on device");
    }
    EXPECT_FALSE(fs::exists(file));
    EXPECT_EQ(entries(dir), 0u) << "no temporary left";
  }
}

TEST(WriteImage, AFullDiskKeepsTheOldFrameWhole) {
  const fs::path dir = tempDir("full_keeps");
  const fs::path file = dir / "frame_00001.png";
  writeImage(file, gradient(64, 48), WriteOptions{});
  const auto size = fs::file_size(file);
  {
    FreeSpace space(0);
    EXPECT_THROW(writeImage(file, gradient(64, 48), WriteOptions{}), core::IoError);
  }
  EXPECT_EQ(fs::file_size(file), size);
  EXPECT_TRUE(isCompleteFrame(file, {64, 48, 3}));
}

TEST(WriteImage, TheTemporaryIsNeverThroughASymlink) {
  const fs::path dir = tempDir("symlink");
  const fs::path outside = tempDir("symlink_outside") / "target.png";
  std::ofstream(outside) << "the user's file";
  // Earlier versions wrote "frame_00001.png.tmp" and followed a link planted there.
  fs::create_symlink(outside, dir / "frame_00001.png.tmp");
  fs::create_symlink(dir / "nowhere", dir / "frame_00002.png.tmp");
  writeImage(dir / "frame_00001.png", gradient(8, 6), WriteOptions{});
  writeImage(dir / "frame_00002.png", gradient(8, 6), WriteOptions{});
  std::ifstream in(outside);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "the user's file");
  EXPECT_FALSE(fs::exists(dir / "nowhere"));
  EXPECT_TRUE(isCompleteFrame(dir / "frame_00001.png", {8, 6, 3}));
}

TEST(IsCompleteFrame, AcceptsWhatWriteImageWritesAndNothingLess) {
  const fs::path dir = tempDir("complete");
  for (const bool alpha : {false, true}) {
    for (const char* ext : {"png", "exr"}) {
      const int channels = alpha ? 4 : 3;
      const fs::path file = dir / fmt::format("frame_00001.{}", ext);
      WriteOptions o;
      o.alpha = alpha;
      writeImage(file, gradient(40, 37), o);  // 37 rows: the EXR's last zip chunk is short
      SCOPED_TRACE(file.string() + (alpha ? " alpha" : ""));
      EXPECT_TRUE(isCompleteFrame(file, {40, 37, channels}));
      EXPECT_FALSE(isCompleteFrame(file, {41, 37, channels}));
      EXPECT_FALSE(isCompleteFrame(file, {40, 36, channels}));
      EXPECT_FALSE(isCompleteFrame(file, {40, 37, 7 - channels}));
      const std::string bytes = [&] {
        std::ifstream in(file, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
      }();
      // Cut short anywhere, it is not a finished frame.
      for (const std::size_t keep :
           {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
        const fs::path cut = dir / fmt::format("frame_00002.{}", ext);
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
        EXPECT_FALSE(isCompleteFrame(cut, {40, 37, channels}))
            << keep << " of " << bytes.size() << " bytes";
      }
      // A link to a complete frame is not one, nor is a folder.
      const fs::path link = dir / fmt::format("frame_00003.{}", ext);
      fs::remove(link);
      fs::create_symlink(file, link);
      EXPECT_FALSE(isCompleteFrame(link, {40, 37, channels}));
      fs::create_directories(dir / fmt::format("frame_00004.{}", ext));
      EXPECT_FALSE(isCompleteFrame(dir / fmt::format("frame_00004.{}", ext), {40, 37, channels}));
      EXPECT_FALSE(isCompleteFrame(dir / fmt::format("frame_00005.{}", ext), {40, 37, channels}));
    }
  }
}

}  // namespace
}  // namespace faceanim::output
