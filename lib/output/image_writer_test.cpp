#include "output/image_writer.h"

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.h"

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
    EXPECT_NE(what.find("cannot open for writing"), std::string::npos) << what;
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

}  // namespace
}  // namespace faceanim::output
