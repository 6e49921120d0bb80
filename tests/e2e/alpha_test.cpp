// End-to-end tests of --alpha (say and pose): a transparent background whatever the
// scene, alpha = the face's coverage, straight colour in PNG and premultiplied in EXR;
// without --alpha the opaque RGB frame of the scene's background as before.

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "run.h"

namespace {

namespace fs = std::filesystem;

using e2e::kBin;
using e2e::kSource;
// Frame 1 of the paper's example (the neutral face), 4 samples: alpha in quarters.
const std::string kFrame = " --size 64x48 --spp 4 --frames 1-1 --threads 1 --quiet";

int faceanim(const std::string& args) {
  return e2e::exitCode(std::system((kBin + " " + args).c_str()));
}

fs::path tmp(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("faceanim_alpha_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

/// A file's pixels as stored (PNG's colour not premultiplied on reading), as floats.
struct Pixels {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> values;
  const float* at(int x, int y) const {
    return values.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) * static_cast<std::size_t>(channels);
  }
};

Pixels readRaw(const fs::path& file) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(file.string(), &config);
  EXPECT_TRUE(in) << file << ": " << OIIO::geterror();
  Pixels p;
  if (!in) return p;
  p.width = in->spec().width;
  p.height = in->spec().height;
  p.channels = in->spec().nchannels;
  p.values.resize(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height) *
                  static_cast<std::size_t>(p.channels));
  EXPECT_TRUE(in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::FLOAT, p.values.data()));
  return p;
}

float srgbToLinear(float s) { return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f); }

class Alpha : public ::testing::Test {
 protected:
  /// Frame 1 of the paper's example in `format`, with `extra` options.
  static fs::path say(const std::string& name, const std::string& format, const std::string& extra) {
    const fs::path d = tmp(name);
    EXPECT_EQ(faceanim("say " + (kSource / "examples/paper.txt").string() + " -o " + d.string() + kFrame +
                       " --format " + format + extra),
              0);
    return d / ("frame_00001." + format);
  }
  static void TearDownTestSuite() {
    for (const char* n : {"png", "exr", "opaque_png", "opaque_exr", "pose"}) fs::remove_all(tmp(n));
  }
};

TEST_F(Alpha, SayAlphaIsTheFacesCoverage) {
  for (const std::string format : {"png", "exr"}) {
    SCOPED_TRACE(format);
    const Pixels p = readRaw(say(format, format, " --alpha"));
    ASSERT_EQ(p.channels, 4);
    ASSERT_EQ(p.width, 64);
    // The corners are background (portrait.toml is opaque: --alpha overrides it).
    for (const auto& [x, y] : {std::pair{0, 0}, {63, 0}, {0, 47}, {63, 47}}) {
      EXPECT_EQ(p.at(x, y)[3], 0.0f) << x << "," << y;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(p.at(x, y)[c], 0.0f) << x << "," << y;
    }
    // The face's middle (the nose, between the eyes) is covered.
    for (int y = 18; y <= 26; ++y) {
      for (int x = 28; x <= 35; ++x) EXPECT_EQ(p.at(x, y)[3], 1.0f) << x << "," << y;
    }
    // The silhouette's pixels are partly covered, in quarters (4 samples).
    int fractional = 0;
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x) {
        const float a = p.at(x, y)[3];
        if (a > 0.0f && a < 1.0f) ++fractional;
        if (format == "exr") {
          EXPECT_EQ(a * 4.0f, std::round(a * 4.0f)) << x << "," << y;
        }
      }
    }
    EXPECT_GT(fractional, 30);
  }
}

TEST_F(Alpha, PngIsStraightAndExrPremultiplied) {
  // The same frame twice: the PNG's straight colour times its alpha is the EXR's colour,
  // within the PNG's 8-bit steps (and the EXR's half floats).
  const Pixels png = readRaw(say("png", "png", " --alpha"));
  const Pixels exr = readRaw(say("exr", "exr", " --alpha"));
  ASSERT_EQ(png.channels, 4);
  ASSERT_EQ(exr.channels, 4);
  int compared = 0;
  int partial = 0;
  double worst = 0.0;
  for (int y = 0; y < exr.height; ++y) {
    for (int x = 0; x < exr.width; ++x) {
      const float a = exr.at(x, y)[3];
      EXPECT_NEAR(png.at(x, y)[3], a, 0.5f / 255.0f + 1e-6f) << x << "," << y;
      if (a <= 0.0f) continue;
      ++compared;
      if (a < 1.0f) ++partial;
      for (int c = 0; c < 3; ++c) {
        // PNG clamps the straight colour to 1 (HDR highlights).
        const float premultiplied = std::clamp(exr.at(x, y)[c] / a, 0.0f, 1.0f) * a;
        const float fromPng = srgbToLinear(png.at(x, y)[c]) * png.at(x, y)[3];
        // Half an 8-bit sRGB step of the straight colour (at most 0.0045 in linear, near
        // 1) times alpha, half a step of alpha, and the half float's rounding.
        const float tolerance = 0.0045f * a + 0.5f / 255.0f * std::min(1.0f, exr.at(x, y)[c] / a) +
                                1e-3f * premultiplied + 1e-6f;
        const float err = std::abs(fromPng - premultiplied);
        worst = std::max(worst, static_cast<double>(err));
        EXPECT_LE(err, tolerance) << x << "," << y << " channel " << c;
      }
    }
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(partial, 30);
  RecordProperty("worst", std::to_string(worst));
}

TEST_F(Alpha, WithoutAlphaTheFrameIsOpaqueRgbOverTheScenesBackground) {
  const fs::path exrFile = say("exr", "exr", " --alpha");
  fs::path opaqueExr;
  for (const std::string format : {"png", "exr"}) {
    SCOPED_TRACE(format);
    const fs::path file = say("opaque_" + format, format, "");
    if (format == "exr") opaqueExr = file;
    const Pixels p = readRaw(file);
    ASSERT_EQ(p.channels, 3);
    // portrait.toml's background colour in the corners.
    const float bg[3] = {0.045f, 0.05f, 0.06f};
    for (int c = 0; c < 3; ++c) {
      const float v = format == "png" ? srgbToLinear(p.at(0, 0)[c]) : p.at(0, 0)[c];
      EXPECT_NEAR(v, bg[c], format == "png" ? 0.002f : 1e-4f);
    }
  }
  // The opaque EXR is the transparent one composited over the background.
  const Pixels premultiplied = readRaw(exrFile);
  const Pixels opaque = readRaw(opaqueExr);
  const float bg[3] = {0.045f, 0.05f, 0.06f};
  for (int y = 0; y < opaque.height; ++y) {
    for (int x = 0; x < opaque.width; ++x) {
      const float a = premultiplied.at(x, y)[3];
      for (int c = 0; c < 3; ++c) {
        const float over = premultiplied.at(x, y)[c] + bg[c] * (1.0f - a);
        EXPECT_NEAR(opaque.at(x, y)[c], over, 2e-3f * std::max(1.0f, over)) << x << "," << y;
      }
    }
  }
}

TEST_F(Alpha, PoseAlphaToo) {
  const fs::path d = tmp("pose");
  fs::create_directories(d);
  ASSERT_EQ(faceanim("pose --letter a --size 64x48 --spp 4 --alpha -o " + (d / "a.png").string()), 0);
  ASSERT_EQ(faceanim("pose --letter a --size 64x48 --spp 4 -o " + (d / "b.png").string()), 0);
  const Pixels a = readRaw(d / "a.png");
  ASSERT_EQ(a.channels, 4);
  EXPECT_EQ(a.at(0, 0)[3], 0.0f);
  EXPECT_EQ(a.at(32, 22)[3], 1.0f);
  EXPECT_EQ(readRaw(d / "b.png").channels, 3);
}

}  // namespace
